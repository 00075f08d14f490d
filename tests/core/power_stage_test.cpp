// PowerStage alone, on hand-built inputs: STO, the command of an unmeasured axis going to its
// safe state, the current ramp of an axis coming back to power, the brakes that follow, and the
// release hold of a braked axis, and the drive's quick stop of an axis unmeasured too long, with
// its hand-back (hand-computed periods: Δ_safe 0.5 A, Δ_up 2 A, t_b 1/8 s, t_qs 3/64 s at
// dt = 1/64 s; the hold: ReleaseHold, tests/core/release_hold_test.cpp).
#include "iad/core/power_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "no_alloc.hpp"

using iad::AxisMask;
using iad::AxisStop;
using iad::Vec;

namespace {

constexpr double kDt = 1.0 / 64.0;

struct Rig {
  iad::PowerStage<2> power;
  iad::PowerStage<2>::Input in;
  Rig() : power(make()) {
    in.measured.bits = 0b11;
    in.dt = kDt;
  }
  static iad::PowerStage<2> make() {
    iad::PowerStageParams<2> p;
    p.safe_step.setConstant(0.5);
    p.resume_step.setConstant(2.0);
    p.brake.set(1);
    p.brake_engage_time = 0.125;
    p.quick_stop_time.setConstant(3.0 * kDt);
    p.standstill_velocity.setConstant(0.005);
    auto s = iad::PowerStage<2>::create(p);
    EXPECT_TRUE(s) << s.error().message;
    return *s;
  }
  // one period: what was sent becomes the last current
  iad::PowerStage<2>::Output step() {
    const auto out = power.step(in);
    in.last_current = out.current;
    return out;
  }
};

}  // namespace

TEST(PowerStage, AnAxisComingBackToPowerRampsAtItsStepAndItsBrakeOpensOnlyOnceItHolds) {
  Rig r;
  r.power.power_up();
  r.in.current = Vec<2>(5.0, -5.0);
  // 0 -> 2 -> 4 A, then within one step of 5 A: the ramp is over and 5 A passes
  auto out = r.step();
  EXPECT_EQ(out.current, Vec<2>(2.0, -2.0));
  EXPECT_TRUE(out.brake.test(1));  // wanted while the current ramps
  out = r.step();
  EXPECT_EQ(out.current, Vec<2>(4.0, -4.0));
  EXPECT_EQ(r.power.ramping().bits, 0b11u);
  out = r.step();
  EXPECT_EQ(out.current, Vec<2>(5.0, -5.0));
  EXPECT_FALSE(r.power.ramping().any());
  // the brake is released now; it is open after t_b = 8 periods more
  for (int k = 1; k <= 9; ++k) {
    out = r.step();
    EXPECT_FALSE(out.brake.test(1)) << k;
    EXPECT_EQ(out.released.test(1), k == 8) << k;
    if (k == 8) break;
  }
  EXPECT_TRUE(r.power.released().test(0));  // no brake: always free
}

TEST(PowerStage, TheRampWaitsForAVelocityToFeedBack) {
  Rig r;
  r.power.power_up();
  r.in.current = Vec<2>(1.0, 1.0);
  r.in.velocity[0] = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(r.step().current[0], 1.0);
  EXPECT_TRUE(r.power.ramping().test(0));  // within a step, but no v̂ yet
  EXPECT_FALSE(r.power.ramping().test(1));
  r.in.velocity[0] = 0.0;
  (void)r.step();
  EXPECT_FALSE(r.power.ramping().test(0));
}

TEST(PowerStage, TorqueOffIsZeroAtOnceAndPowerComesBackThroughTheRamp) {
  Rig r;
  r.in.current = Vec<2>(7.0, 3.0);
  r.in.last_current = Vec<2>(7.0, 3.0);
  r.in.stop = {AxisStop::TorqueOff, AxisStop::TorqueOff};
  auto out = r.step();
  EXPECT_EQ(out.current, Vec<2>(0.0, 0.0));
  EXPECT_TRUE(out.brake.test(1));
  EXPECT_FALSE(out.brake.test(0));  // no brake to engage
  r.in.stop = {AxisStop::Normal, AxisStop::Holding};
  out = r.step();
  EXPECT_EQ(out.current, Vec<2>(2.0, 2.0));
  out = r.step();
  EXPECT_EQ(out.current, Vec<2>(4.0, 3.0));  // axis 1 within a step of 3 A
  out = r.step();
  EXPECT_EQ(out.current, Vec<2>(6.0, 3.0));
}

TEST(PowerStage, AnUnmeasuredAxisGoesToItsSafeCurrentAtTheSafeStep) {
  Rig r;
  r.in.current = Vec<2>(9.0, 9.0);  // what the controller would give: not used
  r.in.last_current = Vec<2>(3.0, -0.2);
  r.in.safe_current = Vec<2>(1.0, 0.0);
  r.in.measured.bits = 0;
  const double want0[] = {2.5, 2.0, 1.5, 1.0, 1.0};
  for (double w : want0) {
    const auto out = r.step();
    EXPECT_DOUBLE_EQ(out.current[0], w);
    EXPECT_DOUBLE_EQ(out.current[1], 0.0);  // within a step of its safe state
    EXPECT_TRUE(out.brake.test(1));
  }
  EXPECT_EQ(r.power.ramping().bits, 0b11u);  // measured again, it ramps back
}

TEST(PowerStage, SafeStopsBrakeIsCommandedAndAFrameNotMeasuredReleasesNothing) {
  Rig r;
  r.in.stop_brake.set(1);
  for (int k = 0; k < 9; ++k)
    EXPECT_TRUE(r.step().brake.test(1));
  EXPECT_TRUE(r.power.holds().test(1));
  r.in.stop_brake = AxisMask{};
  r.in.fresh = false;
  for (int k = 0; k < 20; ++k)
    EXPECT_TRUE(r.step().brake.test(1));
  r.in.fresh = true;
  EXPECT_FALSE(r.step().brake.test(1));
}

TEST(PowerStage, RefusesAResumeStepBelowTheSafeStep) {
  iad::PowerStageParams<1> p;
  p.safe_step.setConstant(1.0);
  p.resume_step.setConstant(0.5);
  EXPECT_FALSE(iad::PowerStage<1>::create(p));
  p.resume_step.setConstant(1.0);
  p.safe_step.setConstant(0.0);
  EXPECT_FALSE(iad::PowerStage<1>::create(p));
  p.safe_step.setConstant(0.5);
  p.brake_engage_time = 2.0;
  EXPECT_FALSE(iad::PowerStage<1>::create(p));
}

TEST(PowerStage, ABrakedAxisRampsToItsStoredCurrentAndIsHeldWhileItsBrakeOpens) {
  iad::PowerStageParams<2> p;
  p.safe_step.setConstant(0.5);
  p.resume_step.setConstant(2.0);
  p.brake.set(1);
  p.brake_engage_time = 0.125;
  p.hold.stiffness = Vec<2>(1000.0, 1000.0);
  p.hold.time = 0.125;
  p.hold.current_lo = Vec<2>(0.0, 5.0);
  p.hold.current_hi = Vec<2>(0.0, 10.0);
  auto s = iad::PowerStage<2>::create(p);
  ASSERT_TRUE(s) << s.error().message;
  iad::PowerStage<2>::Input in;
  in.measured.bits = 0b11;
  in.dt = kDt;
  in.current = Vec<2>(1.0, 6.5);  // the controller's: the model's gravity on axis 1
  in.safe_current = Vec<2>(0.0, 7.0);
  s->power_up();
  // axis 1 ramps to its hold's start, the model's gravity at power-up (7 A), not to u
  std::vector<double> u;
  iad::PowerStage<2>::Output out;
  for (int k = 0; k < 4; ++k) {
    out = s->step(in);
    in.last_current = out.current;
    u.push_back(out.current[1]);
  }
  EXPECT_EQ(u, (std::vector<double>{2.0, 4.0, 6.0, 7.0}));
  EXPECT_FALSE(out.brake.test(1));  // released at the ramp's end: the hold starts
  EXPECT_TRUE(s->unsettled().test(1));
  // the brake opens 8 periods later, t_h = 8 more to the seed, 8 of fade: held, then free
  in.position[1] = -0.001;  // 1 mm down: 1 A more from the stiffness
  int seeds = 0;
  for (int k = 1; k <= 24; ++k) {
    out = s->step(in);
    in.last_current = out.current;
    if (std::isfinite(out.seed[1])) {
      ++seeds;
      EXPECT_DOUBLE_EQ(out.seed[1], 8.0) << k;  // 7 A + 1000 A/m * 1 mm, while open
      EXPECT_EQ(s->seed()[1], out.seed[1]);
    }
    EXPECT_EQ(out.released.test(1), k >= 23) << k;
    if (k < 16) {
      EXPECT_DOUBLE_EQ(out.current[1], 8.0) << k;
    }
  }
  EXPECT_EQ(seeds, 1);
  EXPECT_DOUBLE_EQ(out.current[1], 6.5);  // faded into the controller's current
  EXPECT_FALSE(s->unsettled().test(1));
  EXPECT_EQ(out.current[0], 1.0);  // the axis without a brake was never held
}

// unmeasured for t_qs = 3 periods: the third period hands the axis to its drive's quick stop;
// the command goes to the safe state meanwhile (the drive does not follow it)
TEST(PowerStage, AnAxisUnmeasuredForTheQuickStopTimeIsHandedToItsDrive) {
  Rig r;
  r.in.last_current = Vec<2>(3.0, 0.0);
  r.in.measured.bits = 0b10;  // x unmeasured
  const double want[] = {2.5, 2.0, 1.5, 1.0};
  for (int k = 1; k <= 4; ++k) {
    const auto out = r.step();
    EXPECT_DOUBLE_EQ(out.current[0], want[k - 1]) << k;
    EXPECT_EQ(out.quick_stop.test(0), k >= 3) << k;
    EXPECT_FALSE(out.quick_stop.test(1)) << "measured";
  }
  EXPECT_TRUE(r.power.quick_stop().test(0));
}

// measured again, the command meets the drive's current at Δ_up per period; the axis is taken
// back only once the controller's stop is over (normal: the faults reset), the axis is at rest
// and the command is within Δ_up of the drive's current; then the power-up ramp goes on
TEST(PowerStage, TheAxisIsTakenBackAtRestFromTheDrivesOwnCurrent) {
  Rig r;
  r.in.last_current = Vec<2>(1.5, 0.0);
  r.in.measured.bits = 0b10;
  for (int k = 0; k < 3; ++k)
    (void)r.step();  // 1.0, 0.5, 0.0 A; the quick stop on from the third
  ASSERT_TRUE(r.power.quick_stop().test(0));
  ASSERT_DOUBLE_EQ(r.in.last_current[0], 0.0);
  r.in.measured.bits = 0b11;
  r.in.drive_current = Vec<2>(-5.0, 0.0);  // the drive holds a push
  r.in.current = Vec<2>(1.0, 0.0);         // what the controller computes
  r.in.velocity = Vec<2>(0.2, 0.0);        // still moving
  r.in.stop = {AxisStop::Holding, AxisStop::Normal};
  // 0 -> -2 -> -4 -> -5: toward the drive's current at Δ_up; moving: kept
  const double meet[] = {-2.0, -4.0, -5.0, -5.0};
  for (double w : meet) {
    const auto out = r.step();
    EXPECT_DOUBLE_EQ(out.current[0], w);
    EXPECT_TRUE(out.quick_stop.test(0));
    EXPECT_TRUE(out.brake.test(0) || !r.power.params().brake.test(0));
  }
  // at rest, but the controller's own stop still ramps, or holds: kept
  r.in.velocity = Vec<2>(0.005, 0.0);
  r.in.stop = {AxisStop::Ramping, AxisStop::Normal};
  EXPECT_TRUE(r.step().quick_stop.test(0));
  r.in.stop = {AxisStop::Holding, AxisStop::Normal};
  EXPECT_TRUE(r.step().quick_stop.test(0));
  // reset (normal), at rest, the command at the drive's current: taken back, the ramp from -5 A
  r.in.stop = {AxisStop::Normal, AxisStop::Normal};
  auto out = r.step();
  EXPECT_FALSE(out.quick_stop.test(0));
  EXPECT_DOUBLE_EQ(out.current[0], -3.0);
  out = r.step();
  EXPECT_DOUBLE_EQ(out.current[0], -1.0);
  out = r.step();
  EXPECT_DOUBLE_EQ(out.current[0], 1.0);  // within Δ_up of 1 A: the ramp is over
  EXPECT_FALSE(r.power.ramping().test(0));
  EXPECT_FALSE(r.power.quick_stop().test(0));
}

// a device that does not report its drives' current: nothing to meet, the axis is taken back
// as soon as it is measured; STO ends a quick stop at once; nothing is handed over before
// enable; a non-finite speed is never at rest
TEST(PowerStage, TheQuickStopEndsAtStoAndWithoutADriveCurrentAndWaitsForEnable) {
  Rig r;
  r.in.measured.bits = 0b10;
  r.in.enabled = false;
  for (int k = 0; k < 5; ++k)
    EXPECT_FALSE(r.step().quick_stop.test(0)) << "not enabled";
  r.in.enabled = true;
  EXPECT_TRUE(r.step().quick_stop.test(0)) << "unmeasured for 6 periods";
  r.in.measured.bits = 0b11;  // drive_current NaN: not reported
  EXPECT_FALSE(r.step().quick_stop.test(0));

  Rig s;
  s.in.measured.bits = 0b10;
  for (int k = 0; k < 3; ++k)
    (void)s.step();
  ASSERT_TRUE(s.power.quick_stop().test(0));
  s.in.stop = {AxisStop::TorqueOff, AxisStop::Normal};
  const auto out = s.step();
  EXPECT_FALSE(out.quick_stop.test(0));
  EXPECT_EQ(out.current[0], 0.0);
  s.in.stop = {AxisStop::Normal, AxisStop::Normal};
  for (int k = 0; k < 3; ++k)
    (void)s.step();
  ASSERT_TRUE(s.power.quick_stop().test(0));
  s.in.measured.bits = 0b11;
  s.in.drive_current = Vec<2>(0.0, 0.0);
  s.in.velocity[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(s.step().quick_stop.test(0)) << "no speed: not at rest";
  s.in.velocity[0] = 0.0;
  EXPECT_FALSE(s.step().quick_stop.test(0));

  iad::PowerStageParams<1> p;
  p.quick_stop_time.setConstant(-1.0);
  EXPECT_FALSE(iad::PowerStage<1>::create(p));
  p.quick_stop_time.setConstant(0.0);  // 0: never
  auto never = iad::PowerStage<1>::create(p);
  ASSERT_TRUE(never);
  iad::PowerStage<1>::Input in;
  in.dt = 1.0;
  for (int k = 0; k < 10; ++k)
    EXPECT_FALSE(never->step(in).quick_stop.test(0));
}

TEST(PowerStage, StepDoesNotAllocate) {
  Rig r;
  r.power.power_up();
  r.in.current = Vec<2>(5.0, 1.0);
  (void)r.step();
  iad::test::AllocationCounter c;
  for (int k = 0; k < 100; ++k) {
    r.in.measured.bits = (k / 10) % 2 == 0 ? 0b11 : 0b01;  // y in and out of a quick stop
    r.in.drive_current = Vec<2>(0.5, -0.5);
    (void)r.step();
  }
  EXPECT_EQ(c.count(), 0u);
}
