#pragma once
/// --device sim|mujoco: the simulated device's mechanics, for simulate and run.
#include <cstdio>
#include <string>

#include "iad/sim/plant_engine.hpp"
#ifdef IAD_HAVE_MUJOCO
#include "iad/mujoco/mujoco_plant.hpp"
#endif

namespace iadctl {

/// The engine of `device` ("sim": the project's plant, an empty factory; "mujoco"), or false
/// with the message printed as `iadctl COMMAND: ...`.
inline bool device_engine(const char* command, const std::string& device,
                          iad::sim::EngineFactory& engine) {
  if (device == "sim") {
    engine = {};
    return true;
  }
#ifdef IAD_HAVE_MUJOCO
  if (device == "mujoco") {
    engine = iad::mujoco::engine_factory();
    return true;
  }
  std::fprintf(stderr, "iadctl %s: --device must be sim or mujoco (got '%s')\n", command,
               device.c_str());
#else
  std::fprintf(stderr,
               "iadctl %s: --device must be sim (got '%s'; this build has no MuJoCo part)\n",
               command, device.c_str());
#endif
  return false;
}

}  // namespace iadctl
