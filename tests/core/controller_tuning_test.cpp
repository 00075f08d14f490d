// Controller::adopt_tuning: the live settings of `iadctl serve` (controller type, admittance
// mass and damping, virtual limits on or off) taken over from a tuned twin while the state
// goes on, on an ideal device (the position is x_ref, the velocity v_d), against the
// admittance's closed form v = F / c at steady state.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "iad/core/controller.hpp"
#include "no_alloc.hpp"

using iad::Vec;

namespace {

iad::ControllerParams<4> params() {
  iad::ControllerParams<4> p = iad::test::paper_params();
  p.input.position_min = Vec<4>(-0.2, -0.2, -0.2, -1.3);
  p.input.position_max = Vec<4>(3.5, 2.35, 0.72, 1.3);
  p.input.force_max.setConstant(500.0);
  p.input.acceleration_max.setZero();  // off: 500 N·m on theta is not the device's
  p.force.deadband.setZero();
  p.force.lowpass_hz.setZero();
  p.virtual_limits = {};
  p.safety = {};
  p.safety.enabled = false;
  p.safety.speed_limit = 1.1 * p.saturation.limit;
  return p;
}

using iad::test::make_controller;

/// The controller on an ideal device: each step() the frame takes the last command's x_ref and
/// v_d.
struct Ideal : iad::test::IdealRig<4> {
  explicit Ideal(const iad::ControllerParams<4>& p) : IdealRig(p, Vec<4>(1.0, 1.0, 0.2, 0.0)) {}
};

}  // namespace

// 20 N against c = 60 N·s/m: 1/3 m/s; the damping doubled live: v_s goes on from 1/3 m/s
// (no jump at the switch) and settles at F / 2c = 1/6 m/s
TEST(ControllerTuning, AdmittanceDampingChangesLiveAndTheVelocityGoesOn) {
  const auto p = params();
  Ideal d(p);
  const Vec<4> push(20.0, 0.0, 0.0, 0.0);
  const auto before = d.run(push, 4.0);
  EXPECT_NEAR(before.velocity_desired[0], 20.0 / 60.0, 1e-3);
  auto q = p;
  q.admittance.damping[0] = 120.0;
  auto tuned = make_controller(q);
  d.c.adopt_tuning(tuned, d.frame().position);
  EXPECT_EQ(d.c.params().admittance.damping[0], 120.0);
  EXPECT_EQ(tuned.params().admittance.damping[0], 60.0) << "the twin holds the old settings";
  const double vs0 = d.c.admittance_velocity()[0];
  d.step(push);
  // one period of the new damping from v_s (the closed form of eq. 2 over T):
  // v1 = v0 a + F / c (1 - a), a = exp(-c T / m)
  const double a = std::exp(-120.0 * p.period / 36.0);
  EXPECT_NEAR(d.c.admittance_velocity()[0], vs0 * a + 20.0 / 120.0 * (1.0 - a), 1e-9);
  const auto after = d.run(push, 4.0);
  EXPECT_NEAR(after.velocity_desired[0], 20.0 / 120.0, 1e-3);
}

// the mass sets the time constant m / c: after one time constant of the new mass, 63 % of the
// way from rest to F / c
TEST(ControllerTuning, AdmittanceMassChangesTheTimeConstant) {
  auto p = params();
  auto q = p;
  q.admittance.mass[1] = 12.0;  // m / c = 0.2 s
  Ideal d(p);
  auto tuned = make_controller(q);
  d.run(Vec<4>::Zero(), 0.1);
  d.c.adopt_tuning(tuned, d.frame().position);
  const auto out = d.run(Vec<4>(0.0, 30.0, 0.0, 0.0), 0.2);
  EXPECT_NEAR(out.velocity_desired[1], 0.5 * (1.0 - std::exp(-1.0)), 0.01);
}

// the velocity controller is swapped only when the type changes, and the swap allocates
// nothing: it runs on the loop thread
TEST(ControllerTuning, TheTypeChangesWithoutAnAllocationAndTheCommandStaysFinite) {
  auto p = params();
  p.type = iad::ControllerType::Pid;
  auto q = p;
  q.type = iad::ControllerType::ComputedTorque;
  Ideal d(p);
  d.run(Vec<4>(20.0, 0.0, 0.0, 0.0), 1.0);
  auto tuned = make_controller(q);
  {
    iad::test::AllocationCounter count;
    d.c.adopt_tuning(tuned, d.frame().position);
    EXPECT_EQ(count.count(), 0u);
  }
  EXPECT_EQ(d.c.params().type, iad::ControllerType::ComputedTorque);
  EXPECT_EQ(tuned.params().type, iad::ControllerType::Pid);
  const auto out = d.run(Vec<4>(20.0, 0.0, 0.0, 0.0), 1.0);
  EXPECT_TRUE(out.current.allFinite());
  EXPECT_NEAR(out.velocity_desired[0], 20.0 / 60.0, 2e-2);
}

// the virtual limits turned on while moving toward +x: the device (ideal: it goes where it is
// told) stops before the bound; off again, it passes it
TEST(ControllerTuning, VirtualLimitsTurnedOnStopTheDeviceBeforeTheBound) {
  const auto p = params();
  auto q = p;
  q.virtual_limits = iad::paper_controller_params().virtual_limits;
  q.virtual_limits.enabled = true;
  q.virtual_limits.upper[0] = 2.0;
  Ideal d(p);
  const Vec<4> push(40.0, 0.0, 0.0, 0.0);
  d.run(push, 1.0);
  auto on = make_controller(q);
  d.c.adopt_tuning(on, d.frame().position);
  double x_max = 0.0;
  for (int n = 0; n < 3000; ++n)
    x_max = std::max(x_max, d.step(push).position_reference[0]);
  EXPECT_LE(x_max, 2.0) << "the wall holds";
  EXPECT_GT(x_max, 1.8) << "it got close";
  d.c.adopt_tuning(on, d.frame().position);  // the twin holds the settings without limits
  EXPECT_FALSE(d.c.params().virtual_limits.enabled);
  EXPECT_GT(d.run(push, 2.0).position_reference[0], 2.2);
}
