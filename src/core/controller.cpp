#include "iad/core/controller.hpp"

#include <cmath>
#include <numbers>

namespace iad {

template <int N>
void InputLimitsParams<N>::validate(Validator& v, double period) const {
  v.positive("force_max", force_max);
  v.positive("velocity_max", velocity_max);
  for (int i = 0; i < N; ++i) {
    if (!(position_min[i] < position_max[i])) {
      v.fail(Validator::indexed("position_max", i), "must be > position_min " +
                                                        format_number(position_min[i]) + " (got " +
                                                        format_number(position_max[i]) + ")");
    }
    const double fc = velocity_filter_hz[i];
    if (!(fc >= 0.0 && fc < 0.5 / period)) {
      v.fail(
          Validator::indexed("velocity_filter_hz", i),
          "must be in [0, " + format_number(0.5 / period) + ") Hz (got " + format_number(fc) + ")");
    }
  }
}

template <int N>
void ControllerParams<N>::validate(Validator& v) const {
  v.check(period > 0.0 && period <= 1.0, "period",
          "must be in (0, 1] s (got " + format_number(period) + ")");
  if (!(period > 0.0 && period <= 1.0)) return;
  {
    Validator c = v.child("input");
    input.validate(c, period);
  }
  {
    Validator c = v.child("force");
    force.validate(c, period);
  }
  {
    Validator c = v.child("admittance");
    admittance.validate(c);
  }
  {
    Validator c = v.child("saturation");
    saturation.validate(c);
  }
  {
    Validator c = v.child("acceleration");
    acceleration.validate(c);
  }
  {
    Validator c = v.child("virtual_limits");
    virtual_limits.validate(c);
  }
  {
    Validator c = v.child("pid");
    pid.validate(c);
  }
  {
    Validator c = v.child("computed_torque");
    computed_torque.validate(c, period);
  }
  {
    Validator c = v.child("model");
    model.validate(c);
  }
  {
    Validator c = v.child("drive");
    drive.validate(c);
  }
  {
    Validator c = v.child("safety");
    safety.validate(c);
  }

  // checks that span sections
  if (virtual_limits.enabled) {
    if (acceleration.mode == AccelerationLimitMode::Off) {
      v.fail("virtual_limits.enabled",
             "needs acceleration limits (acceleration.mode not off): braking is a fraction of "
             "acceleration.decel");
    }
    if (saturation.shape == SaturationShape::None) {
      v.fail("virtual_limits.enabled",
             "needs a velocity saturation (saturation.shape not none) to bound the approach speed");
    }
    if (acceleration.mode != AccelerationLimitMode::Off &&
        saturation.shape != SaturationShape::None) {
      for (int i = 0; i < N; ++i) {
        const double vmax =
            saturation.limit[i] +
            (saturation.shape == SaturationShape::Clamp ? 0.0 : saturation.delta[i]);
        const double ab = virtual_limits.braking_fraction * acceleration.decel[i];
        const double vj = virtual_limits.approach_speed[i];
        const double need = (vmax * vmax + vj * vj) / (2.0 * ab);
        if (ab > 0.0 && virtual_limits.band[i] < need) {
          v.fail(Validator::indexed("virtual_limits.band", i),
                 "must be >= ((v_sat + δ)² + v_j²) / (2 a_b) = " + format_number(need) +
                     " so that braking starts inside the band (got " +
                     format_number(virtual_limits.band[i]) + ")");
        }
      }
    }
  }
}

template <int N>
Controller<N>::Controller(const Params& p, std::unique_ptr<DynamicsModel<N>> model,
                          ForceConditioning<N> fc, Admittance<N> adm, VelocitySaturation<N> sat,
                          AccelerationLimits<N> acc, VirtualLimits<N> vl, VelocityController ctl,
                          CommandLimits<N> cmd, SafetyMonitor<N> safety)
    : params_(p),
      model_(std::move(model)),
      force_(std::move(fc)),
      admittance_(std::move(adm)),
      saturation_(std::move(sat)),
      acceleration_(std::move(acc)),
      limits_(std::move(vl)),
      velocity_(std::move(ctl)),
      command_(std::move(cmd)),
      safety_(std::move(safety)) {
  for (int i = 0; i < N; ++i) {
    const double fc_hz = p.input.velocity_filter_hz[i];
    velocity_filter_gain_[i] =
        fc_hz > 0.0 ? -std::expm1(-2.0 * std::numbers::pi * fc_hz * p.period) : 1.0;
  }
}

template <int N>
Controller<N>::Controller(const Controller& other)
    : params_(other.params_),
      model_(other.model_->clone()),
      force_(other.force_),
      admittance_(other.admittance_),
      saturation_(other.saturation_),
      acceleration_(other.acceleration_),
      limits_(other.limits_),
      velocity_(other.velocity_),
      command_(other.command_),
      safety_(other.safety_),
      enabled_(other.enabled_),
      last_time_(other.last_time_),
      position_(other.position_),
      position_was_valid_(other.position_was_valid_),
      velocity_estimate_(other.velocity_estimate_),
      velocity_filter_gain_(other.velocity_filter_gain_),
      last_(other.last_),
      following_error_(other.following_error_),
      command_saturated_(other.command_saturated_),
      standstill_moved_(other.standstill_moved_),
      standstill_travel_(other.standstill_travel_),
      runaway_(other.runaway_),
      last_force_(other.last_force_),
      rest_time_(other.rest_time_),
      brake_time_(other.brake_time_) {}

template <int N>
Expected<Controller<N>> Controller<N>::create(const Params& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("controller"));
  auto model = DecoupledAxesModel<N>::create(params.model);
  if (!model) return unexpected(model.error());
  return create(params, std::make_unique<DecoupledAxesModel<N>>(std::move(*model)));
}

template <int N>
Expected<Controller<N>> Controller<N>::create(const Params& params,
                                              std::unique_ptr<DynamicsModel<N>> model) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("controller"));
  if (!model) return unexpected(ErrorCode::InvalidArgument, "controller: no dynamics model");
  const double t = params.period;

  auto fc = ForceConditioning<N>::create(params.force, t);
  if (!fc) return unexpected(fc.error());
  auto adm = Admittance<N>::create(params.admittance, t);
  if (!adm) return unexpected(adm.error());
  auto sat = VelocitySaturation<N>::create(params.saturation);
  if (!sat) return unexpected(sat.error());
  auto acc = AccelerationLimits<N>::create(params.acceleration);
  if (!acc) return unexpected(acc.error());
  auto vl = VirtualLimits<N>::create(params.virtual_limits, params.acceleration.decel,
                                     params.admittance.damping, t);
  if (!vl) return unexpected(vl.error());
  auto cmd = CommandLimits<N>::create(params.drive, t);
  if (!cmd) return unexpected(cmd.error());
  auto safety = SafetyMonitor<N>::create(params.safety, t);
  if (!safety) return unexpected(safety.error());

  const Vec<N>& kf = params.drive.force_constant;
  auto make_velocity_controller = [&]() -> Expected<VelocityController> {
    switch (params.type) {
      case ControllerType::OpenLoop: {
        auto c = OpenLoopController<N>::create(kf);
        if (!c) return unexpected(c.error());
        return VelocityController(std::move(*c));
      }
      case ControllerType::Pid: {
        auto c = PidController<N>::create(params.pid, kf, params.drive.current_max, t);
        if (!c) return unexpected(c.error());
        return VelocityController(std::move(*c));
      }
      case ControllerType::ComputedTorque: {
        auto c = ComputedTorqueController<N>::create(params.computed_torque, kf, t);
        if (!c) return unexpected(c.error());
        return VelocityController(std::move(*c));
      }
    }
    return unexpected(ErrorCode::InvalidArgument, "controller: unknown type");
  };
  auto ctl = make_velocity_controller();
  if (!ctl) return unexpected(ctl.error());

  return Controller(params, std::move(model), std::move(*fc), std::move(*adm), std::move(*sat),
                    std::move(*acc), std::move(*vl), std::move(*ctl), std::move(*cmd),
                    std::move(*safety));
}

template <int N>
void Controller<N>::enable(const SensorFrame<N>& frame) noexcept {
  for (int i = 0; i < N; ++i) {
    const double x = frame.position[i];
    const bool ok = std::isfinite(x) && x >= params_.input.position_min[i] &&
                    x <= params_.input.position_max[i];
    position_[i] = ok ? x : 0.0;
  }
  position_was_valid_ = AxisMask{};
  velocity_estimate_.setZero();
  admittance_.reset();
  force_.reset();
  limits_.reset(position_);
  std::visit([&](auto& c) { c.reset(*model_, position_); }, velocity_);
  command_.reset();
  last_ = CommandFrame<N>{};
  last_.position_reference = position_;
  standstill_travel_.setZero();
  following_error_ = standstill_moved_ = AxisMask{};
  if (!safety_.report().any_latched()) {
    rest_time_.setZero();
    brake_time_.setZero();
    runaway_ = AxisMask{};
  }  // else: re-enabled while latched, the brakes stay as they were
  enabled_ = true;
}

template <int N>
void Controller<N>::apply_brakes(CommandFrame<N>& out, SafetyMode mode, double dt) noexcept {
  const SafetyParams<N>& sp = params_.safety;
  const bool latched =
      mode == SafetyMode::Holding || mode == SafetyMode::Stopping || mode == SafetyMode::Stopped;
  const bool stopped = mode == SafetyMode::Stopped;
  const Vec<N>& vs = admittance_.velocity();
  constexpr double eps = 1e-9;  // the timers add up periods
  bool have_gravity = false;
  Vec<N> g;
  // an axis that moves by itself (standstill or following error) is braked at once; the mask
  // is kept from the period the condition is seen to the end of the latched mode
  if (!latched) runaway_ = AxisMask{};
  runaway_.bits |= standstill_moved_.bits | following_error_.bits;
  for (int i = 0; i < N; ++i) {
    const bool at_rest = latched && vs[i] == 0.0;
    const bool brake =
        sp.brake[i] && at_rest && (rest_time_[i] >= sp.stop_settle_time - eps || runaway_.test(i));
    const bool brake_holds = brake && brake_time_[i] >= sp.brake_engage_time - eps;
    rest_time_[i] = at_rest ? rest_time_[i] + dt : 0.0;
    brake_time_[i] = brake ? brake_time_[i] + dt : 0.0;
    if (brake) out.brake.set(i);
    if (!stopped) continue;
    if (sp.brake[i]) {
      if (brake_holds) out.current[i] = 0.0;
      continue;
    }
    // an axis without a brake that carries a weight (model gravity) keeps holding it at
    // v_d = 0: removing its current would drop the load
    if (!have_gravity) {
      g = model_->gravity(position_);
      have_gravity = true;
    }
    if (g[i] == 0.0) out.current[i] = 0.0;
  }
}

template <int N>
CommandFrame<N> Controller<N>::held(Cause cause) noexcept {
  // the monitor still sees this frame: a stale or non-finite time is one of its detectors
  SafetyObservation<N> obs;
  obs.time_valid = cause != Cause::TimeNotFinite;
  obs.time_advancing = false;
  obs.following_error = following_error_;
  obs.standstill_moved = standstill_moved_;
  obs.command_saturated = command_saturated_;
  const bool at_rest = (admittance_.velocity().array() == 0.0).all();
  const SafetyReport safety = safety_.observe(obs, at_rest);
  CommandFrame<N> out = last_;
  out.safety = safety;
  out.brake = AxisMask{};
  apply_brakes(out, safety.mode, params_.period);  // a held frame is a period of the caller's
  // a held frame never releases a brake: the current it repeats may be a braked axis's zero
  out.brake.bits |= last_.brake.bits;
  out.frame_cause = cause;
  for (int i = 0; i < N; ++i) {
    out.axes[i] = AxisReport{};
    out.axes[i].fault(Stage::Input, cause);
  }
  out.status = Status::InvalidInput;
  return out;
}

template <int N>
CommandFrame<N> Controller<N>::step(const SensorFrame<N>& frame) noexcept {
  // a frame must be newer than the last; otherwise it is stale and the command is held
  if (!std::isfinite(frame.time)) return held(Cause::TimeNotFinite);
  if (enabled_ && !(frame.time > last_time_)) return held(Cause::TimeNotAdvancing);
  int missed_periods = 0;
  if (!enabled_) {
    enable(frame);
  } else {
    const double gap = (frame.time - last_time_) / params_.period;
    if (gap > 1.5) missed_periods = static_cast<int>(std::min(gap, 1e9) + 0.5) - 1;
  }
  last_time_ = frame.time;

  const double t = params_.period;
  const InputLimitsParams<N>& lim = params_.input;
  CommandFrame<N> out;
  std::array<AxisReport, N>& rep = out.axes;

  // input check: reject non-finite and absurd values, estimate the velocity
  Vec<N> force = frame.force;
  Vec<N> vhat;
  AxisMask position_valid;
  SafetyObservation<N> obs;
  obs.missed_periods = missed_periods;
  obs.following_error = following_error_;
  obs.standstill_moved = standstill_moved_;
  obs.command_saturated = command_saturated_;
  const SafetyParams<N>& sp = params_.safety;
  bool hands_off = true;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < N; ++i) {
    const double x = frame.position[i];
    const double f = frame.force[i];
    if (!std::isfinite(f)) {
      rep[i].fault(Stage::Input, Cause::ForceNotFinite);
      obs.force_invalid.set(i);
    } else if (std::fabs(f) > lim.force_max[i]) {
      rep[i].fault(Stage::Input, Cause::ForceOutOfRange);
      obs.force_invalid.set(i);
      force[i] = nan;
    } else {
      if (std::fabs(f) >= sp.force_saturation[i]) obs.force_saturated.set(i);
      if (std::fabs(f) >= sp.hands_off_force[i]) hands_off = false;
    }
    const bool finite_x = std::isfinite(x);
    if (finite_x && x >= lim.position_min[i] && x <= lim.position_max[i]) {
      position_valid.set(i);
    } else {
      rep[i].fault(Stage::Input, finite_x ? Cause::PositionOutOfRange : Cause::PositionNotFinite);
      obs.position_invalid.set(i);
      force[i] = nan;  // an axis without position comes to rest
    }
    if (position_valid.test(i) && position_was_valid_.test(i) &&
        std::fabs(x - position_[i]) > lim.velocity_max[i] * t * (1 + missed_periods)) {
      obs.encoder_jump.set(i);
    }
    if (position_valid.test(i) && params_.virtual_limits.enabled &&
        (x > params_.virtual_limits.upper[i] + sp.bound_tolerance[i] ||
         x < params_.virtual_limits.lower[i] - sp.bound_tolerance[i])) {
      obs.bound_violation.set(i);
    }

    bool have_velocity = false;
    if (frame.has_velocity) {
      const double v = frame.velocity[i];
      if (std::isfinite(v) && std::fabs(v) <= lim.velocity_max[i]) {
        vhat[i] = v;
        have_velocity = true;
      } else {
        rep[i].fault(Stage::Input,
                     std::isfinite(v) ? Cause::VelocityOutOfRange : Cause::VelocityNotFinite);
      }
    }
    if (!have_velocity) {
      if (position_valid.test(i) && position_was_valid_.test(i)) {
        const double raw = (x - position_[i]) / t;
        velocity_estimate_[i] += velocity_filter_gain_[i] * (raw - velocity_estimate_[i]);
        vhat[i] = velocity_estimate_[i];
      } else {
        // no two consecutive valid positions (first sample, or after a gap): no feedback
        vhat[i] = nan;
        velocity_estimate_[i] = 0.0;
      }
    } else {
      velocity_estimate_[i] = vhat[i];
    }
    if (position_valid.test(i)) position_[i] = x;
  }
  position_was_valid_ = position_valid;
  const Vec<N>& x = position_;
  obs.hands_off_now = hands_off;
  obs.force_unchanged = !hands_off && (frame.force.array() == last_force_.array()).all();
  last_force_ = frame.force;

  // safety monitor: the mode of this period (a latched fault or hands-off brings the
  // admittance to rest at the deceleration limit; a stop then removes the current)
  const SafetyReport safety = safety_.observe(obs, (admittance_.velocity().array() == 0.0).all());
  const bool bring_to_rest = safety.mode != SafetyMode::Normal;

  // force conditioning (eqs 7-9)
  const auto fc = force_.step(force, x);

  // virtual limits: gate, damping, envelope and hold from the reference at k (53)-(61)
  const Vec<N> vs = admittance_.velocity();
  const auto vl = limits_.shape(fc.force, x, vs);

  // admittance under the acceleration interval (51) and the velocity bounds (§7.4, (59))
  const auto interval = acceleration_.interval(vs);
  const auto vd_now = saturation_.apply(vs);
  typename Admittance<N>::Input in;
  in.force = vl.force;
  in.damping = vl.damping;
  in.accel_lo = interval.lo;
  in.accel_hi = interval.hi;
  const Vec<N>& wb = saturation_.windup_bound();
  in.velocity_lo = vl.velocity_lo.cwiseMax(-wb);
  in.velocity_hi = vl.velocity_hi.cwiseMin(wb);
  if (bring_to_rest) {
    // decelerate as hard as the acceleration interval allows (a⁻ away from v = 0), toward
    // zero without crossing it
    for (int i = 0; i < N; ++i) {
      const double a = vs[i] > 0.0   ? std::max(interval.lo[i], -params_.acceleration.decel[i])
                       : vs[i] < 0.0 ? std::min(interval.hi[i], params_.acceleration.decel[i])
                                     : 0.0;
      in.force[i] = 0.0;
      in.accel_lo[i] = a;
      in.accel_hi[i] = a;
      in.velocity_lo[i] = std::max(in.velocity_lo[i], std::min(0.0, vs[i]));
      in.velocity_hi[i] = std::min(in.velocity_hi[i], std::max(0.0, vs[i]));
    }
  }
  const auto adm = admittance_.step(in);

  // shaped desired velocity and the consistent desired acceleration (6), reference (60)
  const auto vd_next = saturation_.apply(adm.velocity);
  const Vec<N> ad = (vd_next.velocity - vd_now.velocity) / t;
  limits_.advance(vd_next.velocity);

  // velocity controller
  VelocityControlInput<N> ci;
  ci.position = x;
  ci.velocity = vhat;
  ci.velocity_desired = vd_now.velocity;
  ci.acceleration_desired = ad;
  ci.velocity_correction = vl.velocity_correction;
  auto ctl = std::visit([&](auto& c) { return c.step(*model_, ci); }, velocity_);
  ctl.current -= vl.force_cancel.cwiseQuotient(params_.drive.force_constant);

  // command limits
  const auto cmd = command_.step(ctl.current);

  // per-axis report
  for (int i = 0; i < N; ++i) {
    if (fc.flags.invalid.test(i) && !rep[i].faulted.has(Stage::Input)) {
      rep[i].fault(Stage::ForceConditioning, Cause::ForceNotFinite);
    }
    if (vl.flags.limited.test(i) || (adm.velocity_limited.test(i) &&
                                     (vl.velocity_hi[i] < wb[i] || -vl.velocity_lo[i] < wb[i]))) {
      rep[i].limit(Stage::VirtualLimits);
    }
    if (adm.accel_limited.test(i)) rep[i].limit(Stage::AccelerationLimits);
    if (vd_next.flags.limited.test(i) || vd_now.flags.limited.test(i)) {
      rep[i].limit(Stage::VelocitySaturation);
    }
    if (ctl.flags.limited.test(i)) rep[i].limit(Stage::VelocityController);
    if (cmd.flags.limited.test(i)) rep[i].limit(Stage::CommandLimits);
    if (cmd.flags.invalid.test(i)) rep[i].fault(Stage::CommandLimits, Cause::CommandNotFinite);
    out.status = worst_of(out.status, rep[i].status);
  }

  // for the monitor's timed detectors, next period
  following_error_ = {};
  const AxisMask moved_before = standstill_moved_;
  standstill_moved_ = {};
  command_saturated_ = {};
  for (int i = 0; i < N; ++i) {
    const double vd = vd_now.velocity[i];
    if (std::isfinite(vhat[i]) && std::fabs(vhat[i] - vd) > sp.following_error_max[i]) {
      following_error_.set(i);
    }
    // standstill monitoring: the travel e relative to the reference since |v_d| fell to the
    // standstill velocity. Beyond the window the alarm stays on while the axis still moves by
    // itself, so that a reset is refused.
    const double dv = vhat[i] - vd;
    if (sp.standstill_window[i] > 0.0 && std::isfinite(vhat[i]) &&
        std::fabs(vd) <= sp.standstill_velocity[i]) {
      if (moved_before.test(i)) {
        if (std::fabs(dv) > sp.standstill_velocity[i]) standstill_moved_.set(i);
      } else {
        standstill_travel_[i] += t * dv;
        if (std::fabs(standstill_travel_[i]) > sp.standstill_window[i]) {
          standstill_moved_.set(i);
          standstill_travel_[i] = 0.0;  // re-armed where the axis comes to rest
        }
      }
    } else {
      standstill_travel_[i] = 0.0;
    }
    if (std::fabs(cmd.current[i]) >= params_.drive.current_max[i]) command_saturated_.set(i);
  }

  out.safety = safety;
  out.current = cmd.current;
  // brakes, and a stopped device's current removed (stop category 1)
  apply_brakes(out, safety.mode, t);
  out.velocity_desired = vd_now.velocity;
  out.acceleration_desired = ad;
  out.position_reference = limits_.reference();
  out.velocity_measured = vhat;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(out.velocity_measured[i])) out.velocity_measured[i] = 0.0;
  }
  last_ = out;
  return out;
}

template struct InputLimitsParams<1>;
template struct InputLimitsParams<2>;
template struct InputLimitsParams<3>;
template struct InputLimitsParams<4>;
template struct InputLimitsParams<6>;
template struct ControllerParams<1>;
template struct ControllerParams<2>;
template struct ControllerParams<3>;
template struct ControllerParams<4>;
template struct ControllerParams<6>;
template class Controller<1>;
template class Controller<2>;
template class Controller<3>;
template class Controller<4>;
template class Controller<6>;

}  // namespace iad
