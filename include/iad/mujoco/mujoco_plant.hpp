#pragma once
/// The 4-DOF IAD in MuJoCo: a second simulated device whose mechanics are another engine's, for
/// checking the controller against physics that are not its own model.
///
/// The model (MJCF) is generated from the config's plant section, never kept by hand: a serial
/// chain in which the x bridge carries the y carriage, which carries the z column, which
/// carries the θ head and the payload. Each axis is a drive joint (its motor force K_f i,
/// viscous friction f_v as joint damping, Coulomb friction f_c as frictionloss, the encoder)
/// and a flexible joint in series (a spring and damper set for the mode frequency f_fl and
/// ratio ζ at zero payload) that carries the rest of the chain; the operator's force acts at
/// the handle, on the last body. The bodies' masses make each axis's moving mass the config's:
/// M_x = 507 kg moves everything, M_y everything from the y carriage on, M_z the column and the
/// head; the head's inertia about z is J_θ. The payload is a point mass at r_p = √p_θ from the θ
/// axis. Gravity acts on z. Each axis's own mass (M_i less what it carries) is split by the
/// drive fraction ρ between its drive and its flexible body.
///
/// What it does not model (the differences from the project's plant, plant.hpp): stiction
/// above f_c and the Stribeck curve (MuJoCo's frictionloss is one level), and the drive/
/// structure split of the whole moving mass (here only the axis's own mass is split, so the
/// flexible mode moves a larger share of it). The drives' current loop (S4), their command
/// delay and the sensors are the project's, shared with the project's device.
///
/// Timestep h = T / substeps (substeps per control period, default 4: 0.5 ms at 2 ms), Euler
/// with implicit joint damping; the step-response test (tests/mujoco) bounds its error.

#include <memory>
#include <string>

#include "iad/core/expected.hpp"
#include "iad/sim/plant_engine.hpp"
#include "iad/sim/simulated_device.hpp"

namespace iad::mujoco {

/// MuJoCo substeps per control period (timestep T / n).
inline constexpr int kDefaultSubsteps = 4;
/// The θ head's share of M_z (an assumption: the config gives the column's mass, not the head's).
inline constexpr double kHeadMassFraction = 0.1;

/// The MJCF text of the device (errors: a chain whose masses do not nest, M_x > M_y > M_z).
Expected<std::string> mjcf_model(const sim::SimulatedDeviceParams& params,
                                 int substeps = kDefaultSubsteps);

/// The engine for SimulatedDevice (plant_engine.hpp).
Expected<std::unique_ptr<sim::PlantEngine>> make_engine(const sim::SimulatedDeviceParams& params,
                                                        int substeps = kDefaultSubsteps);
/// make_engine as a factory for SimulatedDevice::create and sim::RunOptions.
sim::EngineFactory engine_factory(int substeps = kDefaultSubsteps);

/// MuJoCo's version, as mj_versionString() gives it.
std::string version();

}  // namespace iad::mujoco
