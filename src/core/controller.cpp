#include "iad/core/controller.hpp"

#include <cmath>

namespace iad {

// ------------------------------------------------------------------------------------------
// parameters

template <int N>
double ControllerParams<N>::drive_deceleration(int i) const noexcept {
  const double m = model.mass[i] + model.payload_inertia[i] * model.payload_max;
  const double weight = std::fabs(model.gravity[i]) * (model.mass[i] + model.payload_max);
  return (drive.force_constant[i] * drive.current_max[i] + model.coulomb[i] - weight) / m;
}

template <int N>
double ControllerParams<N>::drive_acceleration(int i) const noexcept {
  const double m = model.mass[i] + model.payload_inertia[i] * model.payload_max;
  const double weight = std::fabs(model.gravity[i]) * (model.mass[i] + model.payload_max);
  return (drive.force_constant[i] * drive.current_max[i] - model.coulomb[i] - weight) / m;
}

template <int N>
double ControllerParams<N>::stop_deceleration(int i) const noexcept {
  const double drive_limit = drive_deceleration(i);
  const double a =
      acceleration.mode == AccelerationLimitMode::Off ? drive_limit : acceleration.decel[i];
  return std::fmin(a, drive_limit);
}

template <int N>
double ControllerParams<N>::loop_lag(int i) const noexcept {
  const double m = model.mass[i];
  const double mp = model.payload_inertia[i] * model.payload_max;
  const double kf = drive.force_constant[i];
  switch (type) {
    case ControllerType::Pid:
      return (m + mp) / (kf * pid.kp[i] + model.viscous[i]);
    case ControllerType::ComputedTorque:
      return ((1.0 - computed_torque.beta_inertia[i]) * m + mp) /
             (kf * computed_torque.feedback_gain[i] + model.viscous[i]);
    case ControllerType::OpenLoop:
      break;
  }
  return 0.0;  // open loop: the model feeds the whole ramp forward, nothing is left to lag
}

template <int N>
double ControllerParams<N>::ramp_deceleration(int i, double push) const noexcept {
  const double m = model.mass[i] + model.payload_inertia[i] * model.payload_max;
  const double a = stop_deceleration(i);
  return std::fmax(0.25 * a, a - std::fmax(0.0, push) / m);
}

template <int N>
double ControllerParams<N>::stopping_distance(int i, double v, double a,
                                              double push) const noexcept {
  if (!(v > 0.0)) return 0.0;
  const double j = safety.stop_jerk[i];
  const double a0 = std::fmax(0.0, a);
  const double t1 = a0 / j;
  const double v1 = v + a0 * t1 / 2.0;
  const double d1 = v * t1 + a0 * t1 * t1 / 2.0 - j * t1 * t1 * t1 / 6.0;
  return d1 + v1 * (3.0 * period + loop_lag(i)) +
         iad::stopping_distance(v1, ramp_deceleration(i, push), j);
}

template <int N>
void ControllerParams<N>::validate(Validator& v) const {
  v.check(period > 0.0 && period <= 1.0, "period",
          "must be in (0, 1] s (got " + format_number(period) + ")");
  if (!(period > 0.0 && period <= 1.0)) return;
  auto section = [&](const char* name, const auto& params) {
    Validator c = v.child(name);
    params.validate(c);
  };
  auto timed = [&](const char* name, const auto& params) {
    Validator c = v.child(name);
    params.validate(c, period);
  };
  timed("input", input);
  timed("force", force);
  section("admittance", admittance);
  section("variable_admittance", variable_admittance);
  {
    Validator c = v.child("variable_admittance");
    variable_admittance.validate_nominal(c, admittance.damping);
  }
  section("saturation", saturation);
  section("acceleration", acceleration);
  section("acceleration", jerk);  // jerk_limit lives in the acceleration section
  section("virtual_limits", virtual_limits);
  section("pid", pid);
  timed("computed_torque", computed_torque);
  section("model", model);
  section("drive", drive);
  section("safety", safety);
  timed("payload_estimation", payload_estimation);

  // checks that span sections
  for (int i = 0; i < N; ++i) {
    // what the drive can do over the payload range (model.payload_max)
    const double m0 = model.mass[i];
    const double kfi = drive.force_constant[i] * drive.current_max[i];
    const double weight0 = std::fabs(model.gravity[i]) * m0;
    if (!(kfi - model.coulomb[i] - weight0 > 0.0)) {
      v.fail(Validator::indexed("drive.current_max", i),
             "K_f I_max = " + format_number(kfi) +
                 " N cannot move the axis against its friction and weight at zero payload");
    } else if (!(drive_deceleration(i) > 0.0)) {
      v.fail(Validator::indexed("model.payload_max", i),
             "the drive cannot hold the axis at the full payload: K_f I_max = " +
                 format_number(kfi) + " N");
    }
    if (acceleration.mode != AccelerationLimitMode::Off && kfi > 0.0) {
      const double a0 = (kfi + model.coulomb[i] - weight0) / m0;
      if (acceleration.decel[i] > a0) {
        v.fail(Validator::indexed("acceleration.decel", i),
               "must be <= " + format_number(a0) +
                   " m/s², what the drive can decelerate even at zero payload ((K_f I_max + f_c "
                   "- weight) / M; got " +
                   format_number(acceleration.decel[i]) + ")");
      }
      const double ap0 = (kfi - model.coulomb[i] - weight0) / m0;
      if (acceleration.accel[i] > ap0) {
        v.fail(Validator::indexed("acceleration.accel", i),
               "must be <= " + format_number(ap0) +
                   " m/s², what the drive can accelerate even at zero payload ((K_f I_max - f_c "
                   "- weight) / M; got " +
                   format_number(acceleration.accel[i]) + ")");
      }
    }
    // SLS must leave room for the saturation, or normal operation trips it
    if (saturation.shape != SaturationShape::None && safety.speed_limit[i] <= saturation.limit[i]) {
      v.fail(Validator::indexed("safety.speed_limit", i),
             "must exceed saturation.limit " + format_number(saturation.limit[i]) + " (got " +
                 format_number(safety.speed_limit[i]) + ")");
    }
    // the payload estimate widens the weight-carrying axis's standstill window, never narrows it
    if (payload_estimation.enabled && model.gravity[i] != 0.0 &&
        payload_estimation.standstill_window_max < safety.standstill_window[i]) {
      v.fail("payload_estimation.standstill_window_max",
             "must be at least safety.standstill_window " +
                 format_number(safety.standstill_window[i]) + " of the axis with gravity (got " +
                 format_number(payload_estimation.standstill_window_max) + ")");
    }
    // a weight-carrying axis without a brake cannot be given STO: its load would fall
    if (model.gravity[i] != 0.0 && !safety.brake[static_cast<std::size_t>(i)]) {
      for (const FaultInfo& f : kFaultTable) {
        if (safety.function(f.fault)[static_cast<std::size_t>(i)] == StopFunction::STO) {
          v.fail(Validator::indexed(std::string("safety.functions.") + f.key, i),
                 "sto would drop the load of an axis with gravity and no brake (use ss1 or ss2, "
                 "or give the axis a brake)");
        }
      }
    }
    // the plausibility range of the encoders holds the workspace with its tolerance
    if (virtual_limits.enabled) {
      const double lo = virtual_limits.lower[i] - safety.bound_tolerance[i];
      const double hi = virtual_limits.upper[i] + safety.bound_tolerance[i];
      if (input.position_min[i] > lo) {
        v.fail(Validator::indexed("input.position_min", i),
               "must be <= virtual_limits.lower - safety.bound_tolerance = " + format_number(lo) +
                   " (got " + format_number(input.position_min[i]) + ")");
      }
      if (input.position_max[i] < hi) {
        v.fail(Validator::indexed("input.position_max", i),
               "must be >= virtual_limits.upper + safety.bound_tolerance = " + format_number(hi) +
                   " (got " + format_number(input.position_max[i]) + ")");
      }
    }
  }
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
std::vector<Violation> ControllerParams<N>::advisories() const {
  std::vector<Violation> out;
  for (int i = 0; i < N; ++i) {
    const double ad = drive_deceleration(i);
    if (acceleration.mode != AccelerationLimitMode::Off && acceleration.decel[i] > ad) {
      out.push_back({Validator::indexed("acceleration.decel", i),
                     "holds only for payloads lighter than model.payload_max " +
                         format_number(model.payload_max) + " kg: the drive decelerates " +
                         format_number(ad) +
                         " m/s² at the full payload; the stop functions and SLP plan with that"});
    }
    const double aa = drive_acceleration(i);
    if (acceleration.mode != AccelerationLimitMode::Off && acceleration.accel[i] > aa) {
      out.push_back({Validator::indexed("acceleration.accel", i),
                     "holds only for payloads lighter than model.payload_max " +
                         format_number(model.payload_max) + " kg: the drive accelerates " +
                         format_number(aa) + " m/s² at the full payload"});
    }
    if (model.gravity[i] != 0.0 && !safety.brake[static_cast<std::size_t>(i)]) {
      out.push_back({Validator::indexed("safety.brake", i),
                     "an axis with gravity and no brake: its SS1 ends in SOS (power stays on)"});
    }
  }
  return out;
}

// ------------------------------------------------------------------------------------------
// construction

template <int N>
Controller<N>::Controller(const Params& p, std::unique_ptr<DynamicsModel<N>> model, Stages stages)
    : params_(p), model_(std::move(model)), s_(std::move(stages)) {
  brakes_released_.bits = ((1u << N) - 1u) & ~s_.brakes.has_brake().bits;
  for (int i = 0; i < N; ++i) {
    current_step_[i] = p.drive.current_max[i] * p.period / p.safety.invalid_frame_ramp_time;
    // how far from a bound the jerk-replanned braking envelope can bind below v_sat
    const double ab = p.virtual_limits.braking_fraction * p.acceleration.decel[i];
    const double vmax = p.saturation.limit[i] + p.saturation.delta[i];
    envelope_reach_[i] = p.jerk.jerk_limit[i] > 0.0 && ab > 0.0
                             ? 1.01 * iad::stopping_distance(vmax, ab, p.jerk.jerk_limit[i]) + 1e-3
                             : 0.0;
    // back to the computed current no slower than a stop ramp's jerk changes it
    const double m = p.model.mass[i] + p.model.payload_inertia[i] * p.model.payload_max;
    resume_step_[i] = std::fmax(current_step_[i],
                                m * p.safety.stop_jerk[i] * p.period / p.drive.force_constant[i]);
    if (p.model.gravity[i] != 0.0) gravity_axes_.set(i);
    if (p.model.gravity[i] != 0.0 && payload_axis_ < 0) payload_axis_ = i;
  }
  model_payload_ = p.model.payload;
}

template <int N>
Controller<N>::Controller(const Controller& other)
    : params_(other.params_),
      model_(other.model_->clone()),
      s_(other.s_),
      current_step_(other.current_step_),
      resume_step_(other.resume_step_),
      envelope_reach_(other.envelope_reach_),
      gravity_axes_(other.gravity_axes_),
      power_ramp_(other.power_ramp_),
      brakes_holding_(other.brakes_holding_),
      brakes_released_(other.brakes_released_),
      last_sos_violation_(other.last_sos_violation_),
      payload_axis_(other.payload_axis_),
      payload_velocity_(other.payload_velocity_),
      payload_sigma_peak_(other.payload_sigma_peak_),
      payload_residual_(other.payload_residual_),
      payload_moving_(other.payload_moving_),
      model_payload_(other.model_payload_),
      enabled_(other.enabled_),
      sequence_(other.sequence_),
      last_(other.last_) {}

template <int N>
void Controller<N>::adopt_tuning(Controller& tuned, const Vec<N>& position) noexcept {
  const Vec<N> vs = s_.admittance.velocity();
  const Vec<N> ref = s_.limits.reference();
  const bool limits_were_on = params_.virtual_limits.enabled;
  std::swap(s_.admittance, tuned.s_.admittance);
  s_.admittance.reset(vs);
  std::swap(s_.variable, tuned.s_.variable);
  s_.variable.reset(vs);
  std::swap(s_.limits, tuned.s_.limits);
  s_.limits.reset(limits_were_on ? ref : position);
  std::swap(s_.position, tuned.s_.position);
  if (s_.velocity.index() != tuned.s_.velocity.index()) {
    std::swap(s_.velocity, tuned.s_.velocity);
    std::visit([&](auto& c) { c.reset(*model_, position); }, s_.velocity);
  }
  std::swap(params_, tuned.params_);
}

template <int N>
Expected<Controller<N>> Controller<N>::create(const Params& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("controller"));
  auto model = DecoupledAxesModel<N>::create(params.model);
  if (!model) return unexpected(model.error());
  return create(params, std::make_unique<DecoupledAxesModel<N>>(std::move(*model)));
}

namespace {
template <class T>
bool take(Expected<T>& e, Error& err) {
  if (e) return true;
  err = e.error();
  return false;
}
}  // namespace

template <int N>
Expected<Controller<N>> Controller<N>::create(const Params& params,
                                              std::unique_ptr<DynamicsModel<N>> model) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("controller"));
  if (!model) return unexpected(ErrorCode::InvalidArgument, "controller: no dynamics model");
  const double t = params.period;
  const SafetyParams<N>& sp = params.safety;

  AxisMask brakes, keep_power;
  for (int i = 0; i < N; ++i) {
    if (sp.brake[static_cast<std::size_t>(i)]) {
      brakes.set(i);
    } else if (params.model.gravity[i] != 0.0) {
      keep_power.set(i);
    }
  }
  SafePositionParams<N> slp;
  slp.enabled = params.virtual_limits.enabled;
  slp.lower = params.virtual_limits.lower;
  slp.upper = params.virtual_limits.upper;
  slp.tolerance = sp.bound_tolerance;
  slp.stop_jerk = sp.stop_jerk;
  slp.standstill_velocity = sp.standstill_velocity;
  // detection, the command delay and the current loop (three periods), and the velocity
  // loop's lag
  for (int i = 0; i < N; ++i) {
    slp.stop_decel[i] = params.stop_deceleration(i);
    slp.reaction_time[i] = 3.0 * t + params.loop_lag(i);
  }
  SafeStopParams<N> ssp;
  ssp.standstill_velocity = sp.standstill_velocity;
  ssp.settle_time = sp.stop_settle_time;
  ssp.sos_window = sp.sos_window;
  ssp.brake = brakes;
  ssp.keep_power = keep_power;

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

  auto input = InputCheck<N>::create(params.input, sp.missed_periods_max, t);
  auto detectors = SafetyDetectors<N>::create(sp, params.drive.current_max);
  auto speed = SafeSpeed<N>::create(sp.speed_limit);
  auto position = SafePosition<N>::create(slp);
  auto monitor = SafetyMonitor<N>::create(sp, t);
  auto stop = SafeStop<N>::create(ssp);
  auto force = ForceConditioning<N>::create(params.force, t);
  auto limits = VirtualLimits<N>::create(params.virtual_limits, params.acceleration.decel,
                                         params.admittance.damping, t);
  auto variable =
      VariableAdmittance<N>::create(params.variable_admittance, params.admittance.damping, t);
  auto admittance = Admittance<N>::create(params.admittance, t);
  auto acceleration = AccelerationLimits<N>::create(params.acceleration);
  auto saturation = VelocitySaturation<N>::create(params.saturation);
  auto jerk = JerkLimiter<N>::create(params.jerk, t);
  auto velocity = make_velocity_controller();
  auto command = CommandLimits<N>::create(params.drive, t);
  auto brake_control = BrakeControl<N>::create(brakes, sp.brake_engage_time);
  PayloadEstimatorParams pe = params.payload_estimation.estimator;
  pe.payload_max = params.model.payload_max > 0.0 ? params.model.payload_max : pe.payload_max;
  auto payload = PayloadEstimator::create(pe, t, std::min(params.model.payload, pe.payload_max));
  Error err;
  if (!(take(input, err) && take(detectors, err) && take(speed, err) && take(position, err) &&
        take(monitor, err) && take(stop, err) && take(force, err) && take(limits, err) &&
        take(variable, err) && take(admittance, err) && take(acceleration, err) &&
        take(saturation, err) && take(jerk, err) && take(velocity, err) && take(command, err) &&
        take(brake_control, err) && take(payload, err))) {
    return unexpected(err);
  }
  Stages stages{std::move(*input),         std::move(*detectors),    std::move(*speed),
                std::move(*position),      std::move(*monitor),      std::move(*stop),
                std::move(*force),         std::move(*limits),       std::move(*variable),
                std::move(*admittance),    std::move(*acceleration), std::move(*saturation),
                std::move(*jerk),          std::move(*velocity),     std::move(*command),
                std::move(*brake_control), std::move(*payload)};
  return Controller(params, std::move(model), std::move(stages));
}

// ------------------------------------------------------------------------------------------
// one period

template <int N>
CommandFrame<N> Controller<N>::step(const SensorFrame<N>& frame) noexcept {
  // input check: the time, the accepted positions, the velocity estimate
  const Measurement<N> m = s_.input.step(frame);
  const double dt = m.dt > 0.0 ? m.dt : params_.period;
  if (!m.fresh() || (!enabled_ && !m.all_measured())) return unmeasured(m, dt);
  if (!enabled_) enable(m);
  if (m.reacquired.any() || m.rebased) resync(m);

  // the safety functions on the measured state: the faults, the stop of each axis
  const Safety sf = safety(m, dt);

  // the paper's chain and the jerk limiter: v_d and a_d
  CommandFrame<N> out;
  const Motion mo = motion(m, sf.decision, sf.stop, sf.limits, out);
  estimate_payload(m, mo.force, dt);

  // the velocity controller and the command limits
  command(m, mo, out);

  // power: STO, unmeasured axes, the brakes, and the report
  out.safety = report(sf.decision, sf.stop.state, sf.decision.hands_off);
  power(m, sf.stop, dt, out);
  return out;
}

template <int N>
void Controller<N>::resync(const Measurement<N>& m) noexcept {
  s_.stop.interrupt();  // stops restart from the measured state
  for (int i = 0; i < N; ++i) {
    if (m.reacquired.test(i)) s_.limits.resync(i, m.position[i]);
  }
}

template <int N>
typename Controller<N>::Safety Controller<N>::safety(const Measurement<N>& m, double dt) noexcept {
  // the detectors: the input check's, the timed ones, SLS, SLP, the stop ramps
  SafetyObservation<N> obs;
  obs.force_invalid = m.force_invalid;
  obs.force_silent = m.force_silent;
  obs.drive_fault = m.drive_fault;
  obs.position_invalid = m.position_invalid;
  obs.encoder_jump = m.encoder_jump;
  obs.estop = m.estop;
  obs.enabling_released = !m.enabling;
  s_.detectors.observe(m, last_, dt, obs);
  obs.speed_exceeded = s_.speed.step(m.velocity, m.measured);
  Safety sf;
  sf.limits = s_.position.step(m.position, m.velocity, m.measured);
  obs.bound_violation = sf.limits.violation;
  for (int i = 0; i < N; ++i) {
    const double v = m.velocity[i], vd = last_.velocity_desired[i];
    if (last_.safety.ramping.test(i) && std::isfinite(v) &&
        std::fabs(v) > std::fabs(vd) + params_.safety.following_error_max[i]) {
      obs.stop_ramp.set(i);
    }
  }
  obs.sos_violation = last_sos_violation_;

  // the faults, then the stop of each axis
  sf.decision = s_.monitor.observe(obs, dt);
  typename SafeStop<N>::Input si;
  si.request = sf.decision.request;
  si.position = m.position;
  si.velocity = m.velocity;
  for (int i = 0; i < N; ++i) {
    if (m.measured.test(i) && std::isfinite(m.velocity[i])) si.measured.set(i);
    if (last_.velocity_desired[i] == 0.0 && last_.acceleration_desired[i] == 0.0) {
      si.ramp_done.set(i);
    }
  }
  si.brake_holds = brakes_holding_;
  si.moved.bits = obs.standstill_moved.bits | obs.following_error.bits;
  si.dt = dt;
  sf.stop = s_.stop.step(si);
  last_sos_violation_ = sf.stop.sos_violation;
  return sf;
}

template <int N>
void Controller<N>::command(const Measurement<N>& m, const Motion& mo,
                            CommandFrame<N>& out) noexcept {
  VelocityControlInput<N> ci;
  ci.position = m.position;
  ci.velocity = m.velocity;
  ci.velocity_desired = mo.velocity;
  ci.acceleration_desired = mo.acceleration;
  ci.velocity_correction = mo.correction;
  ci.force = mo.force;
  auto ctl = std::visit([&](auto& c) { return c.step(*model_, ci); }, s_.velocity);
  ctl.current -= mo.force_cancel.cwiseQuotient(params_.drive.force_constant);
  const auto cmd = s_.command.step(ctl.current);
  for (int i = 0; i < N; ++i) {
    if (ctl.flags.limited.test(i)) out.axes[i].limit(Stage::VelocityController);
    if (cmd.flags.limited.test(i)) out.axes[i].limit(Stage::CommandLimits);
    if (cmd.flags.invalid.test(i)) out.axes[i].fault(Stage::CommandLimits, Cause::CommandNotFinite);
  }
  out.current = cmd.current;
  out.velocity_desired = mo.velocity;
  out.acceleration_desired = mo.acceleration;
}

template <int N>
void Controller<N>::estimate_payload(const Measurement<N>& m, const Vec<N>& force,
                                     double dt) noexcept {
  if (!params_.payload_estimation.enabled || payload_axis_ < 0) return;
  const int a = payload_axis_;
  const double v = m.velocity[a];
  const double acc = (v - payload_velocity_) / dt;  // NaN after a NaN: the filters restart
  payload_velocity_ = v;
  // a brake that holds or a drive not yet powered is a force the balance lacks: nothing of this
  // period is used, and the filters start again from the first sample without it
  if (brakes_holding_.test(a) || power_ramp_.test(a)) {
    s_.payload.restart();
    payload_residual_ = 0.0;
    payload_moving_ = 0.0;
    return;
  }
  // what cannot support it: an unmeasured axis or a frame not renewed, a saturated current, a
  // latched fault (the device is being stopped)
  const bool usable = m.accepted.test(a) && !m.repeated.test(a) && std::isfinite(v) &&
                      std::fabs(last_.current[a]) < 0.95 * params_.drive.current_max[a] &&
                      s_.monitor.latched().empty();
  PayloadSample ps;
  ps.current = last_.current[a];
  ps.velocity = v;
  ps.acceleration = acc;
  ps.handle_force = force[a];
  ps.force_constant = params_.drive.force_constant[a];
  ps.mass = params_.model.mass[a];
  ps.payload_inertia = params_.model.payload_inertia[a];
  ps.gravity = params_.model.gravity[a];
  Vec<N> vv = Vec<N>::Zero();
  vv[a] = v;
  ps.friction = model_->friction(vv)[a];
  // at rest and in the friction model's transition (|v| < 3/α, below 95 % of f_c) the friction
  // is known only to ±f_c: a residual within that band says nothing of the payload (it would
  // only wander inside it); a larger one (a payload attached, z sinking) is used. The residual
  // is averaged over 50 ms there: the structure's mode rings on after a stop, no payload change
  const double residual = PayloadEstimator::residual(ps, s_.payload.estimate());
  constexpr double kRestResidualTime = 0.05;  // [s]
  if (std::isfinite(residual)) {
    payload_residual_ += dt / (kRestResidualTime + dt) * (residual - payload_residual_);
  }
  // leaving rest, the breakaway (stiction to sliding, the structure's jolt) stays in the
  // regression's low-pass for its settling time 1/f: motion counts once it has lasted that long
  const bool at_rest = !(std::fabs(v) >= 3.0 / params_.model.friction_alpha[a]);  // NaN: at rest
  payload_moving_ = at_rest ? 0.0 : payload_moving_ + dt;
  const bool moving = payload_moving_ >= 1.0 / params_.payload_estimation.estimator.lowpass_hz;
  const bool informative = moving || !(std::fabs(payload_residual_) <= params_.model.coulomb[a]);
  s_.payload.step(ps, usable && informative);
  // the model follows at a bounded rate: the weight bypasses the CT low-pass, so this bounds
  // the command's step
  const double step = params_.payload_estimation.rate_max * dt;
  model_payload_ += std::clamp(s_.payload.estimate() - model_payload_, -step, step);
  model_->set_payload(model_payload_);

  // the standstill window follows the estimate's confidence: wider while it is uncertain (once
  // it has been updated: the prior's spread is no sign of a payload change), the safety
  // section's again once it has settled, from where the axis then is; a window the config
  // turned off stays off
  const PayloadEstimationParams& pp = params_.payload_estimation;
  const double base = params_.safety.standstill_window[a];
  if (!(base > 0.0)) return;
  const double sigma = s_.payload.updated() ? s_.payload.stddev() : 0.0;
  const double range = params_.model.payload_max;
  const double unclamped = s_.payload.unclamped();
  if (!(unclamped > -0.5 * range && unclamped < 1.5 * range)) {
    // no payload the device can carry explains the balance: the window is not widened
    payload_sigma_peak_ = 0.0;
  } else if (sigma < pp.settled_stddev) {
    if (payload_sigma_peak_ > 0.0) s_.detectors.rearm_standstill(a);
    payload_sigma_peak_ = 0.0;
  } else {
    payload_sigma_peak_ = std::fmax(payload_sigma_peak_, sigma);
  }
  const double widened = base + pp.standstill_window_per_kg * payload_sigma_peak_;
  s_.detectors.set_standstill_window(a, std::fmin(pp.standstill_window_max, widened));
}

template <int N>
Vec<N> Controller<N>::safe_current(const Vec<N>& position) const noexcept {
  if (!gravity_axes_.any()) return Vec<N>::Zero();
  return model_->gravity(position).cwiseQuotient(params_.drive.force_constant);
}

template <int N>
void Controller<N>::enable(const Measurement<N>& m) noexcept {
  // at the measured velocity where there is one (a re-enable in motion), else at rest
  Vec<N> v = m.velocity;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) v[i] = 0.0;
  }
  s_.force.reset();
  s_.admittance.reset(v);
  s_.variable.reset(v);
  s_.limits.reset(m.position);
  s_.jerk.reset(v);
  std::visit([&](auto& c) { c.reset(*model_, m.position); }, s_.velocity);
  s_.command.reset(last_.current);
  s_.detectors.reset();
  // re-enabled while a fault is latched: the stops go on from the measured state (an axis in
  // STO stays there, its brake on); otherwise every axis starts normal
  if (s_.monitor.latched().empty()) {
    s_.stop.reset();
  } else {
    s_.stop.interrupt();
  }
  // every axis starts unpowered: its current ramps to the computed one, and a braked axis
  // is released only once its drive holds
  power_ramp_.bits = (1u << N) - 1u;
  last_.velocity_desired = v;
  last_.acceleration_desired.setZero();
  last_.position_reference = m.position;
  enabled_ = true;
}

template <int N>
typename Controller<N>::Motion Controller<N>::motion(const Measurement<N>& m,
                                                     const SafetyDecision<N>& d,
                                                     const typename SafeStop<N>::Output& stop,
                                                     const typename SafePosition<N>::Output& sdi,
                                                     CommandFrame<N>& out) noexcept {
  const SafetyParams<N>& sp = params_.safety;
  std::array<AxisReport, N>& rep = out.axes;
  const Vec<N>& x = m.position;

  // which axes the operator drives: normal, measured, released by its brake
  AxisMask free;
  for (int i = 0; i < N; ++i) {
    if (stop.state[static_cast<std::size_t>(i)] == AxisStop::Normal && m.measured.test(i) &&
        !d.hands_off && brakes_released_.test(i)) {
      free.set(i);
    }
  }
  Vec<N> force = m.force;
  for (int i = 0; i < N; ++i) {
    // a rejected sample's frame contributes nothing; a sample not yet renewed is no reason
    if (!m.accepted.test(i) && !m.repeated.test(i)) {
      force[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }

  // force conditioning (eqs 7-9), virtual limits (53)-(61), admittance under the acceleration
  // interval (51) and the velocity bounds (§7.4, (59)), velocity saturation: the target
  const auto fc = s_.force.step(force, x);
  const Vec<N> vs = s_.admittance.velocity();
  const auto vl = s_.limits.shape(fc.force, x, vs);
  const auto interval = s_.acceleration.interval(vs);
  typename Admittance<N>::Input in;
  in.force = vl.force;
  in.damping = vl.damping;
  if (params_.variable_admittance.enabled) {
    // the damping from the operator's intent, faded out where the virtual limits raise theirs
    in.damping = combine_damping(s_.variable.step(vs).damping, vl.damping,
                                 params_.admittance.damping, params_.virtual_limits.damping);
  }
  in.accel_lo = interval.lo;
  in.accel_hi = interval.hi;
  const Vec<N>& wb = s_.saturation.windup_bound();
  in.velocity_lo = vl.velocity_lo.cwiseMax(-wb);
  in.velocity_hi = vl.velocity_hi.cwiseMin(wb);
  for (int i = 0; i < N; ++i) {
    // SDI: beyond a bound, only motion away from it
    if (sdi.beyond_upper.test(i)) in.velocity_hi[i] = std::fmin(in.velocity_hi[i], 0.0);
    if (sdi.beyond_lower.test(i)) in.velocity_lo[i] = std::fmax(in.velocity_lo[i], 0.0);
  }
  const auto adm = s_.admittance.step(in);
  const auto target = s_.saturation.apply(adm.velocity);

  // the jerk limiter: the paper's target on a free axis; a ramp to rest on the others
  typename JerkLimiter<N>::Input ji = s_.jerk.make_input(target.velocity);
  Vec<N> v0 = s_.jerk.velocity(), a0 = s_.jerk.acceleration();
  bool restart = false;
  for (int i = 0; i < N; ++i) {
    const bool capped = ji.jerk[i] > 0.0 && std::isfinite(ji.jerk[i]);
    if (free.test(i)) {
      if (capped) {
        ji.accel_lo[i] = interval.lo[i];
        ji.accel_hi[i] = interval.hi[i];
        if (params_.saturation.shape != SaturationShape::None) {
          // a target that turns faster than the cap is not overshot past v_sat
          ji.velocity_lo[i] = -params_.saturation.limit[i];
          ji.velocity_hi[i] = params_.saturation.limit[i];
        }
        const Vec<N>& ref = s_.limits.reference();
        const double m_up = params_.virtual_limits.upper[i] - params_.virtual_limits.margin[i];
        const double m_lo = params_.virtual_limits.lower[i] + params_.virtual_limits.margin[i];
        if (params_.virtual_limits.enabled &&
            std::fmin(m_up - ref[i], ref[i] - m_lo) < envelope_reach_[i]) {
          // the braking envelope replanned with the jerk (farther than its reach from both
          // bounds it cannot bind below v_sat)
          const double ab = params_.virtual_limits.braking_fraction * params_.acceleration.decel[i];
          ji.velocity_hi[i] =
              std::fmin(ji.velocity_hi[i], stopping_speed(m_up - ref[i], ab, ji.jerk[i]));
          ji.velocity_lo[i] =
              std::fmax(ji.velocity_lo[i], -stopping_speed(ref[i] - m_lo, ab, ji.jerk[i]));
        }
      }
      if (sdi.beyond_upper.test(i)) ji.velocity_hi[i] = 0.0;
      if (sdi.beyond_lower.test(i)) ji.velocity_lo[i] = 0.0;
      continue;
    }
    // a ramp to rest: at the planned deceleration less the measured push along the motion,
    // never below a quarter of it (the feedback then gives the drive's best)
    const double f = std::isfinite(fc.force[i]) ? fc.force[i] : 0.0;
    const double a = params_.ramp_deceleration(i, f * sign(v0[i]));
    ji.target[i] = 0.0;
    ji.accel_lo[i] = -a;
    ji.accel_hi[i] = a;
    ji.jerk[i] = sp.stop_jerk[i];
    if (stop.resync.test(i) && std::isfinite(m.velocity[i])) {
      // measured again after a gap: the ramp starts where the device is (the current comes
      // back through the power ramp, so the command does not step); otherwise it continues
      // from the command, without a step
      v0[i] = m.velocity[i];
      a0[i] = 0.0;  // unpowered until now: the device coasts
      restart = true;
    }
  }
  if (restart) s_.jerk.reset(v0, a0);
  const auto jl = s_.jerk.step(ji);
  Motion mo;
  mo.velocity = v0;  // v_d[k]
  mo.acceleration = jl.acceleration;
  // the admittance of an axis that is brought to rest follows what is commanded
  Vec<N> vs_next = adm.velocity;
  for (int i = 0; i < N; ++i) {
    if (!free.test(i)) vs_next[i] = jl.velocity[i];
  }
  if (free.bits != (1u << N) - 1u) s_.admittance.reset(vs_next);
  s_.limits.advance(jl.velocity);

  // the position holds: the virtual limits' (61) always, so that a stop does not step the
  // command, and SOS's on a holding axis, from zero where it begins
  mo.correction = vl.velocity_correction;
  mo.force_cancel = vl.force_cancel;
  mo.force = fc.force;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(mo.force[i])) mo.force[i] = 0.0;
    if (stop.state[static_cast<std::size_t>(i)] == AxisStop::Holding) {
      mo.correction[i] += sp.sos_bandwidth[i] * (stop.hold_position[i] - x[i]);
    }
  }

  // per-axis report
  for (int i = 0; i < N; ++i) {
    if (m.cause[i] != Cause::None) rep[i].fault(Stage::Input, m.cause[i]);
    if (fc.flags.invalid.test(i) && !rep[i].faulted.has(Stage::Input)) {
      rep[i].fault(Stage::ForceConditioning, Cause::ForceNotFinite);
    }
    if (vl.flags.limited.test(i) || (adm.velocity_limited.test(i) &&
                                     (vl.velocity_hi[i] < wb[i] || -vl.velocity_lo[i] < wb[i]))) {
      rep[i].limit(Stage::VirtualLimits);
    }
    if (adm.accel_limited.test(i)) rep[i].limit(Stage::AccelerationLimits);
    if (target.flags.limited.test(i)) rep[i].limit(Stage::VelocitySaturation);
    if (jl.flags.limited.test(i) && free.test(i)) rep[i].limit(Stage::JerkLimiter);
  }
  out.position_reference = s_.limits.reference();
  return mo;
}

template <int N>
void Controller<N>::power(const Measurement<N>& m, const typename SafeStop<N>::Output& stop,
                          double dt, CommandFrame<N>& out) noexcept {
  // before enable nothing is powered; after, a weight-carrying axis keeps its gravity
  const Vec<N> safe = enabled_ ? safe_current(m.position) : Vec<N>::Zero();
  AxisMask wanted;
  for (int i = 0; i < N; ++i) {
    const AxisStop st = stop.state[static_cast<std::size_t>(i)];
    double& u = out.current[i];
    const double last = last_.current[i];
    const double step = current_step_[i];
    if (st == AxisStop::TorqueOff) {
      u = 0.0;  // STO: no current that can produce motion
      power_ramp_.set(i);
      wanted.set(i);
    } else if (!m.measured.test(i)) {
      u = last + clamp(safe[i] - last, -step, step);  // to the safe state
      power_ramp_.set(i);
      wanted.set(i);
    } else if (power_ramp_.test(i)) {
      // from unpowered to the computed current, at the same bounded rate (and not before the
      // feedback has a velocity to act on)
      const double up = resume_step_[i];
      if (std::fabs(u - last) > up || !std::isfinite(m.velocity[i])) {
        u = last + clamp(u - last, -up, up);
        wanted.set(i);  // a brake opens only once the drive holds
      } else {
        power_ramp_.bits &= ~(1u << i);
      }
    }
    if (stop.brake.test(i)) wanted.set(i);
  }
  const auto b = s_.brakes.step(wanted, m.fresh(), dt);
  brakes_holding_ = b.holds;
  brakes_released_ = b.released;
  out.brake = b.brake;
  s_.command.reset(out.current);  // the rate limit continues from what was sent
  out.velocity_measured = m.velocity;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(out.velocity_measured[i])) out.velocity_measured[i] = 0.0;
    if (!m.measured.test(i)) out.safety.unmeasured.set(i);
    if (out.safety.stopped() || !m.measured.test(i)) {
      out.axes[i].status = worst_of(out.axes[i].status, Status::Fault);
    }
    out.status = worst_of(out.status, out.axes[i].status);
  }
  if (out.safety.any_latched()) out.status = Status::Fault;
  out.sequence = ++sequence_;
  out.payload_estimate = model_payload_;
  last_ = out;
}

template <int N>
CommandFrame<N> Controller<N>::unmeasured(const Measurement<N>& m, double dt) noexcept {
  // nothing is measured: the monitor counts the frame, the command ramps to the safe state
  SafetyObservation<N> obs;
  obs.fresh = false;
  obs.time_valid = m.time != FrameTime::NotFinite;
  obs.time_frozen = m.time == FrameTime::Frozen;
  obs.time_jump = m.time == FrameTime::Ahead;
  obs.time_reverse = m.time == FrameTime::Backward;
  obs.estop = m.estop;
  obs.enabling_released = !m.enabling;
  obs.drive_fault = m.drive_fault;  // the device's word, whatever the frame's time
  if (m.fresh()) {                  // fresh but not every position valid yet: not enabled
    obs.fresh = true;
    obs.position_invalid = m.position_invalid;
    obs.force_invalid = m.force_invalid;
    obs.force_silent = m.force_silent;
  }
  const SafetyDecision<N> d = s_.monitor.observe(obs, dt);
  // the stops see no axis measured: STO acts at once, a ramp waits for the measurement
  typename SafeStop<N>::Input si;
  si.request = d.request;
  si.position = m.position;
  si.velocity = m.velocity;
  si.brake_holds = brakes_holding_;
  si.dt = dt;
  const auto stop = s_.stop.step(si);
  s_.stop.interrupt();
  CommandFrame<N> out = last_;
  out.axes = {};
  Measurement<N> none = m;
  none.measured = AxisMask{};
  none.accepted = AxisMask{};
  out.safety = report(d, stop.state, false);
  for (int i = 0; i < N; ++i) {
    out.axes[i].fault(Stage::Input,
                      m.cause[i] != Cause::None ? m.cause[i] : Cause::PositionNotFinite);
  }
  out.frame_cause = m.fresh() ? Cause::None : m.cause[0];
  out.current = last_.current;
  power(none, stop, params_.period, out);
  return out;
}

template <int N>
SafetyReport Controller<N>::report(const SafetyDecision<N>& d, const std::array<AxisStop, N>& state,
                                   bool hands_off) const noexcept {
  SafetyReport r;
  r.active = d.active;
  r.latched = d.latched;
  r.axes = d.axes;
  r.first = s_.monitor.first();
  for (int i = 0; i < N; ++i) {
    switch (state[static_cast<std::size_t>(i)]) {
      case AxisStop::Ramping:
        r.ramping.set(i);
        break;
      case AxisStop::Holding:
        r.holding.set(i);
        break;
      case AxisStop::TorqueOff:
        r.torque_off.set(i);
        break;
      case AxisStop::Normal:
        break;
    }
  }
  r.mode = r.ramping.any()      ? SafetyMode::Stopping
           : r.holding.any()    ? SafetyMode::Holding
           : r.torque_off.any() ? SafetyMode::Stopped
           : hands_off          ? SafetyMode::HandsOff
                                : SafetyMode::Normal;
  return r;
}

template <int N>
bool Controller<N>::reset_faults() noexcept {
  if (!s_.monitor.reset_faults()) return false;
  s_.detectors.reset();
  return true;
}

#define IAD_INSTANTIATE(N)             \
  template struct ControllerParams<N>; \
  template class Controller<N>;
IAD_INSTANTIATE(1)
IAD_INSTANTIATE(2)
IAD_INSTANTIATE(3)
IAD_INSTANTIATE(4)
IAD_INSTANTIATE(6)
#undef IAD_INSTANTIATE

}  // namespace iad
