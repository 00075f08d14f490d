#include "iad/ident/excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace iad::ident {
namespace {

TEST(Multisine, ScaleMeetsTheBindingBoundAndFades) {
  const auto m = *Multisine::create({});
  double v_max = 0.0, a_max = 0.0, x_max = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const ReferenceSample r = m.at(k * 0.002);
    v_max = std::max(v_max, std::abs(r.xd));
    a_max = std::max(a_max, std::abs(r.xdd));
    x_max = std::max(x_max, std::abs(r.x));
  }
  EXPECT_LE(v_max, 0.6 + 1e-12);
  EXPECT_LE(a_max, 1.5 + 1e-12);
  EXPECT_LE(x_max, 1.0 + 1e-12);
  // the largest scale: one bound is met with equality
  EXPECT_NEAR(std::max({v_max / 0.6, a_max / 1.5, x_max / 1.0}), 1.0, 1e-12);
  EXPECT_EQ(m.at(0.0).x, 0.0);
  EXPECT_NEAR(m.at(40.0).x, 0.0, 1e-12);
  EXPECT_EQ(m.at(41.0).xd, 0.0);
}

TEST(Multisine, DerivativesMatchFiniteDifferences) {
  MultisineParams p;
  p.center = 0.3;
  const auto m = *Multisine::create(p);
  const double h = 1e-5;
  for (double t : {3.0, 11.7, 25.2, 38.5, 1.0}) {
    const ReferenceSample r = m.at(t);
    EXPECT_NEAR(r.xd, (m.at(t + h).x - m.at(t - h).x) / (2 * h), 1e-6) << t;
    EXPECT_NEAR(r.xdd, (m.at(t + h).xd - m.at(t - h).xd) / (2 * h), 1e-5) << t;
  }
  EXPECT_NEAR(
      m.at(20.0).x - 0.3,
      m.scale() *
          [&] {
            double g = 0.0;
            for (std::size_t i = 0; i < 7; ++i) {
              g += std::sin(2 * std::numbers::pi * p.frequencies_hz[i] * 20.0 + p.phases[i]) /
                   p.frequencies_hz[i];
            }
            return g;
          }(),
      1e-12);
}

TEST(Multisine, RejectsBadParams) {
  MultisineParams p;
  p.duration = 3.0;  // not more than 2 fades
  EXPECT_FALSE(Multisine::create(p));
  p = {};
  p.frequencies_hz[3] = 0.0;
  const auto r = Multisine::create(p);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("frequencies_hz[3]"), std::string::npos);
}

TEST(CheckExcitation, CountsReversalsWithHysteresisSlowAndSaturated) {
  // 30 reversals of a 0.5 m/s square-ish velocity, with chatter around zero
  std::vector<double> v, u;
  for (int c = 0; c < 31; ++c) {
    const double s = c % 2 == 0 ? 1.0 : -1.0;
    for (int k = 0; k < 100; ++k)
      v.push_back(0.5 * s);
    for (int k = 0; k < 10; ++k)
      v.push_back(k % 2 == 0 ? 0.005 : -0.005);  // noise, not reversals
  }
  u.assign(v.size(), 5.0);
  u[17] = -30.0;
  const auto r = check_excitation(v, u, 3.2, {});
  EXPECT_EQ(r.sign_changes, 30);
  EXPECT_NEAR(r.fraction_slow, 310.0 / 3410.0, 1e-12);
  EXPECT_EQ(r.saturated_samples, 1);
  EXPECT_TRUE(r.enough_reversals);
  EXPECT_TRUE(r.not_too_slow);
  EXPECT_FALSE(r.no_saturation);
  EXPECT_TRUE(r.well_conditioned);
  EXPECT_FALSE(r.ok());
  const auto problems = r.problems({});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("saturated"), std::string::npos);
  const auto bad =
      check_excitation(std::vector<double>(100, 0.0), std::vector<double>(100, 0.0), 150.0, {});
  EXPECT_EQ(bad.problems({}).size(), 3u);  // reversals, slow, condition
}

}  // namespace
}  // namespace iad::ident
