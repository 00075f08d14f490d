// ForceBias alone, against hand-computed periods: the tare's acceptance (mean, spread), its
// refusal, the tracking's rate and band.
#include "iad/core/force_bias.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace iad {
namespace {

constexpr double kT = 0.002;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

ForceBiasParams<2> tare(int n) {
  ForceBiasParams<2> p;
  p.tare_samples = n;
  p.offset_max = Vec<2>(10.0, 1.0);
  p.noise = Vec<2>(0.5, 0.05);
  return p;
}

TEST(ForceBias, OffPassesTheForceLessTheConfiguredBias) {
  ForceBiasParams<2> p;
  p.bias = Vec<2>(1.5, -0.25);
  auto b = *ForceBias<2>::create(p, kT);
  const auto out = b.step(Vec<2>(4.0, 1.0));
  EXPECT_FALSE(out.taring);
  EXPECT_EQ(out.force, Vec<2>(2.5, 1.25));
  EXPECT_TRUE(std::isnan(b.step(Vec<2>(kNan, 0.0)).force[0]));  // no force stays no force
}

TEST(ForceBias, TheTareTakesTheMeanAndGivesZeroMeanwhile) {
  auto b = *ForceBias<2>::create(tare(4), kT);
  // x: mean 3, sample standard deviation sqrt(((−.2)²+.2²+0+0)/3) = 0.1633 < 3·0.5
  const double x[4] = {2.8, 3.2, 3.0, 3.0};
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(b.taring());
    const auto out = b.step(Vec<2>(x[k], -0.5));
    EXPECT_TRUE(out.taring);
    EXPECT_EQ(out.force, Vec<2>::Zero());
  }
  EXPECT_FALSE(b.taring());
  EXPECT_NEAR(b.bias()[0], 3.0, 1e-15);
  EXPECT_NEAR(b.bias()[1], -0.5, 1e-15);
  const auto out = b.step(Vec<2>(13.0, 0.5));
  EXPECT_FALSE(out.refused.any());
  EXPECT_NEAR(out.force[0], 10.0, 1e-14);
  EXPECT_NEAR(out.force[1], 1.0, 1e-14);
}

TEST(ForceBias, ATareBeyondTheOffsetOrTheSpreadIsRefused) {
  {
    // a steady lean of 11 N: beyond offset_max + 3 σ/√n = 10 + 1.5/2 = 10.75 (10.7 passes)
    auto b = *ForceBias<2>::create(tare(4), kT);
    for (int k = 0; k < 4; ++k)
      (void)b.step(Vec<2>(11.0, 0.0));
    EXPECT_EQ(b.refused().bits, 0b01u);
    EXPECT_EQ(b.bias()[0], 0.0);  // the configured bias, not the lean
    auto c = *ForceBias<2>::create(tare(4), kT);
    for (int k = 0; k < 4; ++k)
      (void)c.step(Vec<2>(10.7, 0.0));
    EXPECT_FALSE(c.refused().any());
    EXPECT_NEAR(c.bias()[0], 10.7, 1e-14);
  }
  {
    // θ: a mean of 0 but a spread of sqrt((4 · 0.2²)/3) = 0.231 > 3 · 0.05: a hand that moves
    auto b = *ForceBias<2>::create(tare(4), kT);
    const double th[4] = {0.2, -0.2, 0.2, -0.2};
    for (int k = 0; k < 4; ++k)
      (void)b.step(Vec<2>(0.0, th[k]));
    EXPECT_EQ(b.refused().bits, 0b10u);
    EXPECT_TRUE(b.step(Vec<2>(0.0, 0.0)).refused.test(1));  // until reset()
    b.reset();
    EXPECT_TRUE(b.taring());
    EXPECT_FALSE(b.refused().any());
    for (int k = 0; k < 4; ++k)
      (void)b.step(Vec<2>(0.0, 0.01 * k));  // spread 0.0129 <= 0.15: accepted
    EXPECT_FALSE(b.refused().any());
    EXPECT_NEAR(b.bias()[1], 0.015, 1e-15);
  }
  {
    // an axis with no valid reading in the window: nothing is known of it
    auto b = *ForceBias<2>::create(tare(3), kT);
    for (int k = 0; k < 3; ++k)
      (void)b.step(Vec<2>(kNan, 0.0));
    EXPECT_EQ(b.refused().bits, 0b01u);
  }
}

TEST(ForceBias, TrackingFollowsAtMostTheDriftRateAndOnlyInsideTheBand) {
  ForceBiasParams<1> p;
  p.drift_rate_max << 0.05;  // 3 N/min
  p.tracking_band << 1.5;
  p.tracking_time = 10.0;
  constexpr double g = kT / (ForceBias<1>::kErrorTime + kT);
  // one period inside the band: ē = g e, b = ē / τ_b T
  auto b = *ForceBias<1>::create(p, kT);
  (void)b.step(Vec<1>(0.2));
  EXPECT_NEAR(b.bias()[0], g * 0.2 / 10.0 * kT, 1e-20);
  // a large error inside the band: the rate r once ē / τ_b >= r, 0.05 N/s from 5 s to 10 s
  // (ē = 1.4 - b >= 0.9 > r τ_b = 0.5 there)
  p.tracking_time = 2.0;
  auto c = *ForceBias<1>::create(p, kT);
  for (int k = 0; k < 2500; ++k)
    (void)c.step(Vec<1>(1.4));
  const double at5 = c.bias()[0];
  for (int k = 0; k < 2500; ++k)
    (void)c.step(Vec<1>(1.4));
  EXPECT_NEAR(c.bias()[0] - at5, 0.25, 1e-9);
  // beyond the band (a push): kept
  const double held = c.bias()[0];
  for (int k = 0; k < 1000; ++k)
    (void)c.step(Vec<1>(20.0));
  EXPECT_EQ(c.bias()[0], held);
}

TEST(ForceBias, ADriftOfTheRateIsFollowedWithTheLagRTauThroughNoise) {
  // a drift of r = 0.05 N/s under ±0.5 N of noise (alternating: the worst for a clamp on the
  // raw error, whose mean rate stays below r): the lag settles at r τ_b
  ForceBiasParams<1> p;
  p.drift_rate_max << 0.05;
  p.tracking_band << 1.5;
  p.tracking_time = 2.0;
  auto d = *ForceBias<1>::create(p, kT);
  double f = 0.0;
  for (int k = 0; k < 60000; ++k) {  // 120 s
    f += 0.05 * kT;
    (void)d.step(Vec<1>(f + (k % 2 == 0 ? 0.5 : -0.5)));
  }
  EXPECT_NEAR(f - d.bias()[0], 0.05 * 2.0, 0.01);
}

TEST(ForceBias, RejectsBadParams) {
  ForceBiasParams<2> p;
  p.tare_samples = 1;
  p.offset_max[0] = 0.0;
  p.noise[1] = -1.0;
  p.drift_rate_max[0] = -0.1;
  p.tracking_band[1] = 0.0;
  p.tracking_time = 0.0;
  p.bias[0] = kNan;
  const auto b = ForceBias<2>::create(p, kT);
  ASSERT_FALSE(b);
  const auto& m = b.error().message;
  for (const char* key : {"tare_samples", "offset_max[0]", "noise[1]", "drift_rate_max[0]",
                          "tracking_band[1]", "tracking_time", "bias[0]"}) {
    EXPECT_NE(m.find(key), std::string::npos) << key << ": " << m;
  }
}

}  // namespace
}  // namespace iad
