#include "iad/core/command_limits.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace iad {
namespace {

TEST(CommandLimits, ClampsToCurrentMax) {
  DriveParams<2> p;
  p.current_max << 30.0, 10.0;
  auto cl = *CommandLimits<2>::create(p, 0.002);
  const auto out = cl.step(Vec<2>(45.0, -4.0));
  EXPECT_EQ(out.current, Vec<2>(30.0, -4.0));
  EXPECT_TRUE(out.flags.limited.test(0));
  EXPECT_FALSE(out.flags.limited.test(1));
}

TEST(CommandLimits, RateLimitsChanges) {
  DriveParams<1> p;
  p.current_rate_max << 1000.0;  // 2 A per period
  auto cl = *CommandLimits<1>::create(p, 0.002);
  EXPECT_DOUBLE_EQ(cl.step(Vec<1>::Constant(10.0)).current[0], 2.0);
  EXPECT_DOUBLE_EQ(cl.step(Vec<1>::Constant(10.0)).current[0], 4.0);
  EXPECT_DOUBLE_EQ(cl.step(Vec<1>::Constant(3.5)).current[0], 3.5);
  EXPECT_DOUBLE_EQ(cl.step(Vec<1>::Constant(-10.0)).current[0], 1.5);
}

TEST(CommandLimits, NonFiniteCommandRampsToZero) {
  DriveParams<1> p;
  p.current_rate_max << 1000.0;
  auto cl = *CommandLimits<1>::create(p, 0.002);
  cl.reset(Vec<1>::Constant(5.0));
  const auto out = cl.step(Vec<1>::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_DOUBLE_EQ(out.current[0], 3.0);
  EXPECT_EQ(out.flags.status(), Status::InvalidInput);
}

TEST(CommandLimits, RejectsNonPositiveCurrentMax) {
  DriveParams<1> p;
  p.current_max << 0.0;
  EXPECT_FALSE(CommandLimits<1>::create(p, 0.002));
}

}  // namespace
}  // namespace iad
