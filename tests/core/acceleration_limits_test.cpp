#include "iad/core/acceleration_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace iad {
namespace {

AccelerationLimits<1> make(AccelerationLimitMode mode) {
  AccelerationLimitsParams<1> p;
  p.mode = mode;
  p.accel << 2.0;
  p.decel << 3.0;
  p.gamma << 25.0;
  return *AccelerationLimits<1>::create(p);
}

TEST(AccelerationLimits, MatchesAlgorithmsTestVectors) {
  // docs/control_law.md#acceleration-limits (a⁺ = 2, a⁻ = 3, γ = 25)
  const struct {
    double v, lo, hi;
  } cases[] = {{0.0, -2.5, 2.5}, {0.02, -2.696735, 2.303265},  {0.1, -2.958958, 2.041042},
               {1.0, -3.0, 2.0}, {-0.05, -2.143252, 2.856748}, {-1.0, -2.0, 3.0}};
  const auto lim = make(AccelerationLimitMode::Smooth);
  for (const auto& c : cases) {
    const auto i = lim.interval(Vec<1>::Constant(c.v));
    EXPECT_NEAR(i.lo[0], c.lo, 1e-6) << c.v;
    EXPECT_NEAR(i.hi[0], c.hi, 1e-6) << c.v;
  }
}

TEST(AccelerationLimits, IntervalEqualsPaperEq17Reading) {
  // (C16)-(C17): a_m = ā sign(a) - ((a⁻ - a⁺)/2) sign(v)(1 - e^{-γ|v|}); the interval form agrees
  const auto lim = make(AccelerationLimitMode::Smooth);
  for (double v = -1.5; v <= 1.5; v += 0.01) {
    const auto i = lim.interval(Vec<1>::Constant(v));
    for (double a : {-10.0, -0.1, 0.1, 10.0}) {
      const double am = 2.5 * sign(a) - 0.5 * sign(v) * (1.0 - std::exp(-25.0 * std::fabs(v)));
      const double eq17 = std::fabs(a) <= std::fabs(am) ? a : am;
      EXPECT_NEAR(clamp(a, i.lo[0], i.hi[0]), eq17, 1e-12) << v << " " << a;
    }
  }
}

TEST(AccelerationLimits, BasicSwitchesOnVelocitySign) {
  const auto lim = make(AccelerationLimitMode::Basic);
  auto i = lim.interval(Vec<1>::Constant(0.3));
  EXPECT_EQ(i.hi[0], 2.0);
  EXPECT_EQ(i.lo[0], -3.0);
  i = lim.interval(Vec<1>::Constant(-0.3));
  EXPECT_EQ(i.hi[0], 3.0);
  EXPECT_EQ(i.lo[0], -2.0);
  i = lim.interval(Vec<1>::Constant(0.0));
  EXPECT_EQ(i.hi[0], 2.0);
  EXPECT_EQ(i.lo[0], -2.0);
}

TEST(AccelerationLimits, StrictNeverExceedsAccelWhenSpeedingUp) {
  const auto lim = make(AccelerationLimitMode::Strict);
  for (double v = -1.0; v <= 1.0; v += 0.001) {
    const auto i = lim.interval(Vec<1>::Constant(v));
    if (v >= 0) {
      EXPECT_LE(i.hi[0], 2.0 + 1e-15);
    }
    if (v <= 0) {
      EXPECT_GE(i.lo[0], -2.0 - 1e-15);
    }
    EXPECT_GE(i.hi[0], 2.0 - 1e-15);
    EXPECT_LE(i.hi[0], 3.0 + 1e-15);
  }
  EXPECT_NEAR(lim.interval(Vec<1>::Constant(-1.0)).hi[0], 3.0, 1e-9);
}

TEST(AccelerationLimits, SmoothIntervalIsContinuousAcrossZero) {
  const auto lim = make(AccelerationLimitMode::Smooth);
  const double h = 1e-9;
  const auto a = lim.interval(Vec<1>::Constant(-h));
  const auto b = lim.interval(Vec<1>::Constant(h));
  EXPECT_NEAR(a.hi[0], b.hi[0], 1e-7);
  EXPECT_NEAR(a.lo[0], b.lo[0], 1e-7);
}

TEST(AccelerationLimits, OffIsUnbounded) {
  const auto lim = make(AccelerationLimitMode::Off);
  const auto i = lim.interval(Vec<1>::Constant(0.5));
  EXPECT_EQ(i.hi[0], std::numeric_limits<double>::infinity());
  EXPECT_EQ(i.lo[0], -std::numeric_limits<double>::infinity());
}

TEST(AccelerationLimits, NonFiniteVelocityGivesTightestInterval) {
  const auto lim = make(AccelerationLimitMode::Smooth);
  const auto i = lim.interval(Vec<1>::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(i.flags.status(), Status::InvalidInput);
  EXPECT_EQ(i.hi[0], 2.0);
  EXPECT_EQ(i.lo[0], -2.0);
}

TEST(AccelerationLimits, RejectsNonPositiveLimits) {
  AccelerationLimitsParams<1> p;
  p.decel << 0.0;
  const auto a = AccelerationLimits<1>::create(p);
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("decel[0]"), std::string::npos);
  p.mode = AccelerationLimitMode::Off;
  EXPECT_TRUE(AccelerationLimits<1>::create(p));
}

}  // namespace
}  // namespace iad
