#include "iad/core/force_conditioning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace iad {
namespace {

constexpr double kT = 0.002;

TEST(ForceConditioning, OffByDefaultPassesForceThrough) {
  auto fc = *ForceConditioning<4>::create({}, kT);
  const Vec<4> f(1.5, -2.0, 0.3, 40.0);
  const auto out = fc.step(f, Vec<4>::Zero());
  EXPECT_EQ(out.force, f);
  EXPECT_EQ(out.flags.status(), Status::Ok);
}

TEST(ForceConditioning, ContinuousDeadband) {
  ForceConditioningParams<1> p;
  p.deadband << 1.0;
  auto fc = *ForceConditioning<1>::create(p, kT);
  const struct {
    double in, out;
  } cases[] = {{0.5, 0.0}, {-0.99, 0.0}, {1.0, 0.0}, {3.0, 2.0}, {-2.5, -1.5}};
  for (const auto& c : cases) {
    EXPECT_DOUBLE_EQ(fc.step(Vec<1>::Constant(c.in), Vec<1>::Zero()).force[0], c.out) << c.in;
  }
}

TEST(ForceConditioning, RotatesSensorFrameByYaw) {
  ForceConditioningParams<4> p;
  p.yaw_axis = 3;
  auto fc = *ForceConditioning<4>::create(p, kT);
  Vec<4> q = Vec<4>::Zero();
  q[3] = std::numbers::pi / 2;
  const auto out = fc.step(Vec<4>(10.0, 0.0, 0.0, 1.0), q);
  EXPECT_NEAR(out.force[0], 0.0, 1e-14);
  EXPECT_NEAR(out.force[1], 10.0, 1e-14);
  EXPECT_EQ(out.force[3], 1.0);
}

TEST(ForceConditioning, LowpassAttenuatesNoiseAndKeepsDc) {
  ForceConditioningParams<1> p;
  p.lowpass_hz << 20.0;
  auto fc = *ForceConditioning<1>::create(p, kT);
  double last = 0;
  for (int k = 0; k < 2000; ++k) {
    const double alt = (k % 2 == 0) ? 5.0 : -5.0;  // Nyquist noise
    last = fc.step(Vec<1>::Constant(10.0 + alt), Vec<1>::Zero()).force[0];
  }
  EXPECT_NEAR(last, 10.0, 1e-6);
}

TEST(ForceConditioning, NonFiniteForceGivesZeroAndInvalid) {
  ForceConditioningParams<2> p;
  p.lowpass_hz << 20.0, 20.0;
  auto fc = *ForceConditioning<2>::create(p, kT);
  for (int k = 0; k < 100; ++k)
    (void)fc.step(Vec<2>(10.0, 10.0), Vec<2>::Zero());
  const auto out = fc.step(Vec<2>(std::numeric_limits<double>::quiet_NaN(), 10.0), Vec<2>::Zero());
  EXPECT_EQ(out.force[0], 0.0);
  EXPECT_TRUE(out.flags.invalid.test(0));
  EXPECT_FALSE(out.flags.invalid.test(1));
  EXPECT_NEAR(out.force[1], 10.0, 1e-6);
  // the filter restarts from rest: no NaN afterwards
  const auto next = fc.step(Vec<2>(10.0, 10.0), Vec<2>::Zero());
  EXPECT_TRUE(std::isfinite(next.force[0]));
  EXPECT_LT(next.force[0], 1.0);
}

TEST(ForceConditioning, NonFiniteYawInvalidatesHorizontalAxes) {
  ForceConditioningParams<4> p;
  p.yaw_axis = 3;
  auto fc = *ForceConditioning<4>::create(p, kT);
  Vec<4> q = Vec<4>::Zero();
  q[3] = std::numeric_limits<double>::infinity();
  const auto out = fc.step(Vec<4>(10.0, 5.0, 1.0, 1.0), q);
  EXPECT_EQ(out.force[0], 0.0);
  EXPECT_EQ(out.force[1], 0.0);
  EXPECT_EQ(out.force[2], 1.0);
  EXPECT_TRUE(out.flags.invalid.test(0));
}

TEST(ForceConditioning, RejectsBadParams) {
  ForceConditioningParams<4> p;
  p.deadband[2] = -1.0;
  p.lowpass_hz[1] = 300.0;
  p.yaw_axis = 1;
  const auto fc = ForceConditioning<4>::create(p, kT);
  ASSERT_FALSE(fc);
  const auto& m = fc.error().message;
  EXPECT_NE(m.find("deadband[2]"), std::string::npos) << m;
  EXPECT_NE(m.find("lowpass_hz[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("yaw_axis"), std::string::npos) << m;
}

}  // namespace
}  // namespace iad
