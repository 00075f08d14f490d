// Hand guiding: the paper's controller drives the simulated 4-DOF IAD while a person pushes the
// handle along x for two seconds, then lets go. Nobody touches the handle before: the controller
// tares the force sensor over its first periods (controller.force.tare_samples; a push during
// the tare is refused). Copy this loop to start your own.
//
//   hand_guiding CONFIG.yaml
#include <cmath>
#include <cstdio>

#include "iad/core/controller.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/simulated_device.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr,
                 "usage: hand_guiding CONFIG.yaml (e.g. PREFIX/share/iadctl/configs/iad4.yaml)\n");
    return 2;
  }
  const auto config = iad::io::load_config(argv[1]);
  if (!config) {
    std::fprintf(stderr, "%s\n", config.error().message.c_str());
    return 2;
  }
  if (!config->simulation) {
    std::fprintf(stderr, "%s: no simulation section\n", argv[1]);
    return 2;
  }
  auto controller = iad::Controller<4>::create(config->controller);
  auto device = iad::sim::SimulatedDevice::create(config->simulation->device, /*seed=*/1);
  if (!controller || !device) {
    std::fprintf(stderr, "%s\n",
                 (!controller ? controller.error() : device.error()).message.c_str());
    return 2;
  }
  const double period = device->period();
  const double tare = config->controller.force.tare_samples * period;  // [s]
  const double start = device->read().position[0];
  double peak_speed = 0.0;
  for (int k = 0; k < static_cast<int>((tare + 6.0) / period); ++k) {
    const iad::SensorFrame<4> frame = device->read();
    const iad::CommandFrame<4> command = controller->step(frame);
    device->write(command);
    // the hand, after the tare: 40 N along +x for 2 s, then nothing (the device comes to rest
    // by itself)
    iad::Vec<4> hand = iad::Vec<4>::Zero();
    if (frame.time >= tare && frame.time < tare + 2.0) hand[0] = 40.0;
    device->advance(hand);
    peak_speed = std::max(peak_speed, std::fabs(device->state().axes[0].drive_velocity));
    if (k % 500 == 0) {
      std::printf("t %.1f s  x %.3f m  v_d %.3f m/s  current %.2f A  %s\n", frame.time,
                  frame.position[0], command.velocity_desired[0], command.current[0],
                  iad::to_string(command.safety.mode));
    }
  }
  const double travel = device->read().position[0] - start;
  std::printf("pushed 2 s with 40 N: x travelled %.3f m, peak speed %.3f m/s\n", travel,
              peak_speed);
  return travel > 0.1 ? 0 : 1;  // it moved the way it was pushed
}
