// Controller<N>::step allocates nothing after construction (docs/control_law.md#real-time-rules).
#include <gtest/gtest.h>

#include <random>

#include "iad/core/controller.hpp"
#include "no_alloc.hpp"

namespace {

iad::ControllerParams<4> all_stages(iad::ControllerType type) {
  iad::ControllerParams<4> p;
  p.type = type;
  p.input.velocity_filter_hz.setConstant(50.0);
  p.force.tare_samples = 10;
  p.force.deadband.setConstant(1.0);
  p.force.lowpass_hz.setConstant(20.0);
  p.force.yaw_axis = 3;
  p.virtual_limits.enabled = true;
  p.virtual_limits.lower = iad::Vec<4>(0, 0, 0, -1.047);
  p.virtual_limits.upper = iad::Vec<4>(3.3, 2.15, 0.52, 1.047);
  p.virtual_limits.margin = iad::Vec<4>(0.06, 0.06, 0.03, 0.05);
  p.virtual_limits.band = iad::Vec<4>(0.3, 0.3, 0.1, 0.4);
  p.virtual_limits.stiffness.setConstant(100.0);
  p.virtual_limits.cancel_gated_force = true;
  p.saturation.limit = iad::Vec<4>(0.7, 0.7, 0.35, 1.0);
  p.saturation.delta = iad::Vec<4>(0.23, 0.23, 0.115, 0.33);
  p.pid.ki.setConstant(10.0);
  p.pid.kd.setConstant(0.01);
  p.model.mass = iad::Vec<4>(507, 356, 150, 30);
  p.model.coulomb = iad::Vec<4>(92, 71, 60, 6);
  p.model.gravity = iad::Vec<4>(0, 0, 9.81, 0);
  p.model.payload_max = 113.0;
  p.drive.force_constant = iad::Vec<4>(50, 50, 200, 5);
  p.drive.current_rate_max.setConstant(5000.0);
  p.jerk.jerk_limit = iad::Vec<4>(40, 40, 40, 60);
  p.acceleration.decel = iad::Vec<4>(3, 3, 3, 4.5);
  p.acceleration.accel = iad::Vec<4>(2, 2, 2, 3);
  p.computed_torque.force_feedforward = true;
  p.safety.speed_limit = 1.1 * p.saturation.limit;
  p.safety.brake = {false, false, true, false};
  p.safety.standstill_window = iad::Vec<4>(0, 0, 0.02, 0);
  p.safety.force_stuck_time = 0.2;
  p.variable_admittance.enabled = true;  // the damping from the intent
  p.payload_estimation.enabled = true;   // the payload online, the model following it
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
