#include "iad/core/velocity_saturation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace iad {
namespace {

struct Vector {
  double v, cubic, cubic_slope, quintic, quintic_slope;
};

// docs/control_law.md#velocity-saturation test vectors, v_sat = 0.7, δ = 0.23
constexpr Vector kVectors[] = {
    {0.6, 0.592706163, 0.771464798, 0.597472169, 0.885511694},
    {0.7, 0.653767671, 0.460894757, 0.666346468, 0.475897981},
    {0.8, 0.687110993, 0.217101089, 0.695065998, 0.130048111},
    {0.93, 0.7, 0.0, 0.7, 0.0},
    {1.5, 0.7, 0.0, 0.7, 0.0},
    {-0.8, -0.687110993, 0.217101089, -0.695065998, 0.130048111},
};

TEST(VelocitySaturation, MatchesAlgorithmsTestVectors) {
  for (const auto& t : kVectors) {
    const auto c = shape_velocity(SaturationShape::Cubic, t.v, 0.7, 0.23);
    const auto q = shape_velocity(SaturationShape::Quintic, t.v, 0.7, 0.23);
    EXPECT_NEAR(c.value, t.cubic, 1e-9) << t.v;
    EXPECT_NEAR(c.slope, t.cubic_slope, 1e-9) << t.v;
    EXPECT_NEAR(q.value, t.quintic, 1e-9) << t.v;
    EXPECT_NEAR(q.slope, t.quintic_slope, 1e-9) << t.v;
  }
}

TEST(VelocitySaturation, MatchesExpandedPowerSeries) {
  // docs/control_law.md#velocity-saturation: σ(v) = -0.72969247 + 4.0371889 v - 3.72308236 v²
  // + 1.11293957 v³ on (v_1, v_2)
  for (double v = 0.54; v < 0.93; v += 0.01) {
    const double ref = -0.72969247 + v * (4.0371889 + v * (-3.72308236 + v * 1.11293957));
    EXPECT_NEAR(shape_velocity(SaturationShape::Cubic, v, 0.7, 0.23).value, ref, 2e-7) << v;
  }
}

TEST(VelocitySaturation, SaturationLevelAtVsat) {
  // docs/control_law.md#velocity-saturation: σ(v_sat) = v_sat - 0.2010 δ (cubic), v_sat - 0.1463 δ
  // (quintic)
  EXPECT_NEAR(shape_velocity(SaturationShape::Cubic, 0.7, 0.7, 0.23).value, 0.7 - 0.2010 * 0.23,
              1e-4 * 0.23);
  EXPECT_NEAR(shape_velocity(SaturationShape::Quintic, 0.7, 0.7, 0.23).value, 0.7 - 0.1463 * 0.23,
              1e-4 * 0.23);
}

// numerical derivative of σ
double slope_fd(SaturationShape s, double v, double vs, double d, double h = 1e-6) {
  return (shape_velocity(s, v + h, vs, d).value - shape_velocity(s, v - h, vs, d).value) / (2 * h);
}

TEST(VelocitySaturation, GridPropertiesForManyParameters) {
  // monotone, |σ| <= v_sat, σ(v) <= v for v >= 0, odd, C¹ (both orders) and C² (quintic)
  for (double vs : {0.1, 0.7, 2.0}) {
    for (int j = 1; j <= 25; ++j) {
      const double d = std::numbers::sqrt2 * vs * j / 25.0;
      for (auto shape : {SaturationShape::Cubic, SaturationShape::Quintic}) {
        double prev = -std::numeric_limits<double>::infinity();
        const int n = 4000;
        for (int k = -n; k <= n; ++k) {
          const double v = 2.0 * (vs + d) * k / n;
          const auto s = shape_velocity(shape, v, vs, d);
          ASSERT_GE(s.value, prev - 1e-15) << "monotone";
          ASSERT_LE(std::fabs(s.value), vs + 1e-15);
          if (v >= 0) {
            ASSERT_LE(s.value, v + 1e-15);
          }
          ASSERT_NEAR(shape_velocity(shape, -v, vs, d).value, -s.value, 1e-15);
          ASSERT_GE(s.slope, -1e-12);
          ASSERT_LE(s.slope, 1.0 + 1e-12);
          prev = s.value;
        }
        // slope and curvature continuous at the junctions v_1 and v_2
        const double v1 = vs - d / std::numbers::sqrt2, v2 = vs + d;
        const double e = 1e-9 * (vs + d);
        for (double vj : {v1, v2}) {
          const auto lo = shape_velocity(shape, vj - e, vs, d);
          const auto hi = shape_velocity(shape, vj + e, vs, d);
          EXPECT_NEAR(lo.slope, hi.slope, 1e-6) << "C1 at " << vj;
          EXPECT_NEAR(lo.value, hi.value, 1e-8);
        }
        // analytic slope equals the numerical derivative inside the transition
        for (double u = 0.05; u < 1.0; u += 0.1) {
          const double v = v1 + u * (v2 - v1);
          EXPECT_NEAR(shape_velocity(shape, v, vs, d).slope, slope_fd(shape, v, vs, d), 1e-6);
        }
        if (shape == SaturationShape::Quintic) {
          const double h = 1e-4 * d;
          for (double vj : {v1, v2}) {
            // one-sided second derivatives on either side of the junction agree (both 0)
            const double left = (slope_fd(shape, vj - h, vs, d, h / 4) -
                                 slope_fd(shape, vj - 2 * h, vs, d, h / 4)) /
                                h;
            const double right = (slope_fd(shape, vj + 2 * h, vs, d, h / 4) -
                                  slope_fd(shape, vj + h, vs, d, h / 4)) /
                                 h;
            EXPECT_NEAR(left, right, 5e-3 / d) << "C2 at " << vj;
          }
        } else {
          // the cubic is only C¹: its curvature jumps at v_1 by -0.8873/δ
          const double h = 1e-4 * d;
          const double right = (slope_fd(SaturationShape::Cubic, v1 + 2 * h, vs, d, h / 4) -
                                slope_fd(SaturationShape::Cubic, v1 + h, vs, d, h / 4)) /
                               h;
          EXPECT_NEAR(right * d, -0.8873016, 2e-3);
        }
      }
    }
  }
}

TEST(VelocitySaturation, ZeroDeltaIsHardClamp) {
  for (double v : {-2.0, -0.7, -0.3, 0.0, 0.69, 0.71, 5.0}) {
    EXPECT_EQ(shape_velocity(SaturationShape::Cubic, v, 0.7, 0.0).value, clamp(v, -0.7, 0.7));
    EXPECT_EQ(shape_velocity(SaturationShape::Quintic, v, 0.7, 0.0).value, clamp(v, -0.7, 0.7));
    EXPECT_EQ(shape_velocity(SaturationShape::Clamp, v, 0.7, 0.23).value, clamp(v, -0.7, 0.7));
    EXPECT_EQ(shape_velocity(SaturationShape::None, v, 0.7, 0.23).value, v);
  }
}

TEST(VelocitySaturation, StageAppliesPerAxisAndReportsLimit) {
  VelocitySaturationParams<2> p;
  p.limit << 0.7, 1.0;
  p.delta << 0.23, 0.0;
  auto sat = *VelocitySaturation<2>::create(p);
  Vec<2> v;
  v << 0.8, 0.5;
  const auto out = sat.apply(v);
  EXPECT_NEAR(out.velocity[0], 0.687110993, 1e-9);
  EXPECT_EQ(out.velocity[1], 0.5);
  EXPECT_TRUE(out.flags.limited.test(0));
  EXPECT_FALSE(out.flags.limited.test(1));
  EXPECT_EQ(out.flags.status(), Status::Saturated);
  EXPECT_NEAR(sat.windup_bound()[0], 0.93, 1e-15);
  EXPECT_EQ(sat.windup_bound()[1], 1.0);
}

TEST(VelocitySaturation, NonFiniteInputGivesZeroAndInvalid) {
  auto sat = *VelocitySaturation<1>::create({});
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Vec<1> v;
    v << bad;
    const auto out = sat.apply(v);
    EXPECT_EQ(out.velocity[0], 0.0);
    EXPECT_EQ(out.flags.status(), Status::InvalidInput);
  }
}

TEST(VelocitySaturation, RejectsDeltaAboveSqrt2Vsat) {
  VelocitySaturationParams<1> p;
  p.limit << 0.7;
  p.delta << 1.0;
  const auto s = VelocitySaturation<1>::create(p);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("delta[0]"), std::string::npos);
  p.delta << std::numbers::sqrt2 * 0.7;
  EXPECT_TRUE(VelocitySaturation<1>::create(p));
  p.limit << 0.0;
  EXPECT_FALSE(VelocitySaturation<1>::create(p));
}

}  // namespace
}  // namespace iad
