// Controller<N>::step allocates nothing after construction (docs/control_law.md#real-time-rules).
#include <gtest/gtest.h>

#include <random>

#include "fixtures.hpp"
#include "iad/core/controller.hpp"
#include "no_alloc.hpp"

namespace {

/// The paper's controller with every stage it leaves off turned on, so that each one runs.
iad::ControllerParams<4> all_stages(iad::ControllerType type) {
  iad::ControllerParams<4> p = iad::test::paper_params(type);
  p.input.velocity_filter_hz.setConstant(50.0);   // the velocity filter (the paper: raw)
  p.force.tare_samples = 10;                      // the tare (the paper: a known bias)
  p.force.drift_rate_max.setConstant(0.05);       // and the bias's tracking
  p.force.yaw_axis = 3;                           // the rotation of the forces into the base
  p.virtual_limits.stiffness.setConstant(100.0);  // the bounds' spring
  p.virtual_limits.cancel_gated_force = true;     // and eq. 62
  p.pid.ki.setConstant(10.0);                     // the PID's integral
  p.pid.kd.setConstant(0.01);                     // and derivative
  p.drive.current_rate_max.setConstant(5000.0);   // the current's rate limit
  p.computed_torque.force_feedforward = true;     // the measured push fed forward
  p.variable_admittance.enabled = true;           // the damping from the intent
  p.stability.enabled = true;                     // and against a coupled oscillation
  return p;
}

}  // namespace

TEST(NoAllocation, HundredThousandStepsOfEveryControllerType) {
  for (auto type : {iad::ControllerType::OpenLoop, iad::ControllerType::Pid,
                    iad::ControllerType::ComputedTorque}) {
    auto c = *iad::Controller<4>::create(all_stages(type));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> force(-300.0, 300.0);
    iad::SensorFrame<4> f;
    f.position = iad::Vec<4>(1.6, 1.0, 0.26, 0.0);
    std::vector<iad::SensorFrame<4>> frames(1000);  // inputs prepared before counting
    for (std::size_t k = 0; k < frames.size(); ++k) {
      for (int i = 0; i < 4; ++i)
        f.force[i] = force(rng);
      if (k % 97 == 5) f.force[1] = std::nan("");
      if (k % 101 == 7) f.position[2] = 1e9;
      frames[k] = f;
      f.position = iad::Vec<4>(1.6, 1.0, 0.26, 0.0);
    }
    (void)c.step(frames[0]);  // warm up
    iad::test::AllocationCounter counter;
    double sink = 0.0;
    for (int k = 1; k <= 100000; ++k) {
      auto frame = frames[static_cast<std::size_t>(k) % frames.size()];
      frame.time = k * 0.002;
      sink += c.step(frame).current[0];
      if (k % 5000 == 0) (void)c.reset_faults();  // a refused tare taken again
    }
    EXPECT_EQ(counter.count(), 0u) << "controller type " << static_cast<int>(type);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

TEST(NoAllocation, TheCounterSeesAnAllocation) {
  iad::test::AllocationCounter counter;
  auto* p = new std::vector<double>(100);
  EXPECT_GE(counter.count(), 1u);
  delete p;
}
