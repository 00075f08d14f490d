#include "sim_support.hpp"

#include <algorithm>
#include <cmath>

#include "iad/ident/signal.hpp"

namespace iad::experiments {

Expected<const sim::SimParams*> simulation_params(const Context& ctx, std::string_view experiment) {
  if (!ctx.config.simulation) {
    return unexpected(ErrorCode::InvalidArgument, std::string(experiment) +
                                                      ": the config has no `simulation` section (" +
                                                      ctx.config.source + ")");
  }
  return &*ctx.config.simulation;
}

Expected<sim::Recording> simulate(const Context& ctx, std::string_view experiment,
                                  const SimRun& run) {
  auto s = simulation_params(ctx, experiment);
  if (!s) return unexpected(s.error());
  sim::RunOptions o;
  o.scenario = run.scenario;
  o.controller = run.controller;
  o.seconds = run.seconds;
  o.subject = run.subject;
  o.seed = run.seed;
  o.engine = ctx.engine;
  sim::SimParams params = **s;
  if (run.excitation_duration) params.excitation.duration = *run.excitation_duration;
  if (run.back_and_forth) params.operators.back_and_forth = *run.back_and_forth;
  ControllerParams<4> controller = ctx.config.controller;
  if (!run.virtual_limits) controller.virtual_limits.enabled = false;
  controller.computed_torque.force_feedforward = run.force_feedforward.value_or(false);
  if (run.variable_admittance) controller.variable_admittance.enabled = *run.variable_admittance;
  auto r = sim::run_scenario(params, controller, o);
  if (!r) {
    return unexpected(r.error().code, std::string(experiment) + ": scenario " + run.scenario +
                                          ": " + r.error().message);
  }
  return r;
}

Expected<std::span<const double>> column(const sim::Recording& r, std::string_view name) {
  const std::vector<double>* c = r.column(name);
  if (c == nullptr) {
    return unexpected(ErrorCode::RunFailed,
                      "recording of " + r.scenario + " has no column " + std::string(name));
  }
  return std::span<const double>(*c);
}

Expected<std::vector<double>> lowpass(std::span<const double> x, double cutoff_hz, double period,
                                      int taps) {
  auto h = ident::fir_lowpass(taps, cutoff_hz, period);
  if (!h) return unexpected(h.error());
  return ident::filtfilt(*h, x);
}

Expected<std::vector<double>> highpass(std::span<const double> x, double cutoff_hz, double period,
                                       int taps) {
  auto lp = lowpass(x, cutoff_hz, period, taps);
  if (!lp) return unexpected(lp.error());
  std::vector<double> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k)
    out[k] = x[k] - (*lp)[k];
  return out;
}

double rms(std::span<const double> x, std::size_t begin, std::size_t end) {
  end = std::min(end, x.size());
  if (begin >= end) return std::nan("");
  double s = 0.0;
  for (std::size_t k = begin; k < end; ++k)
    s += x[k] * x[k];
  return std::sqrt(s / static_cast<double>(end - begin));
}

double mean(std::span<const double> x) {
  if (x.empty()) return std::nan("");
  double s = 0.0;
  for (double v : x)
    s += v;
  return s / static_cast<double>(x.size());
}

Expected<AxisIdentification> identify_simulated(const Context& ctx, std::string_view experiment,
                                                int axis) {
  auto s = simulation_params(ctx, experiment);
  if (!s) return unexpected(s.error());
  const char* names[] = {"x", "y", "z", "theta"};
  const std::string a = names[axis];
  SimRun run;
  run.scenario = "identify-" + a;
  run.seed = ctx.seed;
  // quick mode keeps the full 40 s excitation: it runs in a fraction of a second, and the tests
  // then check the same identification as the full run
  auto rec = simulate(ctx, experiment, run);
  if (!rec) return unexpected(rec.error());
  auto t = column(*rec, "time");
  auto x = column(*rec, a + "_position");
  auto u = column(*rec, a + "_command");
  if (!t || !x || !u)
    return unexpected(ErrorCode::RunFailed, std::string(experiment) + ": columns");
  ident::IdentifyOptions opt;
  opt.method = ident::Method::Aml;
  opt.force_constant = ctx.config.controller.drive.force_constant[axis];
  opt.current_max = ctx.config.controller.drive.current_max[axis];
  // the drive's current-loop time constant is a datasheet value, told to the identification
  // as K_f is, from the controller's side of the config, never from the simulated truth
  // (docs/identification.md: without it f_v of y comes out about 12 % low)
  opt.command_lag = ctx.config.controller.drive.current_time_constant[axis];
  auto fit = ident::identify_axis(*t, *x, *u, opt);
  if (!fit) {
    return unexpected(fit.error().code,
                      std::string(experiment) + ": identify " + a + ": " + fit.error().message);
  }
  opt.method = ident::Method::Ls;
  auto ls = ident::identify_axis(*t, *x, *u, opt);
  if (!ls) {
    return unexpected(ls.error().code,
                      std::string(experiment) + ": identify " + a + " (LS): " + ls.error().message);
  }
  AxisIdentification out;
  out.fit = std::move(*fit);
  out.fit_ls = std::move(*ls);
  const auto& plant = (*s)->device.plant.axes[static_cast<std::size_t>(axis)];
  out.true_mass = plant.mass;
  out.true_viscous = plant.viscous;
  out.true_coulomb = plant.coulomb;
  return out;
}

Expected<IdentifiedModel> identify_model(const Context& ctx) {
  IdentifiedModel model;
  for (int axis : kIdentifiedAxes) {
    auto f = identify_simulated(ctx, "model identification", axis);
    if (!f) return unexpected(f.error());
    if (!f->fit.warnings.empty() || !f->fit.mass || !f->fit.viscous || !f->fit.coulomb) {
      std::string why;
      for (const auto& w : f->fit.warnings)
        why += (why.empty() ? "" : "; ") + w;
      return unexpected(ErrorCode::RunFailed,
                        "model identification of " + std::string(kIadAxisNames[axis]) +
                            " cannot be trusted: " + (why.empty() ? "no SI values" : why));
    }
    model.axes[static_cast<std::size_t>(axis)] = std::move(*f);
  }
  return model;
}

Context with_identified_model(Context ctx, IdentifiedModel model) {
  auto& m = ctx.config.controller.model;
  for (int axis : kIdentifiedAxes) {
    const auto& a = model.axes[static_cast<std::size_t>(axis)];
    if (!a) continue;
    m.mass[axis] = *a->fit.mass;
    m.viscous[axis] = *a->fit.viscous;
    m.coulomb[axis] = *a->fit.coulomb;
  }
  ctx.identified = std::move(model);
  return ctx;
}

Expected<Tracking> track(const Context& ctx, std::string_view experiment, const SimRun& run,
                         int axis, double transient_s) {
  auto rec = simulate(ctx, experiment, run);
  if (!rec) return unexpected(rec.error());
  const char* names[] = {"x", "y", "z", "theta"};
  const std::string a = names[axis];
  auto t = column(*rec, "time");
  auto vd = column(*rec, a + "_velocity_desired");
  auto v = column(*rec, a + "_velocity");
  auto u = column(*rec, a + "_command");
  auto vtrue = column(*rec, a + "_drive_velocity");
  if (!t) return unexpected(t.error());
  if (!vd) return unexpected(vd.error());
  if (!v) return unexpected(v.error());
  if (!u) return unexpected(u.error());
  if (!vtrue) return unexpected(vtrue.error());
  Tracking out;
  out.time.assign(t->begin(), t->end());
  out.velocity_desired.assign(vd->begin(), vd->end());
  out.velocity.assign(v->begin(), v->end());
  out.command.assign(u->begin(), u->end());
  std::vector<double> e(out.time.size());
  for (std::size_t k = 0; k < e.size(); ++k)
    e[k] = out.velocity_desired[k] - out.velocity[k];
  auto ef = lowpass(e, 5.0, rec->period);
  if (!ef) return unexpected(ef.error());
  out.error = std::move(*ef);
  auto un = highpass(out.command, 20.0, rec->period);
  if (!un) return unexpected(un.error());
  out.command_noise = std::move(*un);
  out.begin = static_cast<std::size_t>(std::lround(transient_s / rec->period));
  out.error_rms = rms(out.error, out.begin);
  out.noise_rms = rms(out.command_noise, out.begin);
  out.command_rms = rms(out.command, out.begin);
  std::size_t stuck = 0, n = 0;
  for (std::size_t k = out.begin; k < out.time.size(); ++k, ++n) {
    if (std::fabs((*vtrue)[k]) < 0.002) ++stuck;
    out.velocity_peak = std::max(out.velocity_peak, std::fabs(out.velocity_desired[k]));
  }
  out.stuck_fraction = n > 0 ? static_cast<double>(stuck) / static_cast<double>(n) : std::nan("");
  return out;
}

double axis_ratio(std::span<const double> x, std::span<const double> y, std::size_t begin,
                  std::size_t end) {
  end = std::min({end, x.size(), y.size()});
  if (begin + 2 > end) return std::nan("");
  const auto n = static_cast<double>(end - begin);
  double mx = 0.0, my = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    const double dx = x[k] - mx, dy = y[k] - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  sxx /= n;
  syy /= n;
  sxy /= n;
  const double tr = 0.5 * (sxx + syy);
  const double disc = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
  const double lmax = tr + disc, lmin = std::max(0.0, tr - disc);
  return lmax > 0.0 ? std::sqrt(lmin / lmax) : std::nan("");
}

}  // namespace iad::experiments
