#pragma once
/// Fault injection for the simulated device (`iadctl simulate --fault KIND@SECONDS[:DURATION]`):
/// sensor, drive, payload, computer and operator faults, applied by FaultInjector (the fault
/// stage of the closed-loop runner), so that the safety monitor's reactions can be shown and
/// tested.

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "iad/core/expected.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/types.hpp"

namespace iad::sim {

enum class FaultKind {
  Dropout,        ///< sensor frames stop arriving: the controller keeps reading the last one
  Nan,            ///< a burst of NaN in every force and position
  Spike,          ///< a force impulse far beyond the sensor range on x (10 kN)
  StuckForce,     ///< the force reading freezes at its value at the start
  EncoderGlitch,  ///< the x position reading jumps by 0.1 m and stays offset
  CurrentLimit,   ///< the drives deliver 30 % of the commanded current
  PayloadDrop,    ///< the payload goes to 0 kg (run with --payload 113)
  PayloadAdd,     ///< the payload goes to 113 kg
  Overrun,        ///< the controller misses periods: no step, the drives keep the last command
  Release,        ///< the operator lets go of the handle: no operator force from then on
};

struct FaultEvent {
  FaultKind kind{FaultKind::Dropout};
  double start{0.0};     ///< [s], >= 0
  double duration{0.0};  ///< [s]; acts for start <= t < start + duration; < 0: until the end
};

/// One row of the table of fault kinds (faults.cpp), from which the parser, the CLI's help and
/// the docs' list are derived.
struct FaultKindInfo {
  FaultKind kind;
  std::string_view name;         ///< the CLI's spelling
  std::string_view description;  ///< one line: what the fault stage does while it acts
  double default_duration;       ///< [s] when the spec has no :DURATION; < 0: until the end
};

/// Every kind, in the order of FaultKind.
std::span<const FaultKindInfo> list_fault_kinds() noexcept;
const FaultKindInfo& fault_kind_info(FaultKind k) noexcept;

/// Names in the CLI's spelling: dropout, nan, spike, stuck-force, encoder-glitch,
/// current-limit, payload-drop, payload-add, overrun, release.
std::string_view to_string(FaultKind k) noexcept;
const std::vector<FaultKind>& all_fault_kinds();

/// "KIND@SECONDS[:DURATION]". Without a duration: the kind's default_duration (dropout 0.1 s,
/// nan 0.02 s, spike 0.01 s, overrun 0.05 s; the others last until the end of the run).
Expected<FaultEvent> parse_fault(std::string_view spec);

/// The fault stage of the closed-loop runner (scenario.hpp). Per period k, at t_k = k T:
/// <pre>
///   begin_period(t_k)              the events acting in this period: start <= t_k < start + D
///   payload_change(m_p)            payload events whose start has come, once each
///   released()                     the operator's force is zero in this period
///   frame = device.read()
///   apply_to_frame(frame)          stuck-force, encoder-glitch, spike, nan, then dropout
///   if (!skips_controller()) {     overrun: the controller misses this period
///     command = controller.step(frame)
///     delivered(frame)             the frame a dropout repeats
///   }
///   apply_to_command(command)      current-limit: on the way to the drives only
/// </pre>
/// Dropout and overrun act only once a frame has been delivered (never in the first period).
/// RT-safe after create(): the other members are noexcept and do not allocate.
class FaultInjector {
 public:
  /// Validates the events (start finite and >= 0, duration not NaN) and allocates their state.
  static Expected<FaultInjector> create(std::span<const FaultEvent> events);

  void begin_period(double t) noexcept;
  /// The payload [kg] after the payload events due at this period (payload-drop: 0 kg,
  /// payload-add: 113 kg), applied in the order of the events; nullopt when none is due.
  std::optional<double> payload_change(double payload) noexcept;
  bool released() const noexcept { return released_; }
  bool skips_controller() const noexcept { return overrun_ && has_delivered_; }
  void apply_to_frame(SensorFrame<4>& frame) noexcept;
  void delivered(const SensorFrame<4>& frame) noexcept;
  void apply_to_command(CommandFrame<4>& command) const noexcept;

  std::span<const FaultEvent> events() const noexcept { return events_; }

 private:
  // per event: what it does in this period, and what it remembers
  struct State {
    bool active{false};  // acts in this period
    bool done{false};    // a payload event has been applied
    bool armed{false};   // stuck-force: the force to hold has been read
    Vec<4> held{Vec<4>::Zero()};
  };

  explicit FaultInjector(std::span<const FaultEvent> events)
      : events_(events.begin(), events.end()), state_(events.size()) {}

  std::vector<FaultEvent> events_;
  std::vector<State> state_;
  double t_{0.0};             // t_k of the period begun last [s]
  SensorFrame<4> delivered_;  // the last frame the controller received
  bool has_delivered_{false};
  bool released_{false};
  bool overrun_{false};
  bool weak_drive_{false};
};

}  // namespace iad::sim
