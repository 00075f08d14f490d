#pragma once
/// SafetyMonitor<N>: watches every period of the controller and decides its mode (issue 6).
///
/// Detectors: non-finite or out-of-range force, position or timestamp; force-sensor
/// saturation; an encoder jump larger than the velocity limit allows in one period; a stale
/// frame (time not advancing) or missed periods; a following error beyond its bound for longer
/// than its time; a command saturated for longer than its time; the device beyond a virtual
/// bound; loop overruns reported by the caller; a force reading stuck while pushed; an axis
/// commanded to stand still that moves by itself (standstill). Each has a configured reaction:
///   warn: reported in the frame, nothing else;
///   hold: the desired velocity ramps to zero at the deceleration limit a⁻ and stays there;
///   stop: the same controlled stop, then zero current (stop category 1, IEC 60204-1);
///         axes with a holding brake are braked first (the controller applies the brakes).
/// A fault whose reaction is hold or stop latches until reset_faults(), which is refused
/// while the cause persists. Hands-off (every force below a threshold for a time) brings the
/// device to rest the same way but does not latch: pushing again resumes.
///
/// RT-safe: observe() and the queries are noexcept and allocation-free.

#include <array>
#include <cstdint>

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

enum class Reaction : std::uint8_t { Warn, Hold, Stop };

enum class Fault : std::uint8_t {
  ForceInvalid,      ///< force not finite or beyond the plausibility limit
  ForceSaturated,    ///< force at the sensor's range
  PositionInvalid,   ///< position not finite or out of range
  EncoderJump,       ///< |x[k] - x[k-1]| > velocity_max T
  TimeInvalid,       ///< timestamp not finite
  StaleFrame,        ///< timestamp not advancing for stale_frames_max frames
  MissedPeriods,     ///< a gap of more than missed_periods_max periods between frames
  FollowingError,    ///< |v_d - v̂| > bound for longer than its time
  CommandSaturated,  ///< a current at its clamp for longer than its time
  BoundViolation,    ///< the device beyond a virtual bound by more than the tolerance
  Overrun,           ///< the caller reported more loop overruns than allowed in a second
  ForceStuck,        ///< every force reading identical for force_stuck_time while pushed
  Standstill,        ///< an axis commanded to stand still moved beyond its window
};
inline constexpr int kFaultCount = 13;

constexpr const char* to_string(Fault f) noexcept {
  switch (f) {
    case Fault::ForceInvalid:
      return "force-invalid";
    case Fault::ForceSaturated:
      return "force-saturated";
    case Fault::PositionInvalid:
      return "position-invalid";
    case Fault::EncoderJump:
      return "encoder-jump";
    case Fault::TimeInvalid:
      return "time-invalid";
    case Fault::StaleFrame:
      return "stale-frame";
    case Fault::MissedPeriods:
      return "missed-periods";
    case Fault::FollowingError:
      return "following-error";
    case Fault::CommandSaturated:
      return "command-saturated";
    case Fault::BoundViolation:
      return "bound-violation";
    case Fault::Overrun:
      return "overrun";
    case Fault::ForceStuck:
      return "force-stuck";
    case Fault::Standstill:
      return "standstill";
  }
  return "unknown";
}

constexpr const char* to_string(Reaction r) noexcept {
  switch (r) {
    case Reaction::Warn:
      return "warn";
    case Reaction::Hold:
      return "hold";
    case Reaction::Stop:
      return "stop";
  }
  return "unknown";
}

struct FaultSet {
  std::uint32_t bits{0};
  constexpr void add(Fault f) noexcept { bits |= 1u << static_cast<unsigned>(f); }
  constexpr bool has(Fault f) const noexcept { return (bits >> static_cast<unsigned>(f)) & 1u; }
  constexpr bool empty() const noexcept { return bits == 0; }
  constexpr FaultSet operator|(FaultSet o) const noexcept { return {bits | o.bits}; }
  constexpr FaultSet operator&(FaultSet o) const noexcept { return {bits & o.bits}; }
};

/// What the controller does this period.
enum class SafetyMode : std::uint8_t {
  Normal,    ///< the operator drives the device
  HandsOff,  ///< no hand on the handle: coming to rest, resumes on a push
  Holding,   ///< a latched fault: desired velocity ramps to zero and stays
  Stopping,  ///< a latched stop: ramping to zero, then the current is removed
  Stopped,   ///< zero current until reset
};

constexpr const char* to_string(SafetyMode m) noexcept {
  switch (m) {
    case SafetyMode::Normal:
      return "normal";
    case SafetyMode::HandsOff:
      return "hands-off";
    case SafetyMode::Holding:
      return "holding";
    case SafetyMode::Stopping:
      return "stopping";
    case SafetyMode::Stopped:
      return "stopped";
  }
  return "unknown";
}

/// The monitor's part of a CommandFrame.
struct SafetyReport {
  SafetyMode mode{SafetyMode::Normal};
  FaultSet active;                   ///< conditions present this period (any reaction)
  FaultSet latched;                  ///< faults held until reset_faults()
  Fault first{Fault::ForceInvalid};  ///< the first latched fault (when latched is not empty)
  bool any_latched() const noexcept { return !latched.empty(); }
};

template <int N>
struct SafetyParams {
  bool enabled{true};
  Vec<N> force_saturation{Vec<N>::Constant(450.0)};  ///< |f| >= this: the sensor saturates [N]
  int stale_frames_max{5};     ///< consecutive frames whose time does not advance, >= 1
  int missed_periods_max{10};  ///< periods that may be missing between two frames, >= 1
  Vec<N> following_error_max{Vec<N>::Constant(0.3)};  ///< |v_d - v̂| bound [m/s], > 0
  double following_error_time{0.5};                   ///< [s], > 0
  /// Standstill monitoring: while |v_d| <= standstill_velocity, the axis may move at most
  /// standstill_window relative to its reference from where it stood (the travel e integrates
  /// v̂ - v_d from the start of the standstill).
  Vec<N> standstill_velocity{Vec<N>::Constant(0.005)};  ///< [m/s], >= 0
  Vec<N> standstill_window{Vec<N>::Zero()};             ///< [m], >= 0; 0: off
  double command_saturation_time{1.0};                  ///< [s], > 0
  Vec<N> bound_tolerance{Vec<N>::Constant(0.03)};       ///< beyond a virtual bound [m], >= 0
  int overruns_per_second_max{5};  ///< overruns reported in one second before a fault, >= 0
  Vec<N> hands_off_force{Vec<N>::Constant(1.5)};  ///< all |f_i| below: no hand [N], >= 0
  double force_stuck_time{0.0};  ///< identical force readings while pushed [s], >= 0; 0: off
  double hands_off_time{0.5};    ///< [s], > 0
  double stop_settle_time{0.2};  ///< after the stop ramp ends, before zero current [s], >= 0
  bool hands_off_enabled{true};
  /// Axes with a holding brake. In a latched mode (holding, stopping, stopped) such an axis's
  /// brake is commanded once its desired velocity has been zero for stop_settle_time; when
  /// stopped, its current is removed brake_engage_time after that. A stopped axis without a
  /// brake gets zero current, except one whose model carries a weight: it keeps its velocity
  /// hold at v_d = 0 (stop category 2 on that axis), since removing it would drop the load.
  std::array<bool, N> brake{};
  double brake_engage_time{0.05};  ///< brake command to zero current [s], in [0, 1]
  Reaction on_force_invalid{Reaction::Hold};
  Reaction on_force_saturated{Reaction::Hold};
  Reaction on_position_invalid{Reaction::Stop};
  Reaction on_encoder_jump{Reaction::Stop};
  Reaction on_time_invalid{Reaction::Hold};
  Reaction on_stale_frame{Reaction::Stop};
  Reaction on_missed_periods{Reaction::Hold};
  Reaction on_following_error{Reaction::Stop};
  Reaction on_command_saturated{Reaction::Hold};
  Reaction on_bound_violation{Reaction::Stop};
  Reaction on_overrun{Reaction::Hold};
  Reaction on_force_stuck{Reaction::Hold};
  Reaction on_standstill{Reaction::Stop};

  void validate(Validator& v) const;
  Reaction reaction(Fault f) const noexcept;
};

/// The per-period observations the monitor needs, gathered by the controller.
template <int N>
struct SafetyObservation {
  bool time_valid{true};
  bool time_advancing{true};
  int missed_periods{0};  ///< periods missing before this frame (0 when on time)
  AxisMask force_invalid;
  AxisMask force_saturated;
  AxisMask position_invalid;
  AxisMask encoder_jump;
  AxisMask following_error;    ///< |v_d - v̂| beyond its bound this period
  AxisMask standstill_moved;   ///< at standstill and |e| beyond standstill_window
  AxisMask command_saturated;  ///< at the current clamp this period
  AxisMask bound_violation;
  bool force_unchanged{false};  ///< every force reading equal to the last while one is pushed
  bool hands_off_now{false};    ///< every force below its hands-off threshold this period
};

template <int N>
class SafetyMonitor {
 public:
  using Params = SafetyParams<N>;
  static Expected<SafetyMonitor> create(const Params& params, double period);

  /// Folds this period's observations in and returns the mode to apply. `at_rest`: the
  /// admittance velocity is zero (the hold or stop ramp has ended).
  SafetyReport observe(const SafetyObservation<N>& obs, bool at_rest) noexcept;
  /// The caller missed `missed` periods (loop overrun).
  void notify_overrun(int missed) noexcept;
  /// Clears the latched faults unless a cause persists; true when cleared.
  bool reset_faults() noexcept;
  /// Back to the state at construction (on controller enable).
  void reset() noexcept;

  const SafetyReport& report() const noexcept { return report_; }
  const Params& params() const noexcept { return params_; }

 private:
  SafetyMonitor(const Params& p, double period) : params_(p), period_(period) {}
  void latch(Fault f) noexcept;

  Params params_;
  double period_;
  SafetyReport report_;
  int stale_count_{0};
  double following_time_{0.0};
  double saturated_time_{0.0};
  double hands_off_time_{0.0};
  double settle_time_{0.0};
  double stuck_time_{0.0};
  int overruns_in_window_{0};
  double window_time_{0.0};
  int pending_overruns_{0};
};

}  // namespace iad
