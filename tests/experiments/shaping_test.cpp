#include "iad/experiments/shaping.hpp"

#include <gtest/gtest.h>

#include <cmath>

TEST(Shaping, IdealDeviceFollowsTheReferenceAndJerkIsTheDifferenceOfAcceleration) {
  iad::ControllerParams<4> p;
  p.acceleration.mode = iad::AccelerationLimitMode::Off;
  p.saturation.shape = iad::SaturationShape::None;
  const auto s = iad::experiments::run_shaping(p, {0, 60.0, 0.0, 10.0});  // constant 0 N: sin(0)
  ASSERT_TRUE(s);
  EXPECT_EQ(s->velocity_max, 0.0);
  // a constant force: f = 60 sin(2π f0 t) with f0 = 0 is zero; use a sine instead
  const auto r = iad::experiments::run_shaping(p, {1, 60.0, 0.5, 4.0});
  ASSERT_TRUE(r);
  for (std::size_t k = 1; k < r->jerk.size(); ++k) {
    ASSERT_NEAR(r->jerk[k], (r->acceleration_desired[k] - r->acceleration_desired[k - 1]) / 0.002,
                1e-9);
  }
  // no limits: v_d is the continuous response of m v' + c v = F sin(ωt) from rest,
  // v = A [sin(ωt − φ) + sin φ e^{−ct/m}], A = F / sqrt(c² + (mω)²), φ = atan(mω / c),
  // up to the zero-order hold on the force (a lag of about T/2)
  const double w = 2.0 * M_PI * 0.5, m = 36.0, c = 60.0;
  const double amp = 60.0 / std::sqrt(c * c + m * w * m * w), phi = std::atan(m * w / c);
  for (std::size_t k = 0; k < r->time.size(); ++k) {
    const double t = r->time[k] - 0.001;  // the ZOH's half-period lag
    const double v =
        t < 0 ? 0.0 : amp * (std::sin(w * t - phi) + std::sin(phi) * std::exp(-c * t / m));
    ASSERT_NEAR(r->velocity_desired[k], v, 2e-3) << k;
  }
}

TEST(Shaping, RejectsBadInput) {
  iad::ControllerParams<4> p;
  EXPECT_FALSE(iad::experiments::run_shaping(p, {7, 60.0, 0.5, 1.0}));
  EXPECT_FALSE(iad::experiments::run_shaping(p, {0, std::nan(""), 0.5, 1.0}));
  EXPECT_FALSE(iad::experiments::run_shaping(p, {0, 60.0, 0.5, -1.0}));
}
