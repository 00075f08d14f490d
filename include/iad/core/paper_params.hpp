#pragma once
/// The controller of the paper's device (the 4-DOF gantry IAD of Lecours & Gosselin, ISER 2012),
/// in one place: the values of the `controller` section of configs/iad4.yaml, whose comments
/// give the source of each (a test loads the config and compares every key with this). For
/// tests, benchmarks and examples that need the paper's controller without reading a file.
///
/// Not RT code.

#include "iad/core/controller.hpp"

namespace iad {

/// The controller section of configs/iad4.yaml: computed torque at 2 ms, m 36 kg, c 60 N·s/m,
/// cubic saturation at v_sat 0.7 m/s with δ 0.23, K_P 50/60 and K_fb 40 A·s/m on x/y, β 0.9,
/// the model of Table 1 (paper §5-7; placeholders on z and theta; docs/control_law.md#one-period
/// gives each value's source).
ControllerParams<4> paper_controller_params();

}  // namespace iad
