#pragma once
/// PlantEngine: the mechanics behind a SimulatedDevice, when they are not the project's own
/// AxisPlant (plant.hpp): MuJoCo (iad/mujoco/mujoco_plant.hpp) is one. The device keeps what
/// both share: the drives' delay line, the sensors and their noise; the engine integrates the
/// four axes, with the drives' current loop (S4) and the holding brakes.
///
/// RT-safe: every member but the destructor is noexcept and allocation-free after creation.

#include <array>
#include <functional>
#include <memory>
#include <string_view>

#include "iad/core/expected.hpp"
#include "iad/sim/plant.hpp"

namespace iad::sim {

struct SimulatedDeviceParams;

class PlantEngine {
 public:
  virtual ~PlantEngine() = default;
  /// Moves n substeps of the device's substep with constant current references [A] (already
  /// saturated at ±I_max) and constant operator forces [N, N·m] at the handle.
  virtual void advance(const std::array<double, 4>& current_reference,
                       const std::array<double, 4>& operator_force, int substeps) noexcept = 0;
  /// The true state of axis i, in the AxisState of plant.hpp.
  virtual AxisState state(int axis) const noexcept = 0;
  /// Commands axis i's holding brake (no effect without one); it acts brake_delay later.
  virtual void command_brake(int axis, bool engage) noexcept = 0;
  /// The payload m_p [kg] >= 0 on every axis.
  virtual void set_payload(double payload) noexcept = 0;
  /// The current that holds axis i against gravity at rest [A].
  virtual double hold_current(int axis) const noexcept = 0;
  /// "mujoco", ...
  virtual std::string_view name() const noexcept = 0;
};

/// Builds an engine for the device's parameters (its plant section, period and substeps).
using EngineFactory =
    std::function<Expected<std::unique_ptr<PlantEngine>>(const SimulatedDeviceParams&)>;

}  // namespace iad::sim
