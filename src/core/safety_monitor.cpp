#include "iad/core/safety_monitor.hpp"

namespace iad {

template <int N>
void SafetyParams<N>::validate(Validator& v) const {
  v.positive("force_saturation", force_saturation);
  v.in_range("force_saturation_time", force_saturation_time, 0.0, 1.0);
  v.check(stale_frames_max >= 1, "stale_frames_max",
          "must be >= 1 (got " + std::to_string(stale_frames_max) + ")");
  v.check(missed_periods_max >= 1 && missed_periods_max <= 1000000, "missed_periods_max",
          "must be in [1, 1e6] (got " + std::to_string(missed_periods_max) + ")");
  v.positive("following_error_max", following_error_max);
  v.positive("following_error_time", following_error_time);
  v.non_negative("standstill_velocity", standstill_velocity);
  v.non_negative("standstill_window", standstill_window);
  v.positive("command_saturation_time", command_saturation_time);
  v.non_negative("bound_tolerance", bound_tolerance);
  v.positive("speed_limit", speed_limit);
  v.positive("stop_jerk", stop_jerk);
  v.positive("sos_window", sos_window);
  v.non_negative("sos_bandwidth", sos_bandwidth);
  v.positive("invalid_frame_ramp_time", invalid_frame_ramp_time);
  v.check(overruns_per_second_max >= 0, "overruns_per_second_max",
          "must be >= 0 (got " + std::to_string(overruns_per_second_max) + ")");
  v.non_negative("hands_off_force", hands_off_force);
  v.positive("hands_off_time", hands_off_time);
  v.non_negative("force_stuck_time", force_stuck_time);
  v.non_negative("stop_settle_time", stop_settle_time);
  v.non_negative("ramp_start_tolerance", ramp_start_tolerance);
  v.in_range("brake_engage_time", brake_engage_time, 0.0, 1.0);
  v.non_negative("quick_stop_time", quick_stop_time);
  for (int i = 0; i < N; ++i) {
    const auto fn = [&](Fault f) { return function(f)[static_cast<std::size_t>(i)]; };
    if (fn(Fault::EmergencyStop) != StopFunction::SS1 &&
        fn(Fault::EmergencyStop) != StopFunction::STO) {
      v.fail(Validator::indexed("functions.estop", i),
             std::string("must be ss1 or sto (got ") + to_string(fn(Fault::EmergencyStop)) + ")");
    }
    if (fn(Fault::Enabling) == StopFunction::Warn) {
      v.fail(Validator::indexed("functions.enabling", i),
             "must stop the axis: ss2, ss1 or sto (got warn)");
    }
  }
}

template <int N>
Expected<SafetyMonitor<N>> SafetyMonitor<N>::create(const Params& params, double period) {
  Validator v;
  params.validate(v);
  v.check(period > 0.0, "period", "must be > 0");
  if (!v.ok()) return unexpected(v.to_error("safety"));
  return SafetyMonitor(params, period);
}

template <int N>
SafetyMonitor<N>::SafetyMonitor(const Params& p, double period) : params_(p), period_(period) {
  // the faults that latch: a function other than warn on some axis (enabling never latches)
  for (int f = 0; f < kFaultCount; ++f) {
    const auto fault = static_cast<Fault>(f);
    if (fault == Fault::Enabling) continue;
    for (StopFunction fn : params_.function(fault)) {
      if (fn != StopFunction::Warn) latching_.add(fault);
    }
  }
}

template <int N>
void SafetyMonitor<N>::notify_overrun(int missed) noexcept {
  if (missed > 0) pending_overruns_ += missed;
}

template <int N>
SafetyDecision<N> SafetyMonitor<N>::observe(const SafetyObservation<N>& obs, double dt) noexcept {
  SafetyDecision<N> out;
  if (!params_.enabled) {
    active_ = latched_ = FaultSet{};
    return out;
  }
  FaultSet now;
  if (obs.force_invalid.any()) now.add(Fault::ForceInvalid);
  if (obs.fresh) clamped_time_ = obs.force_clamped.any() ? clamped_time_ + dt : 0.0;
  if (obs.force_clamped.any() && clamped_time_ >= params_.force_saturation_time - 1e-9) {
    now.add(Fault::ForceInvalid);
  }
  if (obs.force_silent.any()) now.add(Fault::ForceSilent);
  if (obs.drive_fault.any()) now.add(Fault::DriveFault);
  if (obs.oscillation.any()) now.add(Fault::Oscillation);
  if (obs.fresh) saturation_time_ = obs.force_saturated.any() ? saturation_time_ + dt : 0.0;
  if (obs.force_saturated.any() && saturation_time_ >= params_.force_saturation_time - 1e-9) {
    now.add(Fault::ForceSaturated);
  }
  if (obs.position_invalid.any()) now.add(Fault::PositionInvalid);
  if (obs.encoder_jump.any()) now.add(Fault::EncoderJump);
  if (!obs.time_valid) now.add(Fault::TimeInvalid);
  stale_count_ = obs.time_frozen ? stale_count_ + 1 : 0;
  if (stale_count_ >= params_.stale_frames_max) now.add(Fault::StaleFrame);
  if (obs.time_jump) now.add(Fault::TimeJump);
  if (obs.time_reverse) now.add(Fault::TimeReverse);
  // the timed detectors count real time, and only while the device is measured
  if (obs.fresh) {
    following_time_ = obs.following_error.any() ? following_time_ + dt : 0.0;
    saturated_time_ = obs.command_saturated.any() ? saturated_time_ + dt : 0.0;
    stuck_time_ = obs.force_unchanged ? stuck_time_ + dt : 0.0;
    hands_off_time_ = obs.hands_off_now ? hands_off_time_ + dt : 0.0;
  }
  if (following_time_ > params_.following_error_time) now.add(Fault::FollowingError);
  if (saturated_time_ > params_.command_saturation_time || obs.weight_unheld.any()) {
    now.add(Fault::CommandSaturated);
  }
  if (params_.force_stuck_time > 0.0 && stuck_time_ >= params_.force_stuck_time) {
    now.add(Fault::ForceStuck);
  }
  if (obs.standstill_moved.any()) now.add(Fault::Standstill);
  if (obs.bound_violation.any()) now.add(Fault::BoundViolation);
  if (obs.speed_exceeded.any()) now.add(Fault::SpeedLimit);
  if (obs.sos_violation.any()) now.add(Fault::SosViolation);
  if (obs.stop_ramp.any()) now.add(Fault::StopRamp);
  if (obs.estop) now.add(Fault::EmergencyStop);
  if (obs.enabling_released) now.add(Fault::Enabling);
  // overruns: counted over one-second windows of the caller's periods
  overruns_in_window_ += pending_overruns_;
  pending_overruns_ = 0;
  window_time_ += period_;
  if (overruns_in_window_ > params_.overruns_per_second_max) now.add(Fault::Overrun);
  if (window_time_ >= 1.0) {
    window_time_ = 0.0;
    overruns_in_window_ = 0;
  }

  // latch, then the strongest function per axis over the latched faults (and enabling); the
  // common period, nothing seen and nothing latched, skips both loops
  const FaultSet to_latch = now & latching_;
  if (!to_latch.empty()) {
    for (int f = 0; f < kFaultCount; ++f) {
      const auto fault = static_cast<Fault>(f);
      if (!to_latch.has(fault)) continue;
      if (latched_.empty()) first_ = fault;
      latched_.add(fault);
    }
  }
  active_ = now;
  FaultSet requesting = latched_;
  if (now.has(Fault::Enabling)) requesting.add(Fault::Enabling);
  for (int f = 0; !requesting.empty() && f < kFaultCount; ++f) {
    const auto fault = static_cast<Fault>(f);
    if (!requesting.has(fault)) continue;
    const StopFunctions<N>& fn = params_.function(fault);
    for (int i = 0; i < N; ++i) {
      const auto a = static_cast<std::size_t>(i);
      if (fn[a] > out.request[a]) out.request[a] = fn[a];
    }
  }
  out.hands_off = params_.hands_off_enabled && hands_off_time_ >= params_.hands_off_time;
  // where each per-axis condition was seen
  if (!now.empty()) {
    const auto seen = [&](Fault f, AxisMask m) {
      if (now.has(f)) out.axes[static_cast<std::size_t>(f)] = static_cast<std::uint8_t>(m.bits);
    };
    seen(Fault::ForceInvalid, AxisMask{obs.force_invalid.bits | obs.force_clamped.bits});
    seen(Fault::ForceSilent, obs.force_silent);
    seen(Fault::DriveFault, obs.drive_fault);
    seen(Fault::Oscillation, obs.oscillation);
    seen(Fault::ForceSaturated, obs.force_saturated);
    seen(Fault::PositionInvalid, obs.position_invalid);
    seen(Fault::EncoderJump, obs.encoder_jump);
    seen(Fault::FollowingError, obs.following_error);
    seen(Fault::CommandSaturated, {obs.command_saturated.bits | obs.weight_unheld.bits});
    seen(Fault::BoundViolation, obs.bound_violation);
    seen(Fault::SpeedLimit, obs.speed_exceeded);
    seen(Fault::Standstill, obs.standstill_moved);
    seen(Fault::SosViolation, obs.sos_violation);
    seen(Fault::StopRamp, obs.stop_ramp);
  }
  out.active = active_;
  out.latched = latched_;
  return out;
}

template <int N>
bool SafetyMonitor<N>::reset_faults() noexcept {
  if (!(latched_ & active_).empty()) return false;  // a cause persists
  latched_ = {};
  following_time_ = 0.0;
  saturated_time_ = 0.0;
  return true;
}

template <int N>
void SafetyMonitor<N>::reset() noexcept {
  active_ = latched_ = FaultSet{};
  stale_count_ = 0;
  following_time_ = saturated_time_ = hands_off_time_ = stuck_time_ = window_time_ = 0.0;
  saturation_time_ = clamped_time_ = 0.0;
  overruns_in_window_ = pending_overruns_ = 0;
}

#define IAD_INSTANTIATE(N)         \
  template struct SafetyParams<N>; \
  template class SafetyMonitor<N>;
IAD_FOR_EACH_AXES(IAD_INSTANTIATE)
#undef IAD_INSTANTIATE

}  // namespace iad
