#pragma once
/// Fault injection for the simulated device (`iadctl simulate --fault KIND@S[:D][/AXIS][=VALUE]`):
/// sensor, drive, payload, computer and operator faults, applied by FaultInjector (the fault
/// stage of the closed-loop runner), so that the safety monitor's reactions can be shown and
/// tested.
///
/// A fault acts for start S <= t_k < S + D (t_k = k T, the true time of period k; D = 0: in the
/// first period with t_k >= S only, the default of the time faults). AXIS is an index into x,
/// y, z, theta; VALUE is in SI units: metres (rad on theta) for encoder-glitch, newtons (N·m on
/// theta) for spike, kilograms of added payload for payload-add, seconds for time-jump. The
/// table of kinds (list_fault_kinds(), one place in faults.cpp) gives each kind's default D,
/// AXIS and VALUE and which of them it accepts; docs/simulator.md prints it
/// (format_fault_kinds()).

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/expected.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/types.hpp"

namespace iad::sim {

enum class FaultKind {
  Dropout,          ///< sensor frames stop arriving: the controller gets the last one again
  Nan,              ///< every force and position of the frame is NaN
  Spike,            ///< the force reading on AXIS is VALUE (default x, 10 kN: beyond the range)
  StuckForce,       ///< the force reading on AXIS (default: every axis) freezes at its start value
  EncoderGlitch,    ///< the position reading on AXIS is offset by VALUE (default x, +0.1 m)
  CurrentLimit,     ///< a drive (every drive by default) delivers 30 % of the commanded current
  PayloadDrop,      ///< the payload goes to 0 kg at S (run with --payload 113)
  PayloadAdd,       ///< VALUE kg is added to the payload at S, capped at PlantParams::kPayloadMax
  Overrun,          ///< the controller misses periods: no step, the drives keep the last command
  Release,          ///< the operator lets go of the handle: no operator force
  TimeJump,         ///< the frame's time is VALUE (default 1 s) ahead of the true time
  TimeReverse,      ///< the frame's time is one period before the previous frame's
  Estop,            ///< the emergency-stop input is pressed (SensorFrame::estop)
  EnablingRelease,  ///< the enabling (dead-man) input is let go (SensorFrame::enabling false)
};

/// One injected fault. Aggregate-initialise {kind, start, duration} and the kind's defaults
/// apply to axis and value (with_defaults(); parse_fault() returns them filled in).
struct FaultEvent {
  static constexpr int kDefaultAxis = -1;  ///< axis: the kind's default (table)
  static constexpr int kEveryAxis = -2;    ///< axis: all four (stuck-force's default)

  FaultKind kind{FaultKind::Dropout};
  double start{0.0};       ///< S [s], finite, >= 0
  double duration{0.0};    ///< D [s]: S <= t < S + D; < 0: to the end; 0: one period
  int axis{kDefaultAxis};  ///< 0 x, 1 y, 2 z, 3 theta, kEveryAxis or kDefaultAxis
  double value{std::numeric_limits<double>::quiet_NaN()};  ///< SI; NaN: the kind's default
};

/// One row of the table of fault kinds (faults.cpp), from which the parser, the defaults, the
/// CLI's help and --list and the docs' list are derived.
struct FaultKindInfo {
  FaultKind kind;
  std::string_view name;         ///< the CLI's spelling
  std::string_view description;  ///< one line: what the fault stage does while it acts
  bool takes_duration;           ///< accepts :D (a payload change is a step at S: no D)
  double default_duration;       ///< [s] without :D; < 0: until the end; 0: one period
  bool takes_axis;               ///< accepts /AXIS
  int default_axis;              ///< without /AXIS: 0..3 or FaultEvent::kEveryAxis
  bool takes_value;              ///< accepts =VALUE
  double default_value;          ///< without =VALUE [unit]
  std::string_view unit;         ///< VALUE's unit (on theta: rad for m, N·m for N)
  bool value_positive;           ///< VALUE must be > 0; otherwise any finite number
};

/// Every kind, in the order of FaultKind.
std::span<const FaultKindInfo> list_fault_kinds() noexcept;
const FaultKindInfo& fault_kind_info(FaultKind k) noexcept;

/// Names in the CLI's spelling: dropout, nan, spike, stuck-force, encoder-glitch,
/// current-limit, payload-drop, payload-add, overrun, release, time-jump, time-reverse.
std::string_view to_string(FaultKind k) noexcept;
const std::vector<FaultKind>& all_fault_kinds();

/// The table as text, two lines per kind (its syntax and defaults, then what it does), for
/// `iadctl simulate --list` and docs/simulator.md (a test keeps the two equal).
std::string format_fault_kinds();

/// The event with the kind's defaults in place of kDefaultAxis and a NaN value (kinds that
/// take no axis or value keep kDefaultAxis and NaN).
FaultEvent with_defaults(FaultEvent e) noexcept;

/// "KIND@S[:D][/AXIS][=VALUE]" (S >= 0, D > 0 [s]; AXIS x, y, z or theta; VALUE a finite number
/// in SI units), with the kind's defaults filled in. Errors name the spec and what was expected:
/// an unknown kind or axis, a bad or non-finite number, a duration, axis or value the kind does
/// not take.
Expected<FaultEvent> parse_fault(std::string_view spec);

/// The fault stage of the closed-loop runner (scenario.hpp). Per period k, at t_k = k T:
/// <pre>
///   begin_period(t_k)              the events acting in this period: S <= t_k < S + D, or
///                                  (D = 0) the first period with t_k >= S
///   payload_change(m_p)            payload events whose start has come, once each
///   released()                     the operator's force is zero in this period
///   frame = device.read()
///   apply_to_frame(frame)          stuck-force, encoder-glitch, spike, nan, time-jump,
///                                  time-reverse, then dropout
///   if (!skips_controller()) {     overrun: the controller misses this period
///     command = controller.step(frame)
///     delivered(frame)             the frame a dropout repeats
///   }
///   apply_to_command(command)      current-limit: on the way to the drives only
/// </pre>
/// Per frame, while an event acts:
/// - stuck-force: frame.force[AXIS] (every axis: the whole vector) keeps its value of the
///   event's first acting period;
/// - encoder-glitch: frame.position[AXIS] += VALUE;  spike: frame.force[AXIS] = VALUE;
/// - nan: every entry of frame.force and frame.position is NaN;
/// - time-jump: frame.time = t_k + VALUE (the device's own time, VALUE ahead of the truth);
/// - time-reverse: frame.time = t_prev - T, t_prev the time of the frame this stage put out in
///   the previous period (whatever it was; t_k - T in the first period). For an event from
///   period j on, the times are t_(j-1) - T, t_(j-1) - 2T, ...: one period further back each
///   period; after D they are the true t_k again;
/// - dropout: the whole frame, its time included, is the last one delivered.
///
/// Events of one kind act in the order given (two glitches on one axis add up). Dropout and
/// overrun act only once a frame has been delivered (never in the first period).
///
/// RT-safe after create(): the other members are noexcept and do not allocate.
class FaultInjector {
 public:
  /// Applies with_defaults() and validates each event: start finite and >= 0, duration not NaN,
  /// axis and value only where the kind takes them, axis in 0..3 (or kEveryAxis where that is
  /// the default), value finite (and > 0 where the table says so); and the period T > 0 [s],
  /// the device's (time-reverse steps back by it). Allocates the events' state.
  static Expected<FaultInjector> create(std::span<const FaultEvent> events, double period);

  void begin_period(double t) noexcept;
  /// The payload [kg] after the payload events due at this period, applied in the order of the
  /// events: payload-drop gives 0, payload-add min(m_p + VALUE, PlantParams::kPayloadMax);
  /// nullopt when none is due.
  std::optional<double> payload_change(double payload) noexcept;
  bool released() const noexcept { return released_; }
  bool skips_controller() const noexcept { return overrun_ && has_delivered_; }
  void apply_to_frame(SensorFrame<4>& frame) noexcept;
  void delivered(const SensorFrame<4>& frame) noexcept;
  void apply_to_command(CommandFrame<4>& command) const noexcept;

  /// The events, with the kinds' defaults applied.
  std::span<const FaultEvent> events() const noexcept { return events_; }

 private:
  // per event: what it does in this period, and what it remembers
  struct State {
    bool active{false};  // acts in this period
    bool done{false};    // a payload event has been applied
    bool armed{false};   // stuck-force: the force to hold has been read
    bool fired{false};   // a one-period event (D = 0) has acted
    Vec<4> held{Vec<4>::Zero()};
  };

  FaultInjector(std::vector<FaultEvent> events, double period)
      : events_(std::move(events)), state_(events_.size()), period_(period) {}

  std::vector<FaultEvent> events_;
  std::vector<State> state_;
  double period_;          // T [s]
  double t_{0.0};          // t_k of the period begun last [s]
  double last_time_{0.0};  // the time of the frame put out last [s]
  bool has_emitted_{false};
  SensorFrame<4> delivered_;  // the last frame the controller received
  bool has_delivered_{false};
  bool released_{false};
  bool overrun_{false};
  AxisMask weak_drive_;  // the drives at 30 %
};

}  // namespace iad::sim
