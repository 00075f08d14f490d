#pragma once
/// Fault injection for the simulated device (`iadctl simulate --fault KIND@SECONDS[:DURATION]`):
/// sensor, drive, payload, computer and operator faults applied by the closed-loop runner, so
/// that the safety monitor's reactions can be shown and tested.

#include <string>
#include <string_view>
#include <vector>

#include "iad/core/expected.hpp"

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
  double start{0.0};     ///< [s]
  double duration{0.0};  ///< [s]; < 0: until the end of the run
  bool active(double t) const noexcept {
    return t >= start && (duration < 0.0 || t < start + duration);
  }
};

/// Names in the CLI's spelling: dropout, nan, spike, stuck-force, encoder-glitch,
/// current-limit, payload-drop, payload-add, overrun, release.
std::string_view to_string(FaultKind k) noexcept;
const std::vector<FaultKind>& all_fault_kinds();

/// "KIND@SECONDS[:DURATION]". Without a duration: dropout 0.1 s, nan 0.02 s, spike 0.01 s,
/// overrun 0.05 s; the others last until the end of the run.
Expected<FaultEvent> parse_fault(std::string_view spec);

}  // namespace iad::sim
