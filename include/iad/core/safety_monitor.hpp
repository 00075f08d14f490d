#pragma once
/// SafetyMonitor<N>: the detectors of the safety functions and the stop each one requests
/// (docs/safety.md; the vocabulary of IEC 61800-5-2 and IEC 60204-1:
/// docs/safety.md#the-vocabulary).
///
/// Every detector watches the measured device (encoder position and velocity, the force
/// sensor, the frame times) or the command against the measurement, never the controller's own
/// state alone. A fault maps, per axis, to a stop function (SafetyParams::functions):
///   warn: reported in the frame, nothing else;
///   ss2:  a jerk-limited ramp to rest from the measured state, then SOS (position held with
///         power on);
///   ss1:  the same ramp, then STO once the measured speed has been below standstill_velocity
///         for stop_settle_time (an axis with a brake is braked first);
///   sto:  zero current at once (stop category 0); the brake, if any, engages.
/// Any fault that is not warn latches until reset_faults(), which is refused while the cause
/// persists; while it is latched, every axis applies its function for that fault. Hands-off
/// (every force below a threshold for a time) brings the device to rest the same way but does
/// not latch: pushing again resumes; a released enabling input requests its function until it
/// is held again, without latching.
///
/// RT-safe: observe() and the queries are noexcept and allocation-free.

#include <array>
#include <cstdint>
#include <string_view>

#include "iad/core/enum_names.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// The stop a fault requests on an axis, in increasing severity.
enum class StopFunction : std::uint8_t { Warn, SS2, SS1, STO };

inline constexpr EnumName<StopFunction> kStopFunctionNames[] = {{StopFunction::Warn, "warn"},
                                                                {StopFunction::SS2, "ss2"},
                                                                {StopFunction::SS1, "ss1"},
                                                                {StopFunction::STO, "sto"}};
constexpr std::span<const EnumName<StopFunction>> enum_names(StopFunction) noexcept {
  return kStopFunctionNames;
}
constexpr const char* to_string(StopFunction e) noexcept {
  return name_in(enum_names(e), e);
}

enum class Fault : std::uint8_t {
  ForceInvalid,      ///< force not finite, or beyond the plausibility limit for a time
  ForceSaturated,    ///< force at the sensor's range
  PositionInvalid,   ///< position not finite or out of range
  EncoderJump,       ///< encoder samples rejected too often, or a new track far from the prediction
  TimeInvalid,       ///< timestamp not finite
  StaleFrame,        ///< timestamp not advancing for stale_frames_max frames
  TimeJump,          ///< a frame more than missed_periods_max periods ahead of the last
  TimeReverse,       ///< a frame older than the last valid one
  FollowingError,    ///< |v_d - v̂| > bound for longer than its time
  CommandSaturated,  ///< a current at its clamp for longer than its time
  BoundViolation,    ///< SLP: the measured position, plus the braking distance, beyond a bound
  SpeedLimit,        ///< SLS: the measured speed above safety.speed_limit
  Overrun,           ///< the caller reported more loop overruns than allowed in a second
  ForceStuck,        ///< every force reading identical for force_stuck_time while pushed
  Standstill,        ///< an axis commanded to stand still moved beyond its window
  SosViolation,      ///< SOS: an axis held at standstill left its window
  StopRamp,          ///< a stop ramp not met: the measured speed above the ramp's
  EmergencyStop,     ///< the emergency-stop input
  Enabling,          ///< the enabling input released (does not latch)
  ForceSilent,       ///< no force sample newer than input.force_age_max (the sensor link)
  DriveFault,        ///< a drive reports a fault, or left Operation enabled by itself
  Oscillation,       ///< a coupled oscillation the stability function could not damp
};
inline constexpr int kFaultCount = 22;

/// One row per fault: its name (logs, CLI), its config key and what it means.
struct FaultInfo {
  Fault fault;
  const char* name;
  const char* key;
  const char* doc;
};

inline constexpr FaultInfo kFaultTable[kFaultCount] = {
    {Fault::ForceInvalid, "force-invalid", "force_invalid",
     "force not finite, or beyond input.force_max for safety.force_saturation_time"},
    {Fault::ForceSaturated, "force-saturated", "force_saturated", "force at the sensor's range"},
    {Fault::PositionInvalid, "position-invalid", "position_invalid",
     "position not finite or absurd"},
    {Fault::EncoderJump, "encoder-jump", "encoder_jump",
     "input.rejections_max encoder samples rejected within input.rejection_window, or a new "
     "track far from the prediction"},
    {Fault::TimeInvalid, "time-invalid", "time_invalid", "timestamp not finite"},
    {Fault::StaleFrame, "stale-frame", "stale_frame", "time not advancing"},
    {Fault::TimeJump, "time-jump", "time_jump", "a frame time far ahead of the last"},
    {Fault::TimeReverse, "time-reverse", "time_reverse", "a frame time older than the last"},
    {Fault::FollowingError, "following-error", "following_error", "the device does not follow"},
    {Fault::CommandSaturated, "command-saturated", "command_saturated",
     "a current at its clamp too long"},
    {Fault::BoundViolation, "bound-violation", "bound_violation",
     "SLP: the device would stop beyond a bound"},
    {Fault::SpeedLimit, "speed-limit", "speed_limit", "SLS: the measured speed above its limit"},
    {Fault::Overrun, "overrun", "overrun", "loop overruns"},
    {Fault::ForceStuck, "force-stuck", "force_stuck", "the force reading does not change"},
    {Fault::Standstill, "standstill", "standstill", "an axis at standstill moves by itself"},
    {Fault::SosViolation, "sos-violation", "sos_violation", "SOS: a held axis left its window"},
    {Fault::StopRamp, "stop-ramp", "stop_ramp", "a stop ramp not met by the device"},
    {Fault::EmergencyStop, "estop", "estop", "the emergency-stop input (ss1 or sto)"},
    {Fault::Enabling, "enabling", "enabling", "the enabling input released (does not latch)"},
    {Fault::ForceSilent, "force-silent", "force_silent",
     "no force sample newer than input.force_age_max"},
    {Fault::DriveFault, "drive-fault", "drive_fault",
     "a drive in Fault, or out of Operation enabled by itself (its torque is off)"},
    {Fault::Oscillation, "oscillation", "oscillation",
     "a coupled oscillation with the person that the stability function, at its largest "
     "damping, did not end within controller.stability.fail_time"},
};

constexpr const char* to_string(Fault f) noexcept {
  const auto i = static_cast<int>(f);
  return i >= 0 && i < kFaultCount ? kFaultTable[i].name : "unknown";
}

struct FaultSet {
  std::uint32_t bits{0};
  constexpr void add(Fault f) noexcept { bits |= 1u << static_cast<unsigned>(f); }
  constexpr bool has(Fault f) const noexcept { return (bits >> static_cast<unsigned>(f)) & 1u; }
  constexpr bool empty() const noexcept { return bits == 0; }
  constexpr FaultSet operator|(FaultSet o) const noexcept { return {bits | o.bits}; }
  constexpr FaultSet operator&(FaultSet o) const noexcept { return {bits & o.bits}; }
};

/// What the device does this period, summed over the axes.
enum class SafetyMode : std::uint8_t {
  Normal,    ///< the operator drives the device
  HandsOff,  ///< no hand on the handle: coming to rest, resumes on a push
  Holding,   ///< stopped with power on: every stopped axis in SOS (or braking)
  Stopping,  ///< a stop ramp runs on at least one axis
  Stopped,   ///< the stopped axes have no torque (STO)
  /// an axis that is not torque-off is not measured: its current ramps to the safe state and
  /// its brake engages; nothing holds it (never reported as holding)
  Unmeasured,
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
    case SafetyMode::Unmeasured:
      return "unmeasured";
  }
  return "unknown";
}

/// The safety functions' part of a CommandFrame.
struct SafetyReport {
  SafetyMode mode{SafetyMode::Normal};
  FaultSet active;                   ///< conditions present this period (any function)
  FaultSet latched;                  ///< faults held until reset_faults()
  Fault first{Fault::ForceInvalid};  ///< the first latched fault (when latched is not empty)
  AxisMask ramping;                  ///< axes in a stop ramp (SS1 or SS2)
  AxisMask holding;                  ///< axes in SOS: at rest, position held with power on
  AxisMask torque_off;               ///< axes in STO
  AxisMask unmeasured;  ///< axes not measured: the command ramps to the safe state (neither
                        ///< ramping nor holding, whatever their stop)
  /// The axes on which each active fault was seen this period (0: the whole device, as for a
  /// frame's time or an overrun).
  std::array<std::uint8_t, kFaultCount> axes{};
  bool any_latched() const noexcept { return !latched.empty(); }
  /// Any axis stopping or stopped: the device is not under the operator's control.
  bool stopped() const noexcept { return (ramping.bits | holding.bits | torque_off.bits) != 0; }
};

template <int N>
using StopFunctions = std::array<StopFunction, N>;

template <int N>
struct SafetyParams {
  bool enabled{true};
  Vec<N> force_saturation{Vec<N>::Constant(450.0)};  ///< |f| >= this: the sensor saturates [N]
  /// for this long [s], in [0, 1]; 0: at once (a saturated sensor stays at its limit; a push
  /// just below it only touches the limit with its noise)
  double force_saturation_time{0.0};
  int stale_frames_max{5};     ///< consecutive frames whose time does not advance, >= 1
  int missed_periods_max{10};  ///< periods that may be missing between two frames, >= 1
  Vec<N> following_error_max{Vec<N>::Constant(0.3)};  ///< |v_d - v̂| bound [m/s], > 0
  double following_error_time{0.5};                   ///< [s], > 0
  /// Standstill: an axis whose |v_d| <= standstill_velocity may move at most standstill_window
  /// relative to its reference (travel e integrates v̂ - v_d); a measured |v̂| at or below it
  /// ends a stop ramp (after stop_settle_time).
  Vec<N> standstill_velocity{Vec<N>::Constant(0.005)};  ///< [m/s], >= 0
  Vec<N> standstill_window{Vec<N>::Zero()};             ///< [m], >= 0; 0: off
  double command_saturation_time{1.0};                  ///< [s], > 0
  Vec<N> bound_tolerance{Vec<N>::Constant(0.03)};       ///< SLP: beyond a virtual bound [m], >= 0
  Vec<N> speed_limit{Vec<N>::Constant(0.77)};           ///< SLS: on |v̂| [m/s], > 0 (1.1 v_sat)
  Vec<N> stop_jerk{Vec<N>::Constant(100.0)};            ///< jerk of every stop ramp [m/s³], > 0
  Vec<N> sos_window{Vec<N>::Constant(0.05)};            ///< SOS: |x - x_stop| allowed [m], > 0
  Vec<N> sos_bandwidth{Vec<N>::Constant(10.0)};         ///< SOS: position hold λ [1/s], >= 0
  double invalid_frame_ramp_time{0.1};  ///< unmeasured: command to the safe state in [s], > 0
  int overruns_per_second_max{5};       ///< overruns reported in one second before a fault, >= 0
  Vec<N> hands_off_force{Vec<N>::Constant(1.5)};  ///< all |f_i| below: no hand [N], >= 0
  double force_stuck_time{0.0};  ///< identical force readings while pushed [s], >= 0; 0: off
  double hands_off_time{0.5};    ///< [s], > 0
  double stop_settle_time{0.2};  ///< measured standstill before SOS or STO [s], >= 0
  /// A stop ramp starts from the command (v_d, a_d) unless the measured speed exceeds |v_d| by
  /// more than this [m/s], >= 0: then from the measured speed, its current through the power
  /// ramp (docs/safety.md#stops-and-functions)
  Vec<N> ramp_start_tolerance{Vec<N>::Constant(0.1)};
  bool hands_off_enabled{true};
  /// Axes with a holding brake (SBC): engaged with STO, while frames are invalid or the axis is
  /// unmeasured, at once on an axis that moves by itself in a stop, and before the current of a
  /// braked SS1 axis is removed (brake_engage_time after the command). Never released while a
  /// stop holds; at enable, released only once the drive holds the model's gravity.
  std::array<bool, N> brake{};
  double brake_engage_time{0.05};  ///< brake command to brake holding [s], in [0, 1]
  /// An axis unmeasured this long is handed to its drive's quick stop (CiA 402, option code 6:
  /// the drive's ramp on its own encoder, then it holds) [s], >= 0; 0: never
  Vec<N> quick_stop_time{Vec<N>::Constant(0.02)};
  /// The stop function of each fault per axis (kFaultTable order).
  std::array<StopFunctions<N>, kFaultCount> functions{default_functions()};

  void validate(Validator& v) const;
  const StopFunctions<N>& function(Fault f) const noexcept {
    return functions[static_cast<std::size_t>(f)];
  }

  static constexpr std::array<StopFunctions<N>, kFaultCount> default_functions() noexcept {
    std::array<StopFunctions<N>, kFaultCount> out{};
    for (auto& row : out)
      row.fill(StopFunction::SS2);
    out[static_cast<std::size_t>(Fault::StopRamp)].fill(StopFunction::Warn);
    out[static_cast<std::size_t>(Fault::EmergencyStop)].fill(StopFunction::SS1);
    return out;
  }
};

/// The per-period observations the monitor needs, gathered by the controller.
template <int N>
struct SafetyObservation {
  bool fresh{true};         ///< the frame was measured (its time valid and in sequence)
  bool time_valid{true};    ///< finite
  bool time_frozen{false};  ///< equal to the last valid frame's
  bool time_jump{false};    ///< far ahead of the last valid frame
  bool time_reverse{false};
  AxisMask force_invalid;  ///< a force not finite
  /// a finite force beyond input.force_max (clamped): force-invalid once it lasts
  /// force_saturation_time
  AxisMask force_clamped;
  AxisMask force_silent;  ///< the force sample too old (the sensor link is silent)
  AxisMask drive_fault;   ///< the device says the axis's drive has faulted
  AxisMask oscillation;   ///< StabilityGuard: still oscillating at k_max after fail_time
  AxisMask force_saturated;
  AxisMask position_invalid;
  AxisMask encoder_jump;
  AxisMask following_error;    ///< |v_d - v̂| beyond its bound this period
  AxisMask standstill_moved;   ///< at standstill and |e| beyond standstill_window
  AxisMask command_saturated;  ///< at the current clamp this period
  AxisMask bound_violation;    ///< SLP
  AxisMask speed_exceeded;     ///< SLS
  AxisMask sos_violation;
  AxisMask stop_ramp;
  bool force_unchanged{false};  ///< every force reading equal to the last while one is pushed
  bool hands_off_now{false};    ///< every force below its hands-off threshold this period
  bool estop{false};
  bool enabling_released{false};
  /// at its current clamp against the weight and behind its command (LoadFeedback::unheld):
  /// command-saturated at once
  AxisMask weight_unheld;
};

/// What the monitor decides for one period.
template <int N>
struct SafetyDecision {
  StopFunctions<N> request{};  ///< the strongest function asked of each axis (Warn: none)
  bool hands_off{false};       ///< bring the device to rest, nothing latched
  FaultSet active;
  FaultSet latched;
  std::array<std::uint8_t, kFaultCount> axes{};  ///< SafetyReport::axes
};

template <int N>
class SafetyMonitor {
 public:
  using Params = SafetyParams<N>;
  static Expected<SafetyMonitor> create(const Params& params, double period);

  /// Folds this period's observations in; dt is the real time since the last call's frame
  /// (the period when unknown).
  [[nodiscard]] SafetyDecision<N> observe(const SafetyObservation<N>& obs, double dt) noexcept;
  /// The caller missed `missed` periods (loop overrun).
  void notify_overrun(int missed) noexcept;
  /// Clears the latched faults unless a cause persists; true when cleared.
  bool reset_faults() noexcept;
  /// Back to the state at construction.
  void reset() noexcept;

  FaultSet active() const noexcept { return active_; }
  FaultSet latched() const noexcept { return latched_; }
  Fault first() const noexcept { return first_; }
  const Params& params() const noexcept { return params_; }

 private:
  SafetyMonitor(const Params& p, double period);

  Params params_;
  double period_;
  FaultSet latching_;  // the faults whose function is not warn on some axis
  FaultSet active_;
  FaultSet latched_;
  Fault first_{Fault::ForceInvalid};
  int stale_count_{0};
  double following_time_{0.0};
  double saturated_time_{0.0};
  double saturation_time_{0.0};  // force at the sensor's range [s]
  double clamped_time_{0.0};     // force beyond input.force_max [s]
  double hands_off_time_{0.0};
  double stuck_time_{0.0};
  int overruns_in_window_{0};
  double window_time_{0.0};
  int pending_overruns_{0};
};

}  // namespace iad
