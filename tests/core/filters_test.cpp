#include "iad/core/filters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace iad {
namespace {

// |H(e^{jωT})| of a biquad
double gain(const Biquad& q, double f_hz, double period) {
  const std::complex<double> z = std::polar(1.0, 2.0 * std::numbers::pi * f_hz * period);
  const std::complex<double> zi = 1.0 / z;
  return std::abs((q.b0 + q.b1 * zi + q.b2 * zi * zi) / (1.0 + q.a1 * zi + q.a2 * zi * zi));
}

TEST(Lowpass2, ButterworthGainsAtDcAndCutoff) {
  const auto q = butterworth_lowpass(20.0, 0.002);
  EXPECT_NEAR(gain(q, 0.0, 0.002), 1.0, 1e-14);
  EXPECT_NEAR(gain(q, 20.0, 0.002), 1.0 / std::sqrt(2.0), 1e-12);  // pre-warped: exact at f_c
  EXPECT_LT(gain(q, 200.0, 0.002), 0.02);
  const auto h = butterworth_highpass(20.0, 0.002);
  EXPECT_NEAR(gain(h, 0.0, 0.002), 0.0, 1e-14);
  EXPECT_NEAR(gain(h, 20.0, 0.002), 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(gain(h, 249.999, 0.002), 1.0, 1e-6);
}

TEST(Lowpass2, ResetGivesSteadyStateAndStepSettles) {
  auto f = *Lowpass2<2>::create(Vec<2>(10.0, 0.0), 0.002);
  f.reset(Vec<2>(3.0, 3.0));
  const Vec<2> y = f.step(Vec<2>(3.0, 3.0));
  EXPECT_NEAR(y[0], 3.0, 1e-14);
  EXPECT_EQ(y[1], 3.0);  // axis off: pass-through
  Vec<2> out;
  for (int k = 0; k < 1000; ++k)
    out = f.step(Vec<2>(5.0, -1.0));
  EXPECT_NEAR(out[0], 5.0, 1e-12);
  EXPECT_EQ(out[1], -1.0);
}

TEST(Lowpass2, MatchesDifferenceEquationByHand) {
  // b0 = K²/(1 + √2K + K²) with K = tan(π·10·0.002)
  const double k = std::tan(std::numbers::pi * 0.02);
  const double b0 = k * k / (1 + std::sqrt(2.0) * k + k * k);
  auto f = *Lowpass2<1>::create(Vec<1>::Constant(10.0), 0.002);
  EXPECT_NEAR(f.step(Vec<1>::Constant(1.0))[0], b0, 1e-15);
}

TEST(Lowpass2, RejectsCutoffAtOrAboveNyquist) {
  EXPECT_FALSE(Lowpass2<1>::create(Vec<1>::Constant(250.0), 0.002));
  EXPECT_FALSE(Lowpass2<1>::create(Vec<1>::Constant(-1.0), 0.002));
  EXPECT_FALSE(Lowpass2<1>::create(Vec<1>::Constant(10.0), 0.0));
  EXPECT_TRUE(Lowpass2<1>::create(Vec<1>::Constant(249.0), 0.002));
}

}  // namespace
}  // namespace iad
