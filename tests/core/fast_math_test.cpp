#include "iad/core/fast_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

TEST(FastMath, ExpNegMatchesStdExp) {
  double worst = 0.0;
  for (double z = 0.0; z <= 700.0; z += z < 2.0 ? 1e-4 : 0.01) {
    const double ref = std::exp(-z);
    worst = std::max(worst, std::fabs(iad::exp_neg(z) - ref) / ref);
  }
  EXPECT_LT(worst, 4e-16);
  EXPECT_EQ(iad::exp_neg(0.0), 1.0);
  EXPECT_EQ(iad::exp_neg(800.0), 0.0);
  EXPECT_EQ(iad::exp_neg(std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_TRUE(std::isnan(iad::exp_neg(std::nan(""))));
}

TEST(FastMath, OneMinusExpNegMatchesExpm1IncludingNearZero) {
  double worst = 0.0;
  for (double z = 1e-12; z <= 100.0; z *= 1.001) {
    const double ref = -std::expm1(-z);
    worst = std::max(worst, std::fabs(iad::one_minus_exp_neg(z) - ref) / ref);
  }
  EXPECT_LT(worst, 4e-16);
  EXPECT_EQ(iad::one_minus_exp_neg(0.0), 0.0);
  EXPECT_EQ(iad::one_minus_exp_neg(1000.0), 1.0);
}
