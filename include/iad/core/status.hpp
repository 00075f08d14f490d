#pragma once
/// Status codes of the real-time path, and the per-axis report of which stage limited or faulted.
///
/// Sign means severity (KDL convention): positive = degraded but running, negative = failed.

#include <cstdint>

namespace iad {

enum class Status : std::int8_t {
  Ok = 0,
  Saturated = 1,      ///< a limit was active; the output is valid but shaped
  InvalidInput = -1,  ///< an input was non-finite or out of range; a defined safe output was used
  Fault = -2,         ///< the stage or the controller is in a fault state
};

constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Ok:
      return "ok";
    case Status::Saturated:
      return "saturated";
    case Status::InvalidInput:
      return "invalid-input";
    case Status::Fault:
      return "fault";
  }
  return "unknown";
}

/// The more severe of two statuses: any negative beats any positive, which beats Ok.
constexpr Status worst_of(Status a, Status b) noexcept {
  const auto ia = static_cast<int>(a);
  const auto ib = static_cast<int>(b);
  if (ia < 0 || ib < 0) return ia < ib ? a : b;
  return ia > ib ? a : b;
}

template <class... S>
constexpr Status worst_of(Status a, Status b, S... rest) noexcept {
  return worst_of(worst_of(a, b), rest...);
}

/// The stages of one control period, as bits of a StageSet.
enum class Stage : std::uint16_t {
  Input = 1u << 0,               ///< sensor-frame validation
  ForceConditioning = 1u << 1,   ///< tare, dead band, low-pass
  VirtualLimits = 1u << 2,       ///< workspace bounds: gating, damping, envelope, hold
  Admittance = 1u << 3,          ///< f = m a + c v
  AccelerationLimits = 1u << 4,  ///< asymmetric a+ / a- (paper eq. 17)
  VelocitySaturation = 1u << 5,  ///< polynomial or hard velocity saturation
  VelocityController = 1u << 6,  ///< open loop, PID or computed torque
  CommandLimits = 1u << 7,       ///< current clamp and rate limit
  JerkLimiter = 1u << 8,         ///< the jerk cap on v_d
};

constexpr const char* to_string(Stage s) noexcept {
  switch (s) {
    case Stage::Input:
      return "input";
    case Stage::ForceConditioning:
      return "force-conditioning";
    case Stage::VirtualLimits:
      return "virtual-limits";
    case Stage::Admittance:
      return "admittance";
    case Stage::AccelerationLimits:
      return "acceleration-limits";
    case Stage::VelocitySaturation:
      return "velocity-saturation";
    case Stage::VelocityController:
      return "velocity-controller";
    case Stage::CommandLimits:
      return "command-limits";
    case Stage::JerkLimiter:
      return "jerk-limiter";
  }
  return "unknown";
}

inline constexpr Stage kAllStages[] = {
    Stage::Input,       Stage::ForceConditioning,  Stage::VirtualLimits,
    Stage::Admittance,  Stage::AccelerationLimits, Stage::VelocitySaturation,
    Stage::JerkLimiter, Stage::VelocityController, Stage::CommandLimits};

/// A set of stages (bit mask).
struct StageSet {
  std::uint16_t bits{0};
  constexpr void add(Stage s) noexcept {
    bits = static_cast<std::uint16_t>(bits | static_cast<std::uint16_t>(s));
  }
  constexpr bool has(Stage s) const noexcept { return (bits & static_cast<std::uint16_t>(s)) != 0; }
  constexpr bool empty() const noexcept { return bits == 0; }
};

/// Why an input was rejected (the first cause found on an axis, in pipeline order).
enum class Cause : std::uint8_t {
  None = 0,
  ForceNotFinite,
  ForceOutOfRange,
  PositionNotFinite,
  PositionOutOfRange,
  VelocityNotFinite,
  VelocityOutOfRange,
  TimeNotFinite,
  TimeNotAdvancing,
  CommandNotFinite,
  TimeBackward,      ///< older than the last valid frame
  TimeJump,          ///< more than missed_periods_max periods ahead of the last valid frame
  PositionJump,      ///< far from the prediction of the last accepted sample (rejected)
  ForceStale,        ///< the force sample older than input.force_age_max
  PositionStale,     ///< the position sample older than (missed_periods_max + 3/2) periods
  ForceTareRefused,  ///< the tare at enable found a push or a moving reading (ForceBias)
};

constexpr const char* to_string(Cause c) noexcept {
  switch (c) {
    case Cause::None:
      return "none";
    case Cause::ForceNotFinite:
      return "force-not-finite";
    case Cause::ForceOutOfRange:
      return "force-out-of-range";
    case Cause::PositionNotFinite:
      return "position-not-finite";
    case Cause::PositionOutOfRange:
      return "position-out-of-range";
    case Cause::VelocityNotFinite:
      return "velocity-not-finite";
    case Cause::VelocityOutOfRange:
      return "velocity-out-of-range";
    case Cause::TimeNotFinite:
      return "time-not-finite";
    case Cause::TimeNotAdvancing:
      return "time-not-advancing";
    case Cause::CommandNotFinite:
      return "command-not-finite";
    case Cause::TimeBackward:
      return "time-backward";
    case Cause::TimeJump:
      return "time-jump";
    case Cause::PositionJump:
      return "position-jump";
    case Cause::ForceStale:
      return "force-stale";
    case Cause::PositionStale:
      return "position-stale";
    case Cause::ForceTareRefused:
      return "force-tare-refused";
  }
  return "unknown";
}

/// A set of axes (bit i = axis i), for per-axis flags returned by the stages.
struct AxisMask {
  std::uint32_t bits{0};
  constexpr void set(int i) noexcept { bits |= (1u << i); }
  constexpr bool test(int i) const noexcept { return (bits >> i) & 1u; }
  constexpr bool any() const noexcept { return bits != 0; }
};

/// Per-axis flags of one stage's step: which axes were limited, which had invalid input.
struct StageFlags {
  AxisMask limited;
  AxisMask invalid;
  constexpr Status status() const noexcept {
    return invalid.any() ? Status::InvalidInput : (limited.any() ? Status::Saturated : Status::Ok);
  }
};

/// What happened on one axis during one control period.
struct AxisReport {
  Status status{Status::Ok};
  StageSet limited;  ///< stages whose limit was active (the output is valid, shaped)
  StageSet faulted;  ///< stages that saw invalid input and used their safe output
  Cause cause{Cause::None};

  constexpr void limit(Stage s) noexcept {
    limited.add(s);
    status = worst_of(status, Status::Saturated);
  }
  constexpr void fault(Stage s, Cause c) noexcept {
    faulted.add(s);
    status = worst_of(status, Status::InvalidInput);
    if (cause == Cause::None) cause = c;
  }
};

}  // namespace iad
