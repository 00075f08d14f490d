#include "iad/core/controller_params.hpp"

#include <cmath>
#include <string>

namespace iad {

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
  timed("stability", stability);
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
  section("release_hold", release_hold);
  section("load_feedback", load_feedback);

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
    // the encoder's plausible acceleration holds what the drive, the push and the weight can do
    const double a_dev = (kfi + model.coulomb[i] + input.force_max[i] +
                          std::fabs(model.gravity[i]) * (m0 + model.payload_max)) /
                         m0;
    if (input.acceleration_max[i] > 0.0 && input.acceleration_max[i] < a_dev) {
      v.fail(Validator::indexed("input.acceleration_max", i),
             "must be >= " + format_number(a_dev) +
                 " m/s², what the drive, the friction, the largest force and the weight can give "
                 "the axis ((K_f I_max + f_c + force_max + |g| (M + m_p,max)) / M; got " +
                 format_number(input.acceleration_max[i]) + ")");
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

template <int N>
SafePositionParams<N> ControllerParams<N>::safe_position() const noexcept {
  SafePositionParams<N> slp;
  slp.enabled = virtual_limits.enabled;
  slp.lower = virtual_limits.lower;
  slp.upper = virtual_limits.upper;
  slp.tolerance = safety.bound_tolerance;
  slp.stop_jerk = safety.stop_jerk;
  slp.standstill_velocity = safety.standstill_velocity;
  // detection, the command delay and the current loop (three periods), and the velocity
  // loop's lag
  for (int i = 0; i < N; ++i) {
    slp.stop_decel[i] = stop_deceleration(i);
    slp.reaction_time[i] = 3.0 * period + loop_lag(i);
  }
  return slp;
}

template <int N>
SafeStopParams<N> ControllerParams<N>::safe_stop() const noexcept {
  SafeStopParams<N> ssp;
  ssp.standstill_velocity = safety.standstill_velocity;
  ssp.settle_time = safety.stop_settle_time;
  ssp.sos_window = safety.sos_window;
  for (int i = 0; i < N; ++i) {
    if (safety.brake[static_cast<std::size_t>(i)]) {
      ssp.brake.set(i);
    } else if (model.gravity[i] != 0.0) {
      ssp.keep_power.set(i);
    }
  }
  return ssp;
}

template <int N>
PowerStageParams<N> ControllerParams<N>::power() const noexcept {
  PowerStageParams<N> pp;
  for (int i = 0; i < N; ++i) {
    pp.safe_step[i] = drive.current_max[i] * period / safety.invalid_frame_ramp_time;
    // back to the computed current no slower than a stop ramp's jerk changes it
    const double m = model.mass[i] + model.payload_inertia[i] * model.payload_max;
    pp.resume_step[i] =
        std::fmax(pp.safe_step[i], m * safety.stop_jerk[i] * period / drive.force_constant[i]);
    if (safety.brake[static_cast<std::size_t>(i)]) pp.brake.set(i);
    // the currents that hold the axis over the payload range
    const double lo = model.gravity[i] * model.mass[i] / drive.force_constant[i];
    const double hi =
        model.gravity[i] * (model.mass[i] + model.payload_max) / drive.force_constant[i];
    pp.hold.current_lo[i] = std::fmin(lo, hi);
    pp.hold.current_hi[i] = std::fmax(lo, hi);
  }
  pp.brake_engage_time = safety.brake_engage_time;
  pp.hold.stiffness = release_hold.stiffness;
  pp.hold.damping = release_hold.damping;
  pp.hold.integral = release_hold.integral;
  pp.hold.time = release_hold.time;
  pp.hold.current_max = drive.current_max;
  pp.quick_stop_time = safety.quick_stop_time;
  pp.standstill_velocity = safety.standstill_velocity;
  return pp;
}

template <int N>
PayloadSupervisorParams<N> ControllerParams<N>::payload() const {
  PayloadSupervisorParams<N> pp;
  pp.estimation = payload_estimation;
  pp.model = model;
  pp.drive = drive;
  pp.standstill_window = safety.standstill_window;
  return pp;
}

template <int N>
LoadFeedbackParams<N> ControllerParams<N>::load() const noexcept {
  LoadFeedbackParams<N> lp = load_feedback;
  lp.gravity = model.gravity;
  lp.current_max = drive.current_max;
  for (int i = 0; i < N; ++i) {
    const double kf = drive.force_constant[i];
    if (!(kf > 0.0)) continue;
    lp.inertia[i] = (model.mass[i] + model.payload_inertia[i] * model.payload_max) / kf;
    lp.coulomb[i] = std::fabs(model.coulomb[i]) / kf;
    lp.viscous[i] = std::fabs(model.viscous[i]) / kf;
  }
  return lp;
}

#define IAD_INSTANTIATE(N) template struct ControllerParams<N>;
IAD_FOR_EACH_AXES(IAD_INSTANTIATE)
#undef IAD_INSTANTIATE

}  // namespace iad
