// The MuJoCo device against independent references: each axis's step response against the
// closed form of a mass with viscous and Coulomb friction at the timestep it runs at, and the
// same scenario on both devices agreeing within 5 % of the motion without being identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "iad/io/config.hpp"
#include "iad/mujoco/mujoco_plant.hpp"
#include "iad/sim/scenario.hpp"
#include "iad/sim/simulated_device.hpp"
#include "no_alloc.hpp"
#include "shipped_config.hpp"

namespace {

using iad::sim::SimulatedDeviceParams;

SimulatedDeviceParams shipped() {
  return iad::test::shipped_config().simulation->device;
}

TEST(Mujoco, TheModelIsGeneratedFromTheConfigAndLoads) {
  const auto p = shipped();
  const auto xml = iad::mujoco::mjcf_model(p);
  ASSERT_TRUE(xml) << xml.error().message;
  EXPECT_NE(xml->find("x_drive"), std::string::npos);
  EXPECT_NE(xml->find("frictionloss='88'"), std::string::npos) << *xml;  // the config's f_c
  auto e = iad::mujoco::make_engine(p);
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_EQ((*e)->name(), "mujoco");
  // a chain whose masses do not nest is refused with a reason
  auto bad = p;
  bad.plant.axes[1].mass = 600.0;
  const auto r = iad::mujoco::make_engine(bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("M_x > M_y > M_z"), std::string::npos);
}

// A constant drive force F on axis i from rest: v(t) = (F - f_c - w)/f_v (1 - e^{-f_v t / M}),
// w the weight on z, M the axis's moving mass with the payload. The flexible mode is damped
// critically here so that the rigid response can be read after 0.3 s.
class StepResponse : public ::testing::TestWithParam<int> {};

TEST_P(StepResponse, EachAxisFollowsTheClosedFormOfAMassWithFriction) {
  const int axis = GetParam();
  auto p = shipped();
  p.plant.payload = 60.0;
  for (auto& a : p.plant.axes) {
    a.mode_damping_ratio = 1.0;
    a.current_time_constant = 0.0;
    a.brake_force = 0.0;
  }
  auto e = iad::mujoco::make_engine(p);
  ASSERT_TRUE(e) << e.error().message;
  iad::sim::PlantEngine& eng = **e;
  const auto& a = p.plant.axes[static_cast<std::size_t>(axis)];
  const double M = a.mass + a.payload_inertia * p.plant.payload;
  const double weight = a.gravity * M;
  std::array<double, 4> current{}, force{};
  for (int i = 0; i < 4; ++i)
    current[static_cast<std::size_t>(i)] = eng.hold_current(i);
  const double F = weight + 3.0 * a.coulomb + 0.5 * a.viscous;  // a drive force well above f_c
  current[static_cast<std::size_t>(axis)] = F / a.force_constant;
  double worst = 0.0;
  const double v_ss = (F - weight - a.coulomb) / a.viscous;
  for (int k = 1; k <= 1500; ++k) {  // 3 s
    eng.advance(current, force, 1);
    const double t = k * p.period;
    const double v_cf = v_ss * (1.0 - std::exp(-a.viscous * t / M));
    if (t > 0.3) worst = std::max(worst, std::fabs(eng.state(axis).drive_velocity - v_cf));
  }
  std::printf("axis %d: steady %.4f, worst error %.3g (%.2f %%)\n", axis, v_ss, worst,
              100.0 * worst / v_ss);
  // within 2 % of the steady speed at the 0.5 ms timestep, Coulomb's constraint included
  EXPECT_LT(worst, 0.02 * v_ss) << "axis " << axis << ", v_ss " << v_ss;
  // the other axes stay where they are
  for (int i = 0; i < 4; ++i) {
    if (i != axis) {
      EXPECT_LT(std::fabs(eng.state(i).drive_velocity), 1e-3) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Axes, StepResponse, ::testing::Values(0, 1, 2, 3));

// The same scenario, seed and plant on both devices: the positions agree within 5 % of the
// range of the motion (they model the same physics) and differ (they are not the same code)
TEST(Mujoco, BothDevicesAgreeOnTheSameScenario) {
  const iad::io::Config& config = iad::test::shipped_config();
  iad::sim::RunOptions o;
  o.scenario = "sine";
  o.seconds = 6.0;
  const auto a = iad::sim::run_scenario(*config.simulation, config.controller, o);
  o.engine = iad::mujoco::engine_factory();
  const auto b = iad::sim::run_scenario(*config.simulation, config.controller, o);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  const auto& xa = *a->column("x_position");
  const auto& xb = *b->column("x_position");
  ASSERT_EQ(xa.size(), xb.size());
  const auto [lo, hi] = std::minmax_element(xa.begin(), xa.end());
  const double range = *hi - *lo;
  ASSERT_GT(range, 0.2);
  double worst = 0.0, differ = 0.0;
  for (std::size_t k = 0; k < xa.size(); ++k) {
    worst = std::max(worst, std::fabs(xa[k] - xb[k]));
    differ += xa[k] != xb[k];
  }
  std::printf("x range %.3f m, worst difference %.4f m (%.2f %%), %g of %zu samples differ\n",
              range, worst, 100.0 * worst / range, differ, xa.size());
  EXPECT_LT(worst, 0.05 * range) << "range " << range;
  EXPECT_GT(differ, 0.5 * static_cast<double>(xa.size()));
}

// The device's period on MuJoCo allocates nothing: read, write, advance (mj_step's work lives
// in mjData's arena, made once)
TEST(Mujoco, APeriodAllocatesNothing) {
  auto d = iad::sim::SimulatedDevice::create(shipped(), 3, iad::mujoco::engine_factory());
  ASSERT_TRUE(d) << d.error().message;
  iad::CommandFrame<4> c;
  c.current = iad::Vec<4>(2.0, -1.0, d->axis(2).hold_current(), 0.5);
  for (int k = 0; k < 10; ++k) {  // warm up
    (void)d->read();
    d->write(c);
    d->advance(iad::Vec<4>(10.0, 0.0, 0.0, 0.0));
  }
  iad::test::AllocationCounter counter;
  double x = 0.0;
  for (int k = 0; k < 500; ++k) {
    x += d->read().position[0];
    d->write(c);
    d->advance(iad::Vec<4>(10.0, 0.0, 0.0, 0.0));
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(x));
  EXPECT_GT(d->state().axes[0].drive_position, 0.0);  // it moved
}

// A payload attached while the device moves: its state does not jump (MuJoCo's mj_setConst
// would leave it at qpos0), and z then carries the new weight
TEST(Mujoco, APayloadChangesTheMassNotTheState) {
  auto e = iad::mujoco::make_engine(shipped());
  ASSERT_TRUE(e);
  iad::sim::PlantEngine& eng = **e;
  std::array<double, 4> current{3.0, -2.0, eng.hold_current(2), 0.5}, force{};
  for (int i = 0; i < 4; ++i)
    eng.command_brake(i, false);
  for (int k = 0; k < 500; ++k)
    eng.advance(current, force, 1);
  std::array<iad::sim::AxisState, 4> before{};
  for (int i = 0; i < 4; ++i)
    before[static_cast<std::size_t>(i)] = eng.state(i);
  eng.set_payload(113.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(eng.state(i).drive_position, before[static_cast<std::size_t>(i)].drive_position) << i;
    EXPECT_EQ(eng.state(i).drive_velocity, before[static_cast<std::size_t>(i)].drive_velocity) << i;
  }
  EXPECT_GT(eng.hold_current(2), current[2]);  // the weight grew
  for (int k = 0; k < 200; ++k)
    eng.advance(current, force, 1);
  EXPECT_LT(eng.state(2).drive_velocity, -0.01);  // the old current no longer holds it
}

}  // namespace
