#pragma once
/// The drawing tasks that several experiments run (fig10: the maze; fig12: the circles;
/// variable_admittance: both, constant against variable damping), with the measures the paper
/// reports and the operator's effort. Not RT code.

#include <string_view>
#include <vector>

#include "sim_support.hpp"

namespace iad::experiments {

/// One maze run: the pen path, completion, the paper's overshoot, the effort.
struct MazeRun {
  std::vector<double> time, x, y;  ///< pen (handle) path relative to its start [m]
  double completion{0.0};          ///< [s]
  double overshoot{0.0};           ///< [m]
  double deviation_max{0.0};       ///< largest distance from the centreline [m]
  double effort{0.0};      ///< ∫ |f_xy| dt of the operator's force up to completion [N·s]
  double peak_speed{0.0};  ///< max |v_xy| of the structure up to completion [m/s]
};

/// The maze scenario with run's controller, subject and seed (run.scenario is set to "maze").
Expected<MazeRun> maze_run(const Context& ctx, std::string_view experiment, SimRun run);

/// One circles run: the measured x-y path, the axis ratio over [t0, t1), the effort there.
struct CirclesRun {
  std::vector<double> time, x, y;
  double ratio{0.0};       ///< sqrt(λ_min/λ_max), docs/reproduce.md#fig-12-circles
  double effort{0.0};      ///< ∫ |f_xy| dt over [t0, t1) [N·s]
  double radius_rms{0.0};  ///< RMS of |p - p̄| - mean radius over [t0, t1) [m]
};

/// The run as given (its scenario: circles or rotating-force), measured over [t0, t1) [s].
Expected<CirclesRun> circles_run(const Context& ctx, std::string_view experiment, const SimRun& run,
                                 double t0, double t1);

}  // namespace iad::experiments
