// PayloadEstimator against its own force balance, generated in closed form: the z axis of the
// IAD moving or held, a payload stepped, the operator's push, measurement noise; what freezes
// it; its bounds; its validation; and no allocation in step().
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "iad/core/payload_estimator.hpp"
#include "no_alloc.hpp"

namespace {

constexpr double kT = 0.002;
constexpr double kM = 263.0;   // z without payload [kg]
constexpr double kKf = 200.0;  // [N/A]
constexpr double kG = 9.81;
constexpr double kFv = 150.0, kFc = 40.0;

double friction(double v) {
  return kFv * v + kFc *
                       (v > 0   ? 1.0
                        : v < 0 ? -1.0
                                : 0.0) *
                       (1.0 - std::exp(-100.0 * std::fabs(v)));
}

/// The sample of the axis carrying `payload` at time t: a 0.5 Hz stroke of `amplitude` m/s, the
/// operator pushing 10 N at 0.3 Hz, current noise σ 0.05 A.
iad::PayloadSample sample(double payload, double t, double amplitude, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.05);
  const double w = 2.0 * M_PI * 0.5;
  iad::PayloadSample s;
  s.velocity = amplitude * std::sin(w * t);
  s.acceleration = amplitude * w * std::cos(w * t);
  s.handle_force = 10.0 * std::sin(2.0 * M_PI * 0.3 * t);
  s.force_constant = kKf;
  s.mass = kM;
  s.payload_inertia = 1.0;
  s.gravity = kG;
  s.friction = friction(s.velocity);
  s.current =
      ((kM + payload) * (s.acceleration + kG) + s.friction - s.handle_force) / kKf + noise(rng);
  return s;
}

iad::PayloadEstimator make(double payload = 0.0) {
  auto e = iad::PayloadEstimator::create({}, kT, payload);
  if (!e) {
    ADD_FAILURE() << e.error().message;
    std::abort();
  }
  return std::move(*e);
}

}  // namespace

// from 0 kg to the truth: 60 kg within 1 kg in 2 s of a stroke; then a step to 113 kg is
// found within 3 kg in 2 s, its standard deviation large just after the step and small once
// settled
TEST(PayloadEstimator, FindsThePayloadAndFollowsAStep) {
  auto e = make(0.0);
  EXPECT_EQ(e.stddev(), e.params().initial_stddev) << "no sample yet: the prior";
  std::mt19937 rng(7);
  double t = 0.0;
  for (; t < 2.0; t += kT)
    e.step(sample(60.0, t, 0.1, rng), true);
  EXPECT_NEAR(e.estimate(), 60.0, 1.0);
  for (; t < 3.0; t += kT)
    e.step(sample(60.0, t, 0.1, rng), true);
  const double settled = e.stddev();
  for (int k = 0; k < 100; ++k, t += kT)
    e.step(sample(113.0, t, 0.1, rng), true);
  const double just_after = e.stddev();
  for (; t < 5.0; t += kT)
    e.step(sample(113.0, t, 0.1, rng), true);
  EXPECT_NEAR(e.estimate(), 113.0, 3.0);
  std::printf("stddev settled %.2f kg, 0.2 s after a 53 kg step %.2f kg, then %.2f kg\n", settled,
              just_after, e.stddev());
  EXPECT_GT(just_after, 3.0 * settled);
  EXPECT_FALSE(e.frozen());
}

// held at rest the regression is as good as its model of the friction: with none it is exact
TEST(PayloadEstimator, AtRestItHasOnlyTheWeight) {
  auto e = make(0.0);
  std::mt19937 rng(3);
  double sum = 0.0;
  int n = 0;
  for (double t = 0.0; t < 3.0; t += kT) {
    e.step(sample(20.0, t, 0.0, rng), true);
    if (t >= 2.0) {
      sum += (e.estimate() - 20.0) * (e.estimate() - 20.0);
      ++n;
    }
  }
  // the noise is 10 N a sample (1 kg); a 40 ms memory averages about 20 of them
  EXPECT_LT(std::sqrt(sum / n), 0.3) << "RMS error over the last second";
}

// a sample that cannot support it freezes the estimate (and the filters restart after it)
TEST(PayloadEstimator, FreezesOnUnusableOrNonFiniteSamples) {
  auto e = make(0.0);
  std::mt19937 rng(5);
  double t = 0.0;
  for (; t < 2.0; t += kT)
    e.step(sample(40.0, t, 0.1, rng), true);
  const double before = e.estimate();
  for (int k = 0; k < 500; ++k, t += kT)
    e.step(sample(113.0, t, 0.1, rng), false);  // e.g. saturated
  EXPECT_TRUE(e.frozen());
  EXPECT_EQ(e.estimate(), before);
  auto bad = sample(113.0, t, 0.1, rng);
  bad.current = std::nan("");
  e.step(bad, true);
  EXPECT_TRUE(e.frozen());
  EXPECT_EQ(e.estimate(), before);
  e.step(sample(40.0, t, 0.1, rng), true);
  EXPECT_FALSE(e.frozen());
  EXPECT_NEAR(e.estimate(), before, 0.5) << "the filters restarted from the sample: no jump";
}

TEST(PayloadEstimator, StaysWithinItsRange) {
  auto e = make(0.0);
  std::mt19937 rng(9);
  for (double t = 0.0; t < 2.0; t += kT)
    e.step(sample(300.0, t, 0.1, rng), true);
  EXPECT_EQ(e.estimate(), 113.0);
  e.reset(50.0);
  EXPECT_EQ(e.estimate(), 50.0);
  for (double t = 0.0; t < 2.0; t += kT)
    e.step(sample(-50.0, t, 0.1, rng), true);
  EXPECT_EQ(e.estimate(), 0.0);
}

TEST(PayloadEstimator, RefusesBadParameters) {
  iad::PayloadEstimatorParams p;
  p.forgetting = 1.0;
  EXPECT_FALSE(iad::PayloadEstimator::create(p, kT, 0.0));
  p = {};
  p.lowpass_hz = 300.0;  // above 250 Hz at 2 ms
  const auto r = iad::PayloadEstimator::create(p, kT, 0.0);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("Nyquist"), std::string::npos) << r.error().message;
  EXPECT_FALSE(iad::PayloadEstimator::create({}, kT, 200.0)) << "a start beyond payload_max";
  EXPECT_FALSE(iad::PayloadEstimator::create({}, 0.0, 0.0));
}

TEST(PayloadEstimator, StepAllocatesNothing) {
  auto e = make(0.0);
  std::mt19937 rng(1);
  const auto s = sample(20.0, 0.1, 0.1, rng);
  iad::test::AllocationCounter count;
  for (int k = 0; k < 1000; ++k)
    e.step(s, k % 7 != 0);
  EXPECT_EQ(count.count(), 0u);
}

// a seed (a release hold's mean current at rest) starts the estimate and its filters on that
// balance: samples at rest that balance it keep the estimate there exactly (e = f_y - f_φ m = 0
// from the first period: the filters start at y = m g, φ = g), and a sample of another load moves
// it through the low-pass, not at once
TEST(PayloadEstimator, ASeedStartsTheFiltersAtRestOnItsBalance) {
  auto e = make(0.0);
  e.seed(60.0, kG);
  EXPECT_EQ(e.estimate(), 60.0);
  auto at_rest = [](double payload) {
    iad::PayloadSample s;
    s.force_constant = kKf;
    s.mass = kM;
    s.payload_inertia = 1.0;
    s.gravity = kG;
    s.current = (kM + payload) * kG / kKf;
    return s;
  };
  for (int k = 0; k < 50; ++k)
    e.step(at_rest(60.0), true);
  EXPECT_NEAR(e.estimate(), 60.0, 1e-9);
  e.seed(60.0, kG);
  e.step(at_rest(113.0), true);
  const double first = e.estimate();
  EXPECT_GT(first, 60.0);
  EXPECT_LT(first, 70.0) << "one period of a 15 Hz low-pass moves the balance by a fraction";
  e.seed(20.0, std::nan(""));  // no gravity: the filters start from the next sample
  EXPECT_EQ(e.estimate(), 20.0);
  e.step(at_rest(20.0), true);
  EXPECT_NEAR(e.estimate(), 20.0, 1e-9);
}
