// Controller<4>::step over arbitrary sensor frames: every output finite and bounded.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "iad/io/config.hpp"

namespace {
const iad::io::Config& config() {
  static const iad::io::Config c = [] {
    auto r = iad::io::load_config(IAD_FUZZ_CONFIG);
    if (!r) std::abort();
    r->controller.virtual_limits.enabled = true;
    return *r;
  }();
  return c;
}

void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& p = config().controller;
  auto c = iad::Controller<4>::create(p);
  if (!c) std::abort();
  // each frame: time, 4 forces, 4 positions, 4 velocities, has_velocity: 13 doubles + 1 byte
  constexpr std::size_t kFrame = 13 * sizeof(double) + 1;
  double t = 0.0;
  for (std::size_t off = 0; off + kFrame <= size; off += kFrame) {
    double v[13];
    std::memcpy(v, data + off, sizeof v);
    iad::SensorFrame<4> f;
    // half the frames keep a sane clock so that the chain runs deep, half take the raw value
    t += 0.002;
    f.time = (data[off + 13 * sizeof(double)] & 1) ? v[0] : t;
    for (int i = 0; i < 4; ++i) {
      f.force[i] = v[1 + i];
      f.position[i] = v[5 + i];
      f.velocity[i] = v[9 + i];
    }
    f.has_velocity = (data[off + 13 * sizeof(double)] & 2) != 0;
    const auto out = c->step(f);
    for (int i = 0; i < 4; ++i) {
      // v_sat bounds what the operator commands; an enable in motion or a stop ramp starts at
      // the measured velocity, which the input check bounds by input.velocity_max
      const double v_bound = std::fmax(p.saturation.limit[i], p.input.velocity_max[i]);
      check(std::isfinite(out.current[i]) && std::fabs(out.current[i]) <= p.drive.current_max[i]);
      check(std::isfinite(out.velocity_desired[i]) &&
            std::fabs(out.velocity_desired[i]) <= v_bound + 1e-12);
      check(std::isfinite(out.acceleration_desired[i]));
      check(std::isfinite(out.position_reference[i]));
    }
  }
  return 0;
}
