// The variable admittance (docs/control_law.md#variable-admittance) in the closed loop on the
// simulated IAD, measured on the plant's state: the same push on x gives a higher peak speed than
// the constant damping, and a long hard push toward a bound still ends with the structure inside
// the walls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "iad/core/controller.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/simulated_device.hpp"
#include "shipped_config.hpp"

namespace {

struct PushRun {
  double peak_speed{0.0};   // max |ẋ| of the structure [m/s]
  double x_max{-1e9};       // the farthest x of the structure [m]
  double x_end{0.0};        // x of the structure at the end [m]
  double speed_end{0.0};    // |ẋ| at the end [m/s]
  double damping_min{1e9};  // the lowest variable damping on x [N·s/m]
  double damping_max{0.0};  // the highest [N·s/m]
  bool latched{false};
};

// push [N] on x for push_s seconds, then hands off, for seconds in all
PushRun push(bool variable, double force, double push_s, double seconds) {
  auto config = iad::test::shipped_config();
  config.controller.variable_admittance.enabled = variable;
  auto ctl = *iad::Controller<4>::create(config.controller);
  auto sim = *iad::sim::SimulatedDevice::create(config.simulation->device, 1);
  PushRun r;
  const double t = config.controller.period;
  // the push from the end of the tare (nobody at the handle before)
  const int tare = config.controller.force.tare_samples;
  const int n = static_cast<int>(std::lround(seconds / t)) + tare;
  for (int k = 0; k < n; ++k) {
    iad::Vec<4> f = iad::Vec<4>::Zero();
    if (k >= tare && (k - tare) * t < push_s) f[0] = force;
    sim.write(ctl.step(sim.read()));
    sim.advance(f);
    const iad::sim::PlantState st = sim.state();
    const auto& x = st.axes[0];
    r.peak_speed = std::max(r.peak_speed, std::fabs(x.structure_velocity));
    r.x_max = std::max(r.x_max, x.structure_position);
    r.damping_min = std::min(r.damping_min, ctl.variable_damping()[0]);
    r.damping_max = std::max(r.damping_max, ctl.variable_damping()[0]);
  }
  r.x_end = sim.state().axes[0].structure_position;
  r.speed_end = std::fabs(sim.state().axes[0].structure_velocity);
  r.latched = ctl.safety().any_latched();
  return r;
}

}  // namespace

// 25 N for 0.8 s from mid-stroke: lower damping while it speeds up, so it goes faster
TEST(VariableAdmittanceClosedLoop, TheSamePushGivesAHigherPeakSpeed) {
  const PushRun c = push(false, 25.0, 0.8, 4.0);
  const PushRun v = push(true, 25.0, 0.8, 4.0);
  std::printf("25 N for 0.8 s: peak %.3f m/s constant, %.3f m/s variable (c in [%.1f, %.1f])\n",
              c.peak_speed, v.peak_speed, v.damping_min, v.damping_max);
  EXPECT_FALSE(c.latched);
  EXPECT_FALSE(v.latched);
  EXPECT_GT(v.peak_speed, 1.05 * c.peak_speed);
  EXPECT_LT(v.damping_min, 40.0);  // it did speed up with less damping
  EXPECT_GT(v.damping_max, 70.0);  // and slowed down with more
  EXPECT_EQ(c.damping_min, 60.0);  // off: c_0 throughout
  EXPECT_LT(v.speed_end, 0.005);   // at rest at the end
}

// 150 N toward +x for 6 s: the virtual limits stop the structure inside the wall with the
// stage on as with it off (upper 3.3 m, SLP's tolerance 0.03 m)
TEST(VariableAdmittanceClosedLoop, AHardPushTowardABoundStillStopsInsideTheWalls) {
  auto config = iad::test::shipped_config();
  const double upper = config.controller.virtual_limits.upper[0];
  for (bool variable : {false, true}) {
    const PushRun r = push(variable, 150.0, 6.0, 7.0);
    std::printf("150 N toward x = %.2f m, %s: farthest x %.4f m, peak %.3f m/s\n", upper,
                variable ? "variable" : "constant", r.x_max, r.peak_speed);
    EXPECT_FALSE(r.latched) << (variable ? "variable" : "constant");
    EXPECT_LT(r.x_max, upper) << (variable ? "variable" : "constant");
    EXPECT_LT(r.speed_end, 0.005);
  }
}
