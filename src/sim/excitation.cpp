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

Expected<Multisine> Multisine::create(const ExcitationParams& params, int axis, double period) {
  Validator v;
  params.validate(v);
  v.check(axis >= 0 && axis < 4, "axis", "must be in [0, 4) (got " + std::to_string(axis) + ")");
  v.check(period > 0.0, "period", "must be > 0");
  if (!v.ok()) return unexpected(v.to_error("multisine"));

  MultisineParams m;
  m.frequencies_hz = kExcitationFrequencies;
  Rng rng(params.phase_seed);
  for (double& phi : m.phases)
    phi = kTwoPi * rng.uniform();
  m.duration = params.duration;
  m.fade = params.fade;
  m.center = 0.0;
  const auto a = static_cast<Eigen::Index>(axis);
  m.max_velocity = params.velocity_max[a];
  m.max_acceleration = params.acceleration_max[a];
  m.max_excursion = params.stroke_max[a];
  m.period = period;
  auto signal = iad::Multisine::create(m);
  if (!signal) return unexpected(signal.error());
  return Multisine(*signal);
}

Multisine::Sample Multisine::sample(double t) const noexcept {
  const ReferenceSample r = signal_.at(t);
  return {r.x, r.xd, r.xdd};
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
