#include "iad/ident/identify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "iad/ident/least_squares.hpp"
#include "iad/ident/recursive.hpp"

namespace iad::ident {
namespace {

Error bad(std::string message) {
  return {ErrorCode::InvalidArgument, std::move(message)};
}

// the record after preprocessing: filtered aligned command y, derivatives, and selection
struct Prepared {
  double period{0.0};
  std::size_t first{0}, last{0};  // valid range [first, last)
  std::vector<double> xd, xdd, y;
  std::vector<std::size_t> used;  // indices of the selected samples, increasing
};

// a[k] delayed by d >= 0 samples, linear interpolation, the start held
std::vector<double> delayed(const std::vector<double>& a, double d) {
  const auto whole = static_cast<std::size_t>(std::floor(d));
  const double frac = d - static_cast<double>(whole);
  std::vector<double> out(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::size_t i0 = k >= whole ? k - whole : 0;
    const std::size_t i1 = i0 > 0 ? i0 - 1 : 0;
    out[k] = (1.0 - frac) * a[i0] + frac * a[i1];
  }
  return out;
}

Expected<void> check_series(std::span<const double> time, std::span<const double> position,
                            std::span<const double> command, const IdentifyOptions& o,
                            double& period) {
  const std::size_t n = time.size();
  if (position.size() != n || command.size() != n) {
    return unexpected(bad("time, position and command differ in length (" + std::to_string(n) +
                          ", " + std::to_string(position.size()) + ", " +
                          std::to_string(command.size()) + ")"));
  }
  // every sample finite
  const std::span<const double> series[3] = {time, position, command};
  static constexpr const char* kName[3] = {"time", "position", "command"};
  for (int s = 0; s < 3; ++s) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(series[s][k])) {
        return unexpected(bad(std::string("non-finite ") + kName[s] + " at sample " +
                              std::to_string(k) + " (" + format_number(series[s][k]) + ")"));
      }
    }
  }
  // enough samples for the filter edges and the estimate
  const std::size_t margin = static_cast<std::size_t>((o.fir_taps - 1) / 2 + 3 + o.delay);
  std::size_t need = 2 * margin + static_cast<std::size_t>(o.min_samples);
  if (o.zero_phase == ZeroPhase::ForwardBackward) {
    need = std::max(need, 3 * static_cast<std::size_t>(o.fir_taps) + 1);
  }
  if (n < need) {
    return unexpected(bad("too few samples: " + std::to_string(n) + ", need at least " +
                          std::to_string(need) + " (FIR of " + std::to_string(o.fir_taps) +
                          " taps and min_samples " + std::to_string(o.min_samples) + ")"));
  }
  // strictly increasing, uniform time
  for (std::size_t k = 1; k < n; ++k) {
    if (!(time[k] > time[k - 1])) {
      return unexpected(bad("time not increasing at sample " + std::to_string(k) + " (" +
                            format_number(time[k - 1]) + " then " + format_number(time[k]) + ")"));
    }
  }
  period = (time[n - 1] - time[0]) / static_cast<double>(n - 1);
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = time[k] - time[k - 1];
    if (std::abs(dt - period) > o.time_tolerance * period) {
      return unexpected(bad("irregular time step at sample " + std::to_string(k) + ": " +
                            format_number(dt) + " s, the mean step is " + format_number(period) +
                            " s (tolerance " + format_number(100.0 * o.time_tolerance) + " %)"));
    }
  }
  return {};
}

// `not_excited` (optional) is set when the failure is that the axis never moves or never
// reverses, that is when the record does not excite the axis
Expected<Prepared> prepare(std::span<const double> time, std::span<const double> position,
                           std::span<const double> command, const IdentifyOptions& o,
                           bool* not_excited = nullptr) {
  {
    Validator v;
    o.validate(v);
    if (!v.ok()) return unexpected(v.to_error("identification options"));
  }
  Prepared p;
  if (auto ok = check_series(time, position, command, o, p.period); !ok) {
    return unexpected(ok.error());
  }
  auto h = fir_lowpass(o.fir_taps, o.cutoff_hz, p.period);
  if (!h) return unexpected(h.error());

  // align the command (I3), filter both sides alike (I4), differentiate twice (I5)
  const std::size_t n = time.size();
  const int delay = o.align_command ? o.delay : 0;
  std::vector<double> u_al = o.align_command ? align_command(command, o.delay)
                                             : std::vector<double>(command.begin(), command.end());
  const double lag_samples = o.command_lag / p.period;
  if (lag_samples > 0.0) u_al = delayed(u_al, lag_samples);
  auto x_f = zero_phase(*h, position, o.zero_phase);
  if (!x_f) return unexpected(x_f.error());
  auto y_f = zero_phase(*h, u_al, o.zero_phase);
  if (!y_f) return unexpected(y_f.error());
  p.y = std::move(*y_f);
  p.xd = derivative(*x_f, p.period);
  p.xdd = derivative(p.xd, p.period);

  // valid range: filter, derivative and alignment edges removed
  const std::size_t margin = static_cast<std::size_t>((o.fir_taps - 1) / 2 + 3 + delay) +
                             static_cast<std::size_t>(std::ceil(lag_samples));
  if (2 * margin + static_cast<std::size_t>(o.min_samples) > n) {
    return unexpected(bad("too few samples: " + std::to_string(n) + " for the filter edges, " +
                          "the command lag and min_samples " + std::to_string(o.min_samples)));
  }
  p.first = margin;
  p.last = n - margin;

  // selection: moving and not saturated
  std::size_t moving = 0;
  for (std::size_t k = p.first; k < p.last; ++k) {
    if (std::abs(p.xd[k]) < o.v_dead) continue;
    ++moving;
    if (o.current_max > 0.0) {
      const bool sat = o.align_command ? (std::abs(command[k - delay - 1]) >= o.current_max ||
                                          std::abs(command[k - delay]) >= o.current_max)
                                       : std::abs(command[k]) >= o.current_max;
      if (sat) continue;
    }
    p.used.push_back(k);
  }
  if (moving == 0) {
    if (not_excited != nullptr) *not_excited = true;
    return unexpected(bad("the axis never moves: |velocity| < v_dead = " + format_number(o.v_dead) +
                          " on every sample"));
  }
  bool pos = false, neg = false;
  for (const std::size_t k : p.used)
    (p.xd[k] > 0.0 ? pos : neg) = true;
  if (!(pos && neg) && !p.used.empty()) {
    if (not_excited != nullptr) *not_excited = true;
    return unexpected(bad(std::string("the axis never reverses (velocity always ") +
                          (pos ? "positive" : "negative") +
                          "): Coulomb friction cannot be separated, the regressor is "
                          "ill-conditioned"));
  }
  if (p.used.size() < static_cast<std::size_t>(o.min_samples)) {
    return unexpected(bad("too few usable samples: " + std::to_string(p.used.size()) +
                          " with |velocity| >= v_dead and no command saturation, need " +
                          std::to_string(o.min_samples)));
  }
  return p;
}

Regressor rows_of(const Prepared& p, std::span<const std::size_t> idx, Eigen::VectorXd& y) {
  Regressor phi(static_cast<Eigen::Index>(idx.size()), 3);
  y.resize(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    phi.row(r) = axis_regressor(p.xd[idx[i]], p.xdd[idx[i]]).transpose();
    y[r] = p.y[idx[i]];
  }
  return phi;
}

double fit_on(const Prepared& p, std::span<const std::size_t> idx, const Vec<3>& theta) {
  std::vector<double> y(idx.size()), ym(idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i) {
    y[i] = p.y[idx[i]];
    ym[i] = axis_regressor(p.xd[idx[i]], p.xdd[idx[i]]).dot(theta);
  }
  return fit_percent(y, ym);
}

// RLS over the normalised rows; returns theta_n and the covariance
void run_rls(Rls<3>& est, const Regressor& phi_n, const Eigen::VectorXd& y, int passes,
             Vec<3>& theta_n, Mat<3>& p) {
  for (int pass = 0; pass < passes; ++pass) {
    if (pass > 0) est.reset_covariance();
    for (Eigen::Index k = 0; k < phi_n.rows(); ++k) {
      (void)est.update(phi_n.row(k).transpose(), y[k]);
    }
  }
  theta_n = est.theta();
  p = est.covariance();
}

// AML in time order over every sample from the first to the last estimation sample: the
// estimation samples update, the excluded ones in between only extend the residual history
// with 0 (skip), so that the MA regressors eps[k - i L] are those of the samples i L periods
// earlier (I12).
// Returns theta_n and the 3x3 model block of the covariance.
void run_aml(Aml<3, 2>& est, const Prepared& p, std::span<const std::size_t> idx, const Vec<3>& s,
             int passes, Vec<3>& theta_n, Mat<3>& cov) {
  const Vec<3> s_inv = s.cwiseInverse();
  for (int pass = 0; pass < passes; ++pass) {
    if (pass > 0) est.reset_covariance();
    std::size_t next = 0;
    for (std::size_t k = idx.front(); k <= idx.back(); ++k) {
      if (idx[next] == k) {
        (void)est.update(axis_regressor(p.xd[k], p.xdd[k]).cwiseProduct(s_inv), p.y[k]);
        ++next;
      } else {
        est.skip();
      }
    }
  }
  theta_n = est.theta();
  cov = est.covariance().topLeftCorner<3, 3>();
}

// the automatic MA lag spacing: residuals a quarter of the cut-off period apart, so that the
// residual sequence the MA(2) model sees is sampled at 4 f_cut (its Nyquist band covers the
// FIR pass and transition bands)
int residual_lag(const IdentifyOptions& o, double period) {
  if (o.aml_residual_lag > 0) return o.aml_residual_lag;
  const double l = std::floor(1.0 / (4.0 * o.cutoff_hz * period));
  return static_cast<int>(std::clamp(l, 1.0, static_cast<double>(Aml<3, 2>::kMaxResidualLag)));
}

}  // namespace

Expected<Method> parse_method(std::string_view name) {
  if (const auto m = from_string<Method>(name)) return *m;
  return unexpected(
      bad("unknown method '" + std::string(name) + "' (" + enum_choices<Method>() + ")"));
}

void IdentifyOptions::validate(Validator& v) const {
  v.check(fir_taps >= 3 && fir_taps % 2 == 1, "fir_taps",
          "must be odd and >= 3 (got " + std::to_string(fir_taps) + ")");
  v.positive("cutoff_hz", cutoff_hz);
  v.check(delay >= 0 && delay <= 100, "delay",
          "must be in [0, 100] (got " + std::to_string(delay) + ")");
  v.in_range("command_lag", command_lag, 0.0, 0.05);
  v.non_negative("v_dead", v_dead);
  v.non_negative("current_max", current_max);
  v.non_negative("force_constant", force_constant);
  if (!(validation_fraction >= 0.0 && validation_fraction < 0.9)) {
    v.fail("validation_fraction",
           "must be in [0, 0.9) (got " + format_number(validation_fraction) + ")");
  }
  v.check(min_samples >= 10, "min_samples",
          "must be >= 10 (got " + std::to_string(min_samples) + ")");
  if (!(time_tolerance > 0.0 && time_tolerance < 0.5)) {
    v.fail("time_tolerance", "must be in (0, 0.5) (got " + format_number(time_tolerance) + ")");
  }
  v.positive("max_condition_number", max_condition_number);
  RecursiveParams{forgetting, p0, 0.0}.validate(v);
  v.check(passes >= 1 && passes <= 10, "passes",
          "must be in [1, 10] (got " + std::to_string(passes) + ")");
  v.check(aml_residual_lag >= 0 && aml_residual_lag <= Aml<3, 2>::kMaxResidualLag,
          "aml_residual_lag",
          "must be in [0, " + std::to_string(Aml<3, 2>::kMaxResidualLag) + "] (got " +
              std::to_string(aml_residual_lag) + ")");
  v.check(min_sign_changes >= 0, "min_sign_changes", "must be >= 0");
  v.in_range("max_fraction_slow", max_fraction_slow, 0.0, 1.0);
}

namespace {
// 4 significant digits: a warning names a value, it does not carry it
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

std::vector<std::string> fit_warnings(const AxisFit& fit, const IdentifyOptions& o) {
  std::vector<std::string> out;
  // physically impossible: a model that pushes the wrong way or feeds energy in
  const auto si = [](const std::optional<double>& v, const char* name, const char* unit) {
    return v ? std::string(" (") + name + " = " + short_number(*v) + " " + unit + ")"
             : std::string();
  };
  if (!(fit.inertia_A > 0.0)) {
    out.push_back("mass m_I = " + short_number(fit.inertia_A) + " A s^2/m" +
                  si(fit.mass, "M", "kg") +
                  " is not positive: physically impossible (is the command the force on this "
                  "axis, with the sign of the position?)");
  }
  if (fit.viscous_A < 0.0) {
    out.push_back("viscous friction f_vI = " + short_number(fit.viscous_A) + " A s/m" +
                  si(fit.viscous, "f_v", "N s/m") + " is negative: physically impossible");
  }
  if (fit.coulomb_A < 0.0) {
    out.push_back("Coulomb friction f_cI = " + short_number(fit.coulomb_A) + " A" +
                  si(fit.coulomb, "f_c", "N") + " is negative: physically impossible");
  }
  // excitation too poor to trust
  ExcitationCriteria c;
  c.min_sign_changes = o.min_sign_changes;
  c.v_dead = o.v_dead;
  c.max_fraction_slow = o.max_fraction_slow;
  c.current_max = o.current_max;
  c.max_condition_number = o.max_condition_number;
  for (auto& p : fit.excitation.problems(c))
    out.push_back("excitation: " + p);
  return out;
}

Expected<std::optional<std::string>> not_excited(std::span<const double> time,
                                                 std::span<const double> position,
                                                 std::span<const double> command,
                                                 const IdentifyOptions& o) {
  bool idle = false;
  auto p = prepare(time, position, command, o, &idle);
  if (p) return std::optional<std::string>{};
  if (idle) return std::optional<std::string>{p.error().message};
  return unexpected(p.error());
}

Expected<AxisFit> identify_axis(std::span<const double> time, std::span<const double> position,
                                std::span<const double> command, const IdentifyOptions& o) {
  auto prepared = prepare(time, position, command, o);
  if (!prepared) return unexpected(prepared.error());
  const Prepared& p = *prepared;

  // estimation and validation samples: the validation record is the end of the log
  const std::size_t n_used = p.used.size();
  const auto n_val =
      static_cast<std::size_t>(std::floor(o.validation_fraction * static_cast<double>(n_used)));
  const std::size_t n_est = n_used - n_val;
  if (n_est < static_cast<std::size_t>(o.min_samples) ||
      (o.validation_fraction > 0.0 && n_val < 10)) {
    return unexpected(
        bad("too few usable samples for the validation split: " + std::to_string(n_est) +
            " estimation, " + std::to_string(n_val) + " validation"));
  }
  const std::span<const std::size_t> est(p.used.data(), n_est);
  const std::span<const std::size_t> val(p.used.data() + n_est, n_val);
  Eigen::VectorXd y;
  const Regressor phi = rows_of(p, est, y);

  // least squares: the reference solution and the condition numbers
  auto ls = least_squares(phi, y);
  if (!ls) return unexpected(ls.error());
  AxisFit fit;
  fit.method = o.method;
  fit.condition_number = ls->condition_number;
  fit.condition_number_raw = ls->condition_number_raw;
  fit.ill_conditioned = !(fit.condition_number <= o.max_condition_number);
  Vec<3> theta = ls->theta;
  Vec<3> theta_std = ls->theta_std;

  // recursive estimators on the normalised regressor (I6)
  if (o.method != Method::Ls) {
    const Vec<3> s = column_scales(phi);
    const Regressor phi_n = phi * s.cwiseInverse().asDiagonal();
    const RecursiveParams rp{o.forgetting, o.p0, 0.0};
    Vec<3> theta_n;
    Mat<3> p_n;
    if (o.method == Method::Rls) {
      auto rls = Rls<3>::create(rp);
      if (!rls) return unexpected(rls.error());
      run_rls(*rls, phi_n, y, o.passes, theta_n, p_n);
    } else {
      auto aml = Aml<3, 2>::create(rp, residual_lag(o, p.period));
      if (!aml) return unexpected(aml.error());
      run_aml(*aml, p, est, s, o.passes, theta_n, p_n);
      fit.noise_model = aml->noise();
      fit.aml_residual_lag = aml->residual_lag();
    }
    theta = theta_n.cwiseQuotient(s);
    // std devs: sigma^2 P (P ~ (Phi_n^T Phi_n)^-1 for lambda = 1), back to physical units
    const double sigma2 = (y - phi * theta).squaredNorm() / static_cast<double>(phi.rows() - 3);
    theta_std = (sigma2 * p_n.diagonal()).cwiseSqrt().cwiseQuotient(s);
  }
  if (!theta.allFinite()) return unexpected(bad("the estimate is not finite"));

  fit.inertia_A = theta[0];
  fit.viscous_A = theta[1];
  fit.coulomb_A = theta[2];
  fit.inertia_A_std = theta_std[0];
  fit.viscous_A_std = theta_std[1];
  fit.coulomb_A_std = theta_std[2];
  if (o.force_constant > 0.0) {
    fit.mass = o.force_constant * theta[0];
    fit.viscous = o.force_constant * theta[1];
    fit.coulomb = o.force_constant * theta[2];
  }
  fit.samples_used = static_cast<int>(n_est);
  fit.samples_validation = static_cast<int>(n_val);
  fit.fit_percent = fit_on(p, est, theta);
  fit.fit_percent_validation =
      n_val > 0 ? fit_on(p, val, theta) : std::numeric_limits<double>::quiet_NaN();

  // excitation checks over the valid range (2.7), reported
  const std::span<const double> xd_valid(p.xd.data() + p.first, p.last - p.first);
  ExcitationCriteria criteria;
  criteria.min_sign_changes = o.min_sign_changes;
  criteria.v_dead = o.v_dead;
  criteria.max_fraction_slow = o.max_fraction_slow;
  criteria.current_max = o.current_max;
  criteria.max_condition_number = o.max_condition_number;
  fit.excitation = check_excitation(xd_valid, command, fit.condition_number, criteria);
  fit.warnings = fit_warnings(fit, o);

  // measured and reconstructed command over the valid range (paper Fig. 2)
  const std::size_t m = p.last - p.first;
  fit.time.resize(m);
  fit.command_filtered.resize(m);
  fit.command_model.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t k = p.first + i;
    fit.time[i] = time[k];
    fit.command_filtered[i] = p.y[k];
    fit.command_model[i] = axis_regressor(p.xd[k], p.xdd[k]).dot(theta);
  }
  return fit;
}

Expected<double> validation_fit(const AxisFit& fit, std::span<const double> time,
                                std::span<const double> position, std::span<const double> command,
                                const IdentifyOptions& options) {
  auto p = prepare(time, position, command, options);
  if (!p) return unexpected(p.error());
  return fit_on(*p, p->used, fit.theta());
}

}  // namespace iad::ident
