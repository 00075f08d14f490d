#include "iad/core/safety_monitor.hpp"

namespace iad {

template <int N>
void SafetyParams<N>::validate(Validator& v) const {
  v.positive("force_saturation", force_saturation);
  v.check(stale_frames_max >= 1, "stale_frames_max",
          "must be >= 1 (got " + std::to_string(stale_frames_max) + ")");
  v.check(missed_periods_max >= 1, "missed_periods_max",
          "must be >= 1 (got " + std::to_string(missed_periods_max) + ")");
  v.positive("following_error_max", following_error_max);
  v.positive("following_error_time", following_error_time);
  v.non_negative("standstill_velocity", standstill_velocity);
  v.non_negative("standstill_window", standstill_window);
  v.positive("command_saturation_time", command_saturation_time);
  v.non_negative("bound_tolerance", bound_tolerance);
  v.check(overruns_per_second_max >= 0, "overruns_per_second_max",
          "must be >= 0 (got " + std::to_string(overruns_per_second_max) + ")");
  v.non_negative("hands_off_force", hands_off_force);
  v.positive("hands_off_time", hands_off_time);
  v.non_negative("force_stuck_time", force_stuck_time);
  v.non_negative("stop_settle_time", stop_settle_time);
  v.in_range("brake_engage_time", brake_engage_time, 0.0, 1.0);
}

template <int N>
Reaction SafetyParams<N>::reaction(Fault f) const noexcept {
  switch (f) {
    case Fault::ForceInvalid:
      return on_force_invalid;
    case Fault::ForceSaturated:
      return on_force_saturated;
    case Fault::PositionInvalid:
      return on_position_invalid;
    case Fault::EncoderJump:
      return on_encoder_jump;
    case Fault::TimeInvalid:
      return on_time_invalid;
    case Fault::StaleFrame:
      return on_stale_frame;
    case Fault::MissedPeriods:
      return on_missed_periods;
    case Fault::FollowingError:
      return on_following_error;
    case Fault::CommandSaturated:
      return on_command_saturated;
    case Fault::BoundViolation:
      return on_bound_violation;
    case Fault::Overrun:
      return on_overrun;
    case Fault::ForceStuck:
      return on_force_stuck;
    case Fault::Standstill:
      return on_standstill;
  }
  return Reaction::Stop;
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
void SafetyMonitor<N>::latch(Fault f) noexcept {
  if (params_.reaction(f) == Reaction::Warn) return;
  if (report_.latched.empty()) report_.first = f;
  report_.latched.add(f);
}

template <int N>
void SafetyMonitor<N>::notify_overrun(int missed) noexcept {
  if (missed > 0) pending_overruns_ += missed;
}

template <int N>
SafetyReport SafetyMonitor<N>::observe(const SafetyObservation<N>& obs, bool at_rest) noexcept {
  if (!params_.enabled) {
    report_ = SafetyReport{};
    return report_;
  }
  const double t = period_;
  FaultSet now;
  if (obs.force_invalid.any()) now.add(Fault::ForceInvalid);
  if (obs.force_saturated.any()) now.add(Fault::ForceSaturated);
  if (obs.position_invalid.any()) now.add(Fault::PositionInvalid);
  if (obs.encoder_jump.any()) now.add(Fault::EncoderJump);
  if (!obs.time_valid) now.add(Fault::TimeInvalid);
  stale_count_ = obs.time_valid && !obs.time_advancing ? stale_count_ + 1 : 0;
  if (stale_count_ >= params_.stale_frames_max) now.add(Fault::StaleFrame);
  if (obs.missed_periods > params_.missed_periods_max) now.add(Fault::MissedPeriods);
  following_time_ = obs.following_error.any() ? following_time_ + t : 0.0;
  if (following_time_ > params_.following_error_time) now.add(Fault::FollowingError);
  if (obs.standstill_moved.any()) now.add(Fault::Standstill);
  saturated_time_ = obs.command_saturated.any() ? saturated_time_ + t : 0.0;
  if (saturated_time_ > params_.command_saturation_time) now.add(Fault::CommandSaturated);
  if (obs.bound_violation.any()) now.add(Fault::BoundViolation);
  stuck_time_ = obs.force_unchanged ? stuck_time_ + t : 0.0;
  if (params_.force_stuck_time > 0.0 && stuck_time_ >= params_.force_stuck_time) {
    now.add(Fault::ForceStuck);
  }
  // overruns: counted over one-second windows
  overruns_in_window_ += pending_overruns_;
  pending_overruns_ = 0;
  window_time_ += t;
  if (overruns_in_window_ > params_.overruns_per_second_max) now.add(Fault::Overrun);
  if (window_time_ >= 1.0) {
    window_time_ = 0.0;
    overruns_in_window_ = 0;
  }

  for (int f = 0; f < kFaultCount; ++f) {
    if (now.has(static_cast<Fault>(f))) latch(static_cast<Fault>(f));
  }
  report_.active = now;

  // the mode: the strongest latched reaction; hands-off only when nothing is latched
  Reaction strongest = Reaction::Warn;
  for (int f = 0; f < kFaultCount; ++f) {
    const auto fault = static_cast<Fault>(f);
    if (report_.latched.has(fault) && params_.reaction(fault) == Reaction::Stop) {
      strongest = Reaction::Stop;
    } else if (report_.latched.has(fault) && strongest == Reaction::Warn) {
      strongest = Reaction::Hold;
    }
  }
  hands_off_time_ = obs.hands_off_now ? hands_off_time_ + t : 0.0;
  if (strongest == Reaction::Stop) {
    if (report_.mode == SafetyMode::Stopped) {
      // stays stopped
    } else if (at_rest) {
      settle_time_ += t;
      report_.mode =
          settle_time_ >= params_.stop_settle_time ? SafetyMode::Stopped : SafetyMode::Stopping;
    } else {
      settle_time_ = 0.0;
      report_.mode = SafetyMode::Stopping;
    }
  } else if (strongest == Reaction::Hold) {
    report_.mode = SafetyMode::Holding;
  } else if (params_.hands_off_enabled && hands_off_time_ >= params_.hands_off_time) {
    report_.mode = SafetyMode::HandsOff;
  } else {
    report_.mode = SafetyMode::Normal;
  }
  return report_;
}

template <int N>
bool SafetyMonitor<N>::reset_faults() noexcept {
  if (!(report_.latched & report_.active).empty()) return false;  // a cause persists
  report_.latched = {};
  report_.mode = SafetyMode::Normal;
  settle_time_ = 0.0;
  following_time_ = 0.0;
  saturated_time_ = 0.0;
  return true;
}

template <int N>
void SafetyMonitor<N>::reset() noexcept {
  report_ = SafetyReport{};
  stale_count_ = 0;
  stuck_time_ = 0.0;
  following_time_ = saturated_time_ = hands_off_time_ = settle_time_ = window_time_ = 0.0;
  overruns_in_window_ = pending_overruns_ = 0;
}

template struct SafetyParams<1>;
template struct SafetyParams<2>;
template struct SafetyParams<3>;
template struct SafetyParams<4>;
template struct SafetyParams<6>;
template class SafetyMonitor<1>;
template class SafetyMonitor<2>;
template class SafetyMonitor<3>;
template class SafetyMonitor<4>;
template class SafetyMonitor<6>;

}  // namespace iad
