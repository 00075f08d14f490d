#pragma once
/// The shaping chain alone: an operator force through force conditioning, admittance, velocity
/// saturation and acceleration limits, on an ideal device that follows the reference exactly
/// (paper Figs 5 and 6; docs/reproduce.md#fig-5-velocity-saturation,
/// docs/reproduce.md#fig-6-acceleration-limits). Not RT code.

#include <vector>

#include "iad/core/controller.hpp"

namespace iad::experiments {

struct ShapingInput {
  int axis{0};              ///< the pushed axis
  double amplitude{70.0};   ///< F [N] of f = F sin(2π f_0 t) (Fig. 5: 70 N)
  double frequency{0.4};    ///< f_0 [Hz] (Fig. 5: 0.4 Hz)
  double seconds{2.5};      ///< duration [s] (paper Fig. 5: 2.5 s)
  double noise_sigma{0.0};  ///< white force-sensor noise added to the force [N]; 0: none
  unsigned seed{1};         ///< seed of that noise
};

struct ShapingSeries {
  std::vector<double> time, force, velocity_desired, acceleration_desired, jerk;
  double jerk_max{0.0};          ///< max |j_d| [m/s³] (docs/reproduce.md#the-jerk-metric)
  double velocity_max{0.0};      ///< max |v_d| [m/s]
  double acceleration_max{0.0};  ///< max |a_d| [m/s²]
};

/// Runs the controller of `params` with the force on one axis; the device's position and
/// velocity are the controller's own reference (an ideal device), so only shaping shows.
/// j_d[k] = (a_d[k] - a_d[k-1]) / T, zero at the first sample.
Expected<ShapingSeries> run_shaping(const ControllerParams<4>& params, const ShapingInput& in);

}  // namespace iad::experiments
