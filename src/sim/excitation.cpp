#include "iad/sim/excitation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "iad/sim/random.hpp"

namespace iad::sim {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

void ExcitationParams::validate(Validator& v) const {
  v.in_range("duration", duration, 5.0, 3600.0);
  v.check(fade >= 0.0 && fade < 0.5 * duration, "fade",
          "must be in [0, duration / 2) (got " + format_number(fade) + ")");
  v.positive("velocity_max", velocity_max);
  v.positive("acceleration_max", acceleration_max);
  v.positive("stroke_max", stroke_max);
  v.non_negative("kv", kv);
  v.non_negative("kx", kx);
}

Multisine::Sample Multisine::unscaled(double t) const noexcept {
  // the sum and its derivatives
  double g = 0.0, gd = 0.0, gdd = 0.0;
  for (std::size_t i = 0; i < kExcitationFrequencies.size(); ++i) {
    const double f = kExcitationFrequencies[i];
    const double arg = kTwoPi * f * t + phases_[i];
    const double s = std::sin(arg);
    const double c = std::cos(arg);
    g += s / f;
    gd += kTwoPi * c;
    gdd -= kTwoPi * kTwoPi * f * s;
  }
  // linear fade-in and fade-out w(t)
  double w = 0.0, wd = 0.0;
  if (t >= 0.0 && t <= duration_) {
    w = 1.0;
    if (fade_ > 0.0 && t < fade_) {
      w = t / fade_;
      wd = 1.0 / fade_;
    } else if (fade_ > 0.0 && t > duration_ - fade_) {
      w = (duration_ - t) / fade_;
      wd = -1.0 / fade_;
    }
  }
  return {w * g, wd * g + w * gd, 2.0 * wd * gd + w * gdd};
}

Expected<Multisine> Multisine::create(const ExcitationParams& params, int axis, double period) {
  Validator v;
  params.validate(v);
  v.check(axis >= 0 && axis < 4, "axis", "must be in [0, 4) (got " + std::to_string(axis) + ")");
  v.check(period > 0.0, "period", "must be > 0");
  if (!v.ok()) return unexpected(v.to_error("multisine"));

  Multisine m;
  m.duration_ = params.duration;
  m.fade_ = params.fade;
  Rng rng(params.phase_seed);
  for (double& phi : m.phases_)
    phi = kTwoPi * rng.uniform();

  // the scale from the peaks of the unscaled signal over the run
  double xmax = 0.0, vmax = 0.0, amax = 0.0;
  const auto n = static_cast<std::size_t>(std::ceil(params.duration / period));
  for (std::size_t k = 0; k <= n; ++k) {
    const Sample s = m.unscaled(static_cast<double>(k) * period);
    xmax = std::max(xmax, std::fabs(s.position));
    vmax = std::max(vmax, std::fabs(s.velocity));
    amax = std::max(amax, std::fabs(s.acceleration));
  }
  const auto a = static_cast<std::size_t>(axis);
  double scale = params.stroke_max[static_cast<Eigen::Index>(a)] / xmax;
  scale = std::min(scale, params.velocity_max[static_cast<Eigen::Index>(a)] / vmax);
  scale = std::min(scale, params.acceleration_max[static_cast<Eigen::Index>(a)] / amax);
  m.scale_ = scale;
  return m;
}

Multisine::Sample Multisine::sample(double t) const noexcept {
  const Sample s = unscaled(t);
  return {scale_ * s.position, scale_ * s.velocity, scale_ * s.acceleration};
}

ExcitationController::ExcitationController(const ExcitationParams& p, int axis, Multisine ref,
                                           const Vec<4>& imax, const Vec<4>& hold, double period)
    : params_(p),
      axis_(axis),
      reference_(ref),
      current_max_(imax),
      hold_current_(hold),
      period_(period) {}

Expected<ExcitationController> ExcitationController::create(const ExcitationParams& params,
                                                            int axis, const Vec<4>& current_max,
                                                            const Vec<4>& hold_current,
                                                            double period) {
  auto ref = Multisine::create(params, axis, period);
  if (!ref) return unexpected(ref.error());
  Validator v;
  v.positive("current_max", current_max);
  v.finite("hold_current", hold_current);
  if (!v.ok()) return unexpected(v.to_error("excitation"));
  return ExcitationController(params, axis, *ref, current_max, hold_current, period);
}

CommandFrame<4> ExcitationController::step(const SensorFrame<4>& frame) noexcept {
  CommandFrame<4> out;
  if (!started_) {
    started_ = true;
    start_time_ = frame.time;
    centre_ = frame.position;
    previous_ = frame.position;
  }
  const double t = frame.time - start_time_;
  const Multisine::Sample r = reference_.sample(t);
  for (int i = 0; i < 4; ++i) {
    double x = frame.position[i];
    if (!std::isfinite(x)) x = previous_[i];
    const double v_hat = (x - previous_[i]) / period_;
    previous_[i] = x;
    const bool excited = i == axis_;
    const double xr = centre_[i] + (excited ? r.position : 0.0);
    const double vr = excited ? r.velocity : 0.0;
    const double u = params_.kv[i] * (vr - v_hat) + params_.kx[i] * (xr - x) + hold_current_[i];
    out.current[i] = clamp(u, -current_max_[i], current_max_[i]);
    if (out.current[i] != u) {
      out.status = Status::Saturated;
      out.axes[static_cast<std::size_t>(i)].limit(Stage::CommandLimits);
    }
    out.velocity_desired[i] = vr;
    out.acceleration_desired[i] = excited ? r.acceleration : 0.0;
    out.position_reference[i] = xr;
    out.velocity_measured[i] = v_hat;
  }
  return out;
}

}  // namespace iad::sim
