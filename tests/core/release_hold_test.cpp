// ReleaseHold alone, on hand-built inputs (docs/safety.md#the-brake-on-a-carried-load): the
// current stored as the brake engages (clamped to what the payload range explains), the position
// hold with its integral from that current while the brake opens, the seed (the mean current
// while open) t_h after it is open, the fade into the controller's current, and what ends a hold
// early. Hand-computed periods: K_p 1000 A/m, K_d 10 A·s/m, K_i 5000 A/(m·s), t_h 1/16 s, the
// holding currents [5, 10] A, at dt = 1/64 s (the sums are exact).
#include "iad/core/release_hold.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "no_alloc.hpp"

using iad::Vec;

namespace {

constexpr double kDt = 1.0 / 64.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

iad::ReleaseHoldParams<1> params() {
  iad::ReleaseHoldParams<1> p;
  p.stiffness.setConstant(1000.0);
  p.damping.setConstant(10.0);
  p.integral.setConstant(5000.0);
  p.time = 1.0 / 16.0;
  p.current_lo.setConstant(5.0);
  p.current_hi.setConstant(10.0);
  p.current_max.setConstant(30.0);
  return p;
}

iad::AxisMask one() {
  iad::AxisMask m;
  m.set(0);
  return m;
}

struct Rig {
  iad::ReleaseHold<1> hold;
  iad::ReleaseHold<1>::Input in;
  Rig() : hold(*iad::ReleaseHold<1>::create(params(), one())) {
    in.measured = one();
    in.dt = kDt;
  }
  iad::ReleaseHold<1>::Output step() {
    auto out = hold.step(in);
    in.engaged = in.released = iad::AxisMask{};  // edges last one period
    return out;
  }
};

}  // namespace

TEST(ReleaseHold, TheBrakeStoresTheCurrentThatHeldTheAxisWithinThePayloadRange) {
  Rig r;
  // before any brake engaged (power-up): the model's gravity, clamped to [I_lo, I_hi]
  EXPECT_EQ(r.hold.start_current(0, 7.0), 7.0);
  EXPECT_EQ(r.hold.start_current(0, 2.0), 5.0);
  // the brake engages on a powered axis: its last current
  r.in.braked = r.in.engaged = one();
  r.in.powered = one();
  r.in.last_current[0] = 8.0;
  r.in.safe_current[0] = 6.0;
  (void)r.step();
  EXPECT_EQ(r.hold.start_current(0, 6.0), 8.0);
  // a saturated current (an axis that fell) is no holding current: I_hi
  r.in.engaged = one();
  r.in.last_current[0] = 30.0;
  (void)r.step();
  EXPECT_EQ(r.hold.start_current(0, 6.0), 10.0);
  // an unpowered axis (STO, unmeasured): the model's gravity
  r.in.engaged = one();
  r.in.powered = iad::AxisMask{};
  (void)r.step();
  EXPECT_EQ(r.hold.start_current(0, 6.0), 6.0);
  EXPECT_FALSE(r.hold.active().any());  // braked: no hold
}

TEST(ReleaseHold, HoldsWhereTheBrakeOpenedSeedsTheMeanCurrentThenFades) {
  Rig r;
  r.in.released = one();  // the command falls at x = 0 with u = 8 A (the ramp's end)
  r.in.current[0] = 8.0;
  auto out = r.step();
  ASSERT_TRUE(out.active.test(0));
  EXPECT_EQ(out.current[0], 8.0);  // e = 0: I = 8
  // the brake opens under a load the model lacks: 1 mm down at -0.064 m/s
  r.in.position[0] = -0.001;
  r.in.velocity[0] = -0.064;
  out = r.step();
  // I = 8 + 5000 / 64 * 0.001 = 8.078125; u = I + 1000 * 0.001 + 10 * 0.064
  EXPECT_DOUBLE_EQ(out.current[0], 8.078125 + 1.0 + 0.64);
  r.in.velocity[0] = 0.0;
  out = r.step();
  EXPECT_DOUBLE_EQ(out.current[0], 8.15625 + 1.0);
  // open (BrakeControl's released) for t_h = 4 periods: u = 9.234375, 9.3125, 9.390625,
  // 9.46875; the seed is their mean in the 4th
  r.in.open = one();
  for (int k = 0; k < 4; ++k) {
    out = r.step();
    EXPECT_DOUBLE_EQ(out.current[0], 9.234375 + 0.078125 * k) << k;
    EXPECT_EQ(std::isfinite(out.seed[0]), k == 3) << k;
  }
  EXPECT_DOUBLE_EQ(out.seed[0], (9.234375 + 9.3125 + 9.390625 + 9.46875) / 4.0);
  // then the fade into the controller's current over t_h: w = 3/4, 1/2, 1/4, 0
  r.in.current[0] = 9.0;
  for (int k = 1; k <= 4; ++k) {
    out = r.step();
    const double hold = 9.46875 + 0.078125 * k;
    const double w = 1.0 - 0.25 * k;
    EXPECT_FALSE(std::isfinite(out.seed[0])) << "the seed comes once";
    EXPECT_EQ(out.active.test(0), k < 4) << k;
    if (k < 4) {
      EXPECT_DOUBLE_EQ(out.current[0], w * hold + (1.0 - w) * 9.0) << k;
    }
  }
  EXPECT_FALSE(r.hold.active().any());
  // the stored current is used once: the next release starts from the model's gravity again
  EXPECT_EQ(r.hold.start_current(0, 6.0), 6.0);
}

TEST(ReleaseHold, ABrakeCommandedAgainOrAnAxisNotMeasuredEndsTheHold) {
  Rig r;
  r.in.released = one();
  r.in.current[0] = 8.0;
  ASSERT_TRUE(r.step().active.test(0));
  r.in.braked = r.in.engaged = r.in.powered = one();  // a stop brakes it again
  r.in.last_current[0] = 9.0;                         // the hold's current held it
  EXPECT_FALSE(r.step().active.any());
  EXPECT_EQ(r.hold.start_current(0, 6.0), 9.0);
  r.in.braked = iad::AxisMask{};
  r.in.released = one();
  ASSERT_TRUE(r.step().active.test(0));
  r.in.measured = iad::AxisMask{};
  EXPECT_FALSE(r.step().active.any());
  r.in.measured = one();
  r.in.released = one();
  r.in.velocity[0] = kNan;  // no velocity: no hold (the power ramp waits for one)
  const auto out = r.step();
  EXPECT_FALSE(out.active.any());
  EXPECT_FALSE(std::isfinite(out.seed[0]));
}

TEST(ReleaseHold, OnlyAnAxisWithABrakeAndAGainIsHeld) {
  auto p = params();
  auto h = iad::ReleaseHold<1>::create(p, iad::AxisMask{});
  ASSERT_TRUE(h);
  EXPECT_FALSE(h->axes().any());
  p.stiffness.setZero();
  p.damping.setZero();
  p.integral.setZero();
  h = iad::ReleaseHold<1>::create(p, one());
  ASSERT_TRUE(h);
  EXPECT_FALSE(h->axes().any());
}

TEST(ReleaseHold, RefusesBadParams) {
  auto p = params();
  p.damping.setConstant(-1.0);
  EXPECT_FALSE(iad::ReleaseHold<1>::create(p, one()));
  p = params();
  p.time = 11.0;
  EXPECT_FALSE(iad::ReleaseHold<1>::create(p, one()));
  p = params();
  p.current_hi.setConstant(4.0);  // below I_lo
  EXPECT_FALSE(iad::ReleaseHold<1>::create(p, one()));
  p = params();
  p.current_lo.setConstant(kNan);
  EXPECT_FALSE(iad::ReleaseHold<1>::create(p, one()));
}

TEST(ReleaseHold, StepDoesNotAllocate) {
  Rig r;
  r.in.released = one();
  r.in.open = one();
  (void)r.step();
  iad::test::AllocationCounter c;
  for (int k = 0; k < 100; ++k) {
    r.in.position[0] = -1e-4 * k;
    (void)r.step();
  }
  EXPECT_EQ(c.count(), 0u);
}
