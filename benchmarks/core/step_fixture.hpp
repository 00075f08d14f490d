#pragma once
// The step benchmarks' fixture: Controller<4> with every stage and every safety function on,
// around the ideal device of tests/support/fixtures.hpp (the next frame is where the command
// puts it), under an operator who pushes it around mid-workspace. Shared by
// controller_benchmark.cpp and step_count.cpp; IAD_BENCH_BASELINE builds it against the API
// before the safety functions (benchmarks/core/compare_step.sh), which has neither
// paper_controller_params() nor the ideal device: that build sets the paper's values its API
// has by hand and keeps its own loop.
#include <cmath>
#include <random>
#include <vector>

#include "iad/core/controller.hpp"
#ifndef IAD_BENCH_BASELINE
#include "fixtures.hpp"
#endif

namespace iad_bench {

#ifndef IAD_BENCH_BASELINE
/// The paper's controller, and the current's rate limit and the force bias's tracking it leaves
/// off (stages more to run; the tare is off: the operator pushes from the first period).
inline iad::ControllerParams<4> all_stages(iad::ControllerType type) {
  iad::ControllerParams<4> p = iad::test::paper_params(type);
  p.drive.current_rate_max.setConstant(10000.0);
  p.force.drift_rate_max = iad::Vec<4>(0.05, 0.05, 0.05, 0.005);  // the bias's tracking
  p.force.tare_samples = 0;  // pushed from the first period: a tare would be refused
  return p;
}
#else
inline iad::ControllerParams<4> all_stages(iad::ControllerType type) {
  iad::ControllerParams<4> p;
  p.type = type;
  p.input.position_min = iad::Vec<4>(-0.2, -0.2, -0.2, -1.3);
  p.input.position_max = iad::Vec<4>(3.5, 2.35, 0.72, 1.3);
  p.force.deadband = iad::Vec<4>(1, 1, 1, 0.1);
  p.force.lowpass_hz.setConstant(20.0);
  p.admittance.mass = iad::Vec<4>(36, 36, 36, 3.6);
  p.admittance.damping = iad::Vec<4>(60, 60, 60, 6);
  p.saturation.limit = iad::Vec<4>(0.7, 0.7, 0.35, 1.0);
  p.saturation.delta = iad::Vec<4>(0.23, 0.23, 0.115, 0.33);
  p.acceleration.accel = iad::Vec<4>(2, 2, 2, 3);
  p.acceleration.decel = iad::Vec<4>(3, 3, 3, 4.5);
  p.virtual_limits.enabled = true;
  p.virtual_limits.lower = iad::Vec<4>(0, 0, 0, -1.047);
  p.virtual_limits.upper = iad::Vec<4>(3.3, 2.15, 0.52, 1.047);
  p.virtual_limits.margin = iad::Vec<4>(0.06, 0.06, 0.03, 0.05);
  p.virtual_limits.band = iad::Vec<4>(0.3, 0.3, 0.1, 0.3);
  p.pid.kp = iad::Vec<4>(50, 60, 15, 30);
  p.pid.gravity_feedforward = true;
  p.computed_torque.feedback_gain = iad::Vec<4>(40, 40, 12, 24);
  p.model.mass = iad::Vec<4>(507, 356, 150, 30);
  p.model.viscous = iad::Vec<4>(369, 32, 300, 20);
  p.model.coulomb = iad::Vec<4>(92, 71, 60, 6);
  p.model.gravity = iad::Vec<4>(0, 0, 9.81, 0);
  p.drive.force_constant = iad::Vec<4>(50, 50, 200, 5);
  p.drive.current_rate_max.setConstant(10000.0);
  return p;
}
#endif

/// An operator pushing the device around mid-workspace (prepared up front).
inline std::vector<iad::Vec<4>> forces(std::size_t n) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.4);
  std::vector<iad::Vec<4>> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * 0.002;
    for (int i = 0; i < 4; ++i) {
      const double amplitude[] = {60.0, 60.0, 60.0, 6.0};
      out[k][i] = amplitude[i] * std::sin(2.0 * M_PI * 0.3 * t + i) + noise(rng);
    }
  }
  return out;
}

#ifndef IAD_BENCH_BASELINE
/// The ideal device around the controller (fixtures.hpp), mid-workspace.
struct Loop : iad::test::IdealRig<4> {
  explicit Loop(iad::ControllerType type) : Loop(all_stages(type)) {}
  explicit Loop(const iad::ControllerParams<4>& p) : IdealRig(p, iad::test::mid_workspace()) {}
};
#else
struct Loop {
  explicit Loop(iad::ControllerType type) : c(*iad::Controller<4>::create(all_stages(type))) {
    f.position = iad::Vec<4>(1.65, 1.075, 0.26, 0.0);
    f.has_velocity = true;
  }
  iad::CommandFrame<4> step(const iad::Vec<4>& force) noexcept {
    f.time += 0.002;
    f.force = force;
    const iad::CommandFrame<4> out = c.step(f);
    f.position = out.position_reference;
    f.velocity = out.velocity_desired;
    return out;
  }
  iad::Controller<4> c;
  iad::SensorFrame<4> f;
};
#endif

}  // namespace iad_bench
