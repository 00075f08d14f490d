// JerkLimiter: the ramp sum H and its inverse, the S-curve stopping distance, and the stage's
// properties: the jerk cap is never exceeded, the bounds hold, a step is reached time-optimally
// without overshoot, and a target that respects the cap passes through unchanged.
// IAD_JERK_CASES sets the number of random sequences of the property test (default 2000).
#include "iad/core/jerk_limiter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "iad/core/admittance.hpp"
#include "no_alloc.hpp"

namespace iad {
namespace {

constexpr double kT = 0.002;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

JerkLimiter<1> make(double jerk, double period = kT) {
  JerkLimiterParams<1> p;
  p.jerk_limit << jerk;
  return *JerkLimiter<1>::create(p, period);
}

Vec<1> vec1(double x) {
  return Vec<1>::Constant(x);
}

// H by its definition: the sum of u, u - 1, ... while positive (odd in u)
double ramp_sum_by_loop(double u) {
  double sum = 0.0;
  for (double a = std::fabs(u); a > 0.0; a -= 1.0)
    sum += a;
  return u < 0.0 ? -sum : sum;
}

TEST(JerkRampSum, MatchesHandValuesAndItsDefinition) {
  EXPECT_EQ(jerk_ramp_sum(0.0), 0.0);
  EXPECT_EQ(jerk_ramp_sum(0.5), 0.5);
  EXPECT_EQ(jerk_ramp_sum(1.0), 1.0);
  EXPECT_EQ(jerk_ramp_sum(1.5), 2.0);    // 1.5 + 0.5
  EXPECT_EQ(jerk_ramp_sum(2.5), 4.5);    // 2.5 + 1.5 + 0.5
  EXPECT_EQ(jerk_ramp_sum(-2.5), -4.5);  // odd
  EXPECT_EQ(jerk_ramp_sum(3.25), 7.0);   // 3.25 + 2.25 + 1.25 + 0.25
  for (int m = 0; m <= 2000; ++m) {
    ASSERT_EQ(jerk_ramp_sum(m), 0.5 * m * (m + 1.0)) << m;  // triangular numbers
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-60.0, 60.0);
  double prev = -kInf;
  for (double x = -20.0; x <= 20.0; x += 1.0 / 64.0) {
    const double h = jerk_ramp_sum(x);
    ASSERT_GT(h, prev) << x;  // strictly increasing
    prev = h;
  }
  for (int k = 0; k < 10000; ++k) {
    const double x = u(rng);
    ASSERT_NEAR(jerk_ramp_sum(x), ramp_sum_by_loop(x), 1e-12 * (1.0 + x * x)) << x;
  }
}

TEST(JerkRampSum, InverseHitsTriangularNumbersAndRoundTrips) {
  EXPECT_EQ(jerk_ramp_sum_inverse(0.0), 0.0);
  EXPECT_EQ(jerk_ramp_sum_inverse(0.3), 0.3);
  EXPECT_EQ(jerk_ramp_sum_inverse(1.0), 1.0);
  EXPECT_EQ(jerk_ramp_sum_inverse(2.0), 1.5);
  EXPECT_EQ(jerk_ramp_sum_inverse(4.5), 2.5);
  EXPECT_EQ(jerk_ramp_sum_inverse(-4.5), -2.5);
  EXPECT_EQ(jerk_ramp_sum_inverse(7.0), 3.25);
  for (double m = 0.0; m <= 2e6; m = m < 100 ? m + 1.0 : std::floor(m * 1.01)) {
    const double tri = 0.5 * m * (m + 1.0);
    ASSERT_EQ(jerk_ramp_sum_inverse(tri), m) << m;
    ASSERT_EQ(jerk_ramp_sum_inverse(-tri), -m) << m;
    // continuous across the breakpoints
    ASSERT_NEAR(jerk_ramp_sum_inverse(tri * (1.0 + 1e-15)), m, 1e-12 * (1.0 + m)) << m;
    ASSERT_NEAR(jerk_ramp_sum_inverse(tri * (1.0 - 1e-15)), m, 1e-12 * (1.0 + m)) << m;
  }
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> exponent(-8.0, 40.0);
  for (int k = 0; k < 100000; ++k) {
    const double h = (k % 2 ? -1.0 : 1.0) * std::pow(10.0, exponent(rng));
    const double u = jerk_ramp_sum_inverse(h);
    ASSERT_NEAR(jerk_ramp_sum(u), h, 1e-13 * std::fabs(h)) << h;
    ASSERT_NEAR(jerk_ramp_sum_inverse(jerk_ramp_sum(u)), u, 1e-13 * std::fabs(u)) << h;
  }
  EXPECT_TRUE(std::isfinite(jerk_ramp_sum_inverse(kInf)));
  EXPECT_GT(jerk_ramp_sum_inverse(kInf), 1e149);
  EXPECT_LT(jerk_ramp_sum_inverse(-kInf), -1e149);
}

TEST(StoppingDistance, MatchesHandValuesAndTheInverse) {
  // a_b = 3, J = 40: trapezoid from v = a_b²/J = 0.225, where both forms give 0.016875
  EXPECT_NEAR(stopping_distance(1.0, 3.0, 40.0), 1.0 / 6.0 + 3.0 / 80.0, 1e-16);
  EXPECT_NEAR(stopping_distance(-1.0, 3.0, 40.0), 1.0 / 6.0 + 3.0 / 80.0, 1e-16);
  EXPECT_NEAR(stopping_distance(0.1, 3.0, 40.0), 0.005, 1e-16);
  EXPECT_NEAR(stopping_distance(0.225, 3.0, 40.0), 0.016875, 1e-16);
  EXPECT_NEAR(stopping_distance(std::nextafter(0.225, 0.0), 3.0, 40.0), 0.016875, 1e-15);
  EXPECT_EQ(stopping_distance(1.0, 3.0, 0.0), 1.0 / 6.0);  // no jerk limit
  EXPECT_EQ(stopping_distance(1.0, 3.0, kInf), 1.0 / 6.0);
  EXPECT_EQ(stopping_distance(0.0, 3.0, 40.0), 0.0);
  EXPECT_EQ(stopping_distance(1.0, 0.0, 40.0), kInf);  // cannot brake
  EXPECT_EQ(stopping_distance(std::nan(""), 3.0, 40.0), kInf);
  EXPECT_NEAR(stopping_speed(1.0 / 6.0 + 3.0 / 80.0, 3.0, 40.0), 1.0, 1e-15);
  EXPECT_NEAR(stopping_speed(0.005, 3.0, 40.0), 0.1, 1e-15);
  EXPECT_NEAR(stopping_speed(1.0 / 6.0, 3.0, 0.0), 1.0, 1e-15);
  EXPECT_EQ(stopping_speed(0.0, 3.0, 40.0), 0.0);
  EXPECT_EQ(stopping_speed(-1.0, 3.0, 40.0), 0.0);
  EXPECT_EQ(stopping_speed(std::nan(""), 3.0, 40.0), 0.0);
  EXPECT_EQ(stopping_speed(kInf, 3.0, 40.0), kInf);
  for (double j : {0.0, 1.0, 40.0, 1000.0, kInf}) {
    for (double ab : {0.5, 3.0, 20.0}) {
      double prev = -1.0;
      for (double v = 0.0; v <= 3.0; v += 0.001) {
        const double d = stopping_distance(v, ab, j);
        ASSERT_GT(d, prev) << v;
        prev = d;
        ASSERT_NEAR(stopping_speed(d, ab, j), v, 1e-12 * (1.0 + v)) << v << " " << ab << " " << j;
      }
    }
  }
}

TEST(StoppingDistance, AgreesWithABruteForceSimulation) {
  // a(t) = -min(J t, a_b, J (t_f - t)), t_f found by bisection so that v is lost at t_f,
  // the distance summed over 2e5 small steps
  const auto simulate = [](double v0, double ab, double j) {
    const int n = 200000;
    const auto run = [&](double tf, double* distance) {
      const double dt = tf / n;
      double v = v0, x = 0.0;
      for (int k = 0; k < n; ++k) {
        const double t = (k + 0.5) * dt;
        const double a = -std::min({j * t, ab, j * (tf - t)});
        const double v_next = v + a * dt;
        x += 0.5 * (v + v_next) * dt;
        v = v_next;
      }
      if (distance) *distance = x;
      return v;
    };
    double lo = 0.0, hi = 2.0 * (v0 / ab + ab / j) + 2.0 * std::sqrt(v0 / j);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (run(mid, nullptr) > 0.0 ? lo : hi) = mid;
    }
    double x = 0.0;
    run(0.5 * (lo + hi), &x);
    return x;
  };
  for (double v : {0.05, 0.2, 0.225, 0.5, 1.0}) {
    for (double j : {10.0, 40.0, 200.0}) {
      for (double ab : {2.0, 3.0}) {
        const double d = stopping_distance(v, ab, j);
        EXPECT_NEAR(simulate(v, ab, j), d, 1e-8 * (1.0 + d)) << v << " " << j << " " << ab;
      }
    }
  }
  // the limiter itself, at a short period, stops within the same distance
  for (double v : {0.1, 1.0}) {
    const double period = 1e-5;
    auto lim = make(40.0, period);
    lim.reset(vec1(v));
    auto in = lim.make_input(vec1(0.0));
    in.accel_lo << -3.0;
    in.accel_hi << 3.0;
    double x = 0.0;
    for (int k = 0; k < 200000 && (lim.velocity()[0] != 0.0 || lim.acceleration()[0] != 0.0); ++k) {
      const double v0 = lim.velocity()[0];
      const auto out = lim.step(in);
      x += 0.5 * (v0 + out.velocity[0]) * period;
      ASSERT_GE(out.velocity[0], -1e-12);
    }
    EXPECT_NEAR(lim.velocity()[0], 0.0, 1e-12);
    const double d = stopping_distance(v, 3.0, 40.0);
    EXPECT_NEAR(x, d, 2e-4 * d) << v;
  }
}

TEST(JerkLimiter, CreateChecksTheCapAndThePeriod) {
  JerkLimiterParams<2> p;
  p.jerk_limit << 40.0, kInf;  // inf: off
  EXPECT_TRUE(JerkLimiter<2>::create(p, kT));
  EXPECT_FALSE(JerkLimiter<2>::create(p, 0.0));
  EXPECT_FALSE(JerkLimiter<2>::create(p, std::nan("")));
  p.jerk_limit << -1.0, 40.0;
  const auto bad = JerkLimiter<2>::create(p, kT);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("jerk_limit[0]"), std::string::npos) << bad.error().message;
  p.jerk_limit << 40.0, std::nan("");
  EXPECT_FALSE(JerkLimiter<2>::create(p, kT));
}

// the fewest periods in which |V| can be gained from rest and ended at a = 0 (a[n] = 0): the
// fastest profile of n periods is a[k] = min(a_max, J T (k+1), J T (n-k))
int fewest_periods(double dv, double a_max, double jerk) {
  const double jt = jerk * kT;
  for (int n = 1;; ++n) {
    double gain = 0.0;
    for (int k = 0; k < n; ++k)
      gain += kT * std::min({a_max, jt * (k + 1), jt * (n - k)});
    if (gain >= dv * (1.0 - 1e-12)) return n;
  }
}

TEST(JerkLimiter, ReachesAStepWithoutOvershootInTheFewestPeriods) {
  const double jerk = 40.0, a_hi = 2.0, a_lo = -3.0, jt = jerk * kT;
  for (double target : {1e-4, 0.001, 0.05, 0.1, 0.3, 0.7, 1.5, -0.05, -0.3, -0.7, -1.5}) {
    auto lim = make(jerk);
    auto in = lim.make_input(vec1(target));
    in.accel_lo << a_lo;
    in.accel_hi << a_hi;
    const double dir = target > 0.0 ? 1.0 : -1.0;
    const double a_max = target > 0.0 ? a_hi : -a_lo;
    std::vector<double> a{0.0};
    int reached = -1;
    double prev = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const auto out = lim.step(in);
      const double v = out.velocity[0];
      a.push_back(out.acceleration[0]);
      ASSERT_LE(dir * v, std::fabs(target) * (1.0 + 1e-12)) << target << " k " << k;
      ASSERT_GE(dir * v, dir * prev - 1e-15) << target << " k " << k;  // monotone
      ASSERT_LE(std::fabs(a.back() - a[a.size() - 2]), jt * (1.0 + 1e-12));
      ASSERT_LE(std::fabs(a.back()), a_max * (1.0 + 1e-12));
      prev = v;
      if (reached < 0 && std::fabs(v - target) <= 1e-12 * std::fabs(target)) reached = k + 1;
      if (reached >= 0) {
        ASSERT_NEAR(v, target, 1e-12 * std::fabs(target)) << k;
      }
    }
    ASSERT_GT(reached, 0) << target;
    // the fewest periods, and the closed-form S-curve time within a period
    EXPECT_EQ(reached, fewest_periods(std::fabs(target), a_max, jerk)) << target;
    const double dv = std::fabs(target);
    const double t_c =
        dv >= a_max * a_max / jerk ? dv / a_max + a_max / jerk : 2.0 * std::sqrt(dv / jerk);
    EXPECT_LE(std::fabs(reached * kT - t_c), kT * (1.0 + 1e-9)) << target;
    // the trapezoid (triangle): |a| rises by J T, holds a_max, falls by J T; only the step
    // onto the plateau, the first falling step and the last one are partial
    int partial = 0, plateau = 0;
    bool falling = false;
    for (std::size_t k = 1; k < a.size(); ++k) {
      const double da = dir * (a[k] - a[k - 1]);
      if (da < -1e-12) falling = true;
      if (falling) {
        ASSERT_LE(da, 1e-12) << target << " k " << k;  // unimodal
      }
      const double m = std::fabs(da);
      if (m > 1e-12 && std::fabs(m - jt) > 1e-12) ++partial;
      if (std::fabs(dir * a[k] - a_max) <= 1e-12) ++plateau;
    }
    EXPECT_LE(partial, 3) << target;
    if (dv > a_max * a_max / jerk + a_max * kT) {
      EXPECT_GT(plateau, 0) << target;
    }
    if (dv < a_max * a_max / jerk) {
      EXPECT_EQ(plateau, 0) << target;
    }
  }
}

TEST(JerkLimiter, ATargetThatStopsFasterThanTheCapIsOvershotByTheLeastPossibleAndRegained) {
  // on target at 2 m/s², the target stops dead: a can only fall by J T per period, so the
  // output must rise by U H(a/(J T) - 1) more; it then comes back without undershooting
  const double jerk = 40.0, a0 = 2.0, jt = jerk * kT, unit = jt * kT;
  auto lim = make(jerk);
  lim.reset(vec1(0.0), vec1(a0));
  const int ramp = 200;
  const double stop = a0 * kT * ramp;
  double peak = 0.0;
  int k_peak = -1;
  std::vector<double> v;
  for (int k = 0; k < 3000; ++k) {
    const double target = k < ramp ? a0 * kT * (k + 1) : stop;
    const auto out = lim.step(lim.make_input(vec1(target)));
    v.push_back(out.velocity[0]);
    if (k < ramp) {
      ASSERT_NEAR(out.velocity[0], target, 1e-12) << k;  // no lag before
    }
    if (out.velocity[0] > peak) {
      peak = out.velocity[0];
      k_peak = k;
    }
  }
  EXPECT_NEAR(peak - stop, unit * jerk_ramp_sum(a0 / jt - 1.0), 1e-12);
  for (int k = k_peak + 1; k < static_cast<int>(v.size()); ++k) {
    ASSERT_LE(v[k], v[k - 1] + 1e-15) << k;
    ASSERT_GE(v[k], stop - 1e-12) << k;
  }
  EXPECT_NEAR(v.back(), stop, 1e-12);
}

TEST(JerkLimiter, ATargetWithinTheCapPassesThroughUnchanged) {
  // two sines: jerk <= 0.3 (1.4π)² + 0.05 (5π)² = 18 m/s³ < 40, |a| <= 2.1 < 3
  const auto vstar = [](double t) {
    return 0.3 * std::sin(2.0 * kPi * 0.7 * t) + 0.05 * std::sin(2.0 * kPi * 2.5 * t + 1.0);
  };
  auto lim = make(40.0);
  lim.reset(vec1(vstar(0.0)), vec1((vstar(0.0) - vstar(-kT)) / kT));
  for (int k = 0; k < 10000; ++k) {
    auto in = lim.make_input(vec1(vstar((k + 1) * kT)));
    in.accel_lo << -3.0;
    in.accel_hi << 3.0;
    in.velocity_lo << -0.7;
    in.velocity_hi << 0.7;
    const auto out = lim.step(in);
    ASSERT_NEAR(out.velocity[0], in.target[0], 1e-12) << k;
    ASSERT_FALSE(out.flags.limited.any()) << k;
    ASSERT_FALSE(out.jerk_limited.any()) << k;
  }
  // a smooth admittance response (jerk about (df/dt)/m <= 11 m/s³), from rest
  AdmittanceParams<1> ap;
  ap.mass << 36.0;
  ap.damping << 60.0;
  auto adm = *Admittance<1>::create(ap, kT);
  auto lim2 = make(40.0);
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * kT;
    const double f = 70.0 * std::sin(2.0 * kPi * 0.4 * t) + 30.0 * std::sin(2.0 * kPi * 1.1 * t);
    const double target = adm.step(vec1(f)).velocity[0];
    const auto out = lim2.step(lim2.make_input(vec1(target)));
    worst = std::max(worst, std::fabs(out.velocity[0] - target));
    ASSERT_FALSE(out.jerk_limited.any()) << k;
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(JerkLimiter, StopsAtAVelocityBoundWithoutOvershootAndRegainsAPassedOne) {
  const double jerk = 40.0;
  auto lim = make(jerk);
  auto in = lim.make_input(vec1(2.0));
  in.accel_lo << -3.0;
  in.accel_hi << 2.0;
  in.velocity_hi << 0.5;
  double peak = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const auto out = lim.step(in);
    peak = std::max(peak, out.velocity[0]);
    ASSERT_TRUE(out.flags.limited.test(0));
  }
  EXPECT_LE(peak, 0.5 + 1e-12);
  EXPECT_NEAR(lim.velocity()[0], 0.5, 1e-12);
  EXPECT_NEAR(lim.acceleration()[0], 0.0, 1e-12);
  // the bound drops below the velocity: back to it, monotone, landing on it
  in.velocity_hi << 0.2;
  double prev = lim.velocity()[0];
  for (int k = 0; k < 1000; ++k) {
    const auto out = lim.step(in);
    ASSERT_LE(out.velocity[0], prev + 1e-15) << k;
    ASSERT_GE(out.velocity[0], 0.2 - 1e-12) << k;
    prev = out.velocity[0];
  }
  EXPECT_NEAR(lim.velocity()[0], 0.2, 1e-12);
  // a lower bound likewise
  in.target << -2.0;
  in.velocity_lo << -0.4;
  double low = 0.0;
  for (int k = 0; k < 1000; ++k)
    low = std::min(low, lim.step(in).velocity[0]);
  EXPECT_GE(low, -0.4 - 1e-12);
  EXPECT_NEAR(lim.velocity()[0], -0.4, 1e-12);
}

TEST(JerkLimiter, CapOffIsABitExactPassThroughPerAxis) {
  JerkLimiterParams<3> p;
  p.jerk_limit << 0.0, kInf, 40.0;
  auto lim = *JerkLimiter<3>::create(p, kT);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 5000; ++k) {
    auto in = lim.make_input(Vec<3>(u(rng), u(rng), u(rng)));
    if (k % 3 == 0) {
      in.velocity_lo.setConstant(-0.5);
      in.velocity_hi.setConstant(0.7);
    }
    in.accel_lo.setConstant(-1.0);  // not applied when the cap is off
    in.accel_hi.setConstant(1.0);
    in.jerk[2] = 0.0;  // this period's cap off on the configured axis
    const Vec<3> v = lim.velocity();
    const auto out = lim.step(in);
    for (int i = 0; i < 3; ++i) {
      const double expect = std::min(std::max(in.target[i], in.velocity_lo[i]), in.velocity_hi[i]);
      ASSERT_EQ(out.velocity[i], expect) << k << " " << i;
      ASSERT_EQ(out.acceleration[i], (expect - v[i]) / kT) << k << " " << i;
      ASSERT_EQ(out.flags.limited.test(i), expect != in.target[i]) << k << " " << i;
      ASSERT_FALSE(out.jerk_limited.any());
    }
  }
}

TEST(JerkLimiter, ACapSwitchedOnStartsFromTheLastAcceleration) {
  // the cap off for a while (a smooth target), then on: the jerk box is around the last
  // pass-through acceleration, so the switch itself adds no jerk
  auto lim = make(0.0);
  for (int k = 0; k < 100; ++k)
    (void)lim.step(lim.make_input(vec1(std::sin(2.0 * kPi * k * kT))));
  const double a_last = lim.acceleration()[0];
  EXPECT_NEAR(a_last, 2.0 * kPi * std::cos(2.0 * kPi * 98.5 * kT), 1e-4);
  auto in = lim.make_input(vec1(0.0));
  in.jerk << 40.0;
  const auto out = lim.step(in);
  EXPECT_NEAR(out.acceleration[0], a_last - 40.0 * kT, 1e-12);
  EXPECT_TRUE(out.jerk_limited.test(0));
}

TEST(JerkLimiter, ThisPeriodsCapIsTheOneEnforced) {
  auto lim = make(40.0);
  auto in = lim.make_input(vec1(1.0));
  in.jerk << 10.0;  // e.g. a stop ramp's own jerk
  double a = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const auto out = lim.step(in);
    ASSERT_LE(std::fabs(out.acceleration[0] - a), 10.0 * kT * (1.0 + 1e-12)) << k;
    a = out.acceleration[0];
  }
  EXPECT_NEAR(lim.velocity()[0], 1.0, 1e-12);
}

TEST(JerkLimiter, NonFiniteInputGivesAFiniteOutputAndTheInvalidFlag) {
  const double nan = std::nan(""), jt = 40.0 * kT;
  auto lim = make(40.0);
  for (int k = 0; k < 40; ++k)
    (void)lim.step(lim.make_input(vec1(0.02 * k)));  // build up an acceleration
  ASSERT_GT(lim.acceleration()[0], 1.0);
  using Input = JerkLimiter<1>::Input;
  const std::vector<void (*)(Input&)> corrupt = {
      [](Input& in) { in.target[0] = std::nan(""); },
      [](Input& in) { in.target[0] = kInf; },
      [](Input& in) { in.target[0] = -kInf; },
      [](Input& in) { in.accel_lo[0] = std::nan(""); },
      [](Input& in) { in.accel_hi[0] = std::nan(""); },
      [](Input& in) { in.accel_lo[0] = kInf; },
      [](Input& in) { in.velocity_lo[0] = std::nan(""); },
      [](Input& in) { in.velocity_hi[0] = -kInf; },
      [](Input& in) { in.velocity_lo[0] = 1.0, in.velocity_hi[0] = 0.5; },
      [](Input& in) { in.accel_lo[0] = 1.0, in.accel_hi[0] = -1.0; },
      [](Input& in) { in.jerk[0] = std::nan(""); },
      [](Input& in) { in.jerk[0] = -40.0; },
  };
  for (std::size_t c = 0; c < corrupt.size(); ++c) {
    auto bad = lim;
    const double a0 = bad.acceleration()[0];
    for (int k = 0; k < 100; ++k) {
      Input in = bad.make_input(vec1(1.0));
      corrupt[c](in);
      const double a_prev = bad.acceleration()[0];
      const auto out = bad.step(in);
      ASSERT_TRUE(std::isfinite(out.velocity[0]) && std::isfinite(out.acceleration[0])) << c;
      ASSERT_TRUE(out.flags.invalid.test(0)) << c;
      ASSERT_EQ(out.flags.status(), Status::InvalidInput) << c;
      // a steps toward 0 within the jerk box, the velocity follows
      ASSERT_NEAR(out.acceleration[0], std::max(0.0, a0 - jt * (k + 1)), 1e-12) << c << " " << k;
      ASSERT_LE(std::fabs(out.acceleration[0] - a_prev), jt * (1.0 + 1e-12)) << c;
    }
    EXPECT_EQ(bad.acceleration()[0], 0.0) << c;
    // valid input again: back on target
    Vec<1> out{vec1(nan)};
    for (int k = 0; k < 2000; ++k) {
      const auto o = bad.step(bad.make_input(vec1(0.3)));
      ASSERT_FALSE(o.flags.invalid.any()) << c;
      out = o.velocity;
    }
    EXPECT_NEAR(out[0], 0.3, 1e-12) << c;
  }
  // extreme finite values never give a non-finite output
  auto ext = make(40.0);
  for (double target : {1e308, -1e308, 1e308, 0.0, -1e300}) {
    for (int k = 0; k < 10; ++k) {
      const auto out = ext.step(ext.make_input(vec1(target)));
      ASSERT_TRUE(std::isfinite(out.velocity[0]) && std::isfinite(out.acceleration[0]));
    }
  }
  for (double j : {1e-300, 1e300, std::numeric_limits<double>::denorm_min()}) {
    auto in = ext.make_input(vec1(1.0));
    in.jerk << j;
    const auto out = ext.step(in);
    ASSERT_TRUE(std::isfinite(out.velocity[0]) && std::isfinite(out.acceleration[0])) << j;
  }
}

TEST(JerkLimiter, StepDoesNotAllocate) {
  JerkLimiterParams<4> p;
  p.jerk_limit << 40.0, 40.0, 20.0, 0.0;
  auto lim = *JerkLimiter<4>::create(p, kT);
  std::vector<JerkLimiter<4>::Input> inputs;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    auto in = lim.make_input(Vec<4>(u(rng), u(rng), u(rng), u(rng)));
    in.velocity_hi.setConstant(0.5);
    if (k % 97 == 3) in.target[1] = std::nan("");
    inputs.push_back(in);
  }
  (void)lim.step(inputs[0]);  // warm up
  test::AllocationCounter counter;
  double sink = 0.0;
  for (int k = 0; k < 100000; ++k)
    sink += lim.step(inputs[static_cast<std::size_t>(k) % inputs.size()]).velocity[0];
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

// ---------------------------------------------------------------------------------------------
// property test: random targets, random bound changes

struct Sequence {
  double jerk{40.0};
  std::vector<double> target, a_lo, a_hi, v_lo, v_hi;
};

Sequence random_sequence(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto uni = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  Sequence s;
  s.jerk = 5.0 * std::pow(40.0, u01(rng));       // 5 to 200 m/s³
  const int kind = static_cast<int>(rng() % 5);  // steps, ramps, sines, noise, all of them
  const double noise = kind >= 3 ? uni(0.0, 0.05) : 0.0;
  const double amp1 = uni(0.0, 1.5), amp2 = uni(0.0, 0.3);
  const double f1 = 0.1 * std::pow(50.0, u01(rng)), f2 = 0.1 * std::pow(100.0, u01(rng));
  const double ph1 = uni(0.0, 6.3), ph2 = uni(0.0, 6.3);
  double level = 0.0, slope = 0.0, ramp = 0.0;
  const int a_mode = static_cast<int>(rng() % 3);  // none, fixed, changing
  const int v_mode = static_cast<int>(rng() % 3);
  double a_lo = -kInf, a_hi = kInf, v_lo = -kInf, v_hi = kInf;
  const auto draw_a = [&] {
    a_lo = -uni(0.3, 5.0);
    a_hi = uni(0.3, 5.0);
  };
  const auto draw_v = [&] {
    const double c = uni(-1.0, 1.0), w = uni(0.0, 1.2);
    v_lo = c - w;
    v_hi = c + w;
    if (u01(rng) < 0.3) v_lo = -kInf;
    if (u01(rng) < 0.3) v_hi = kInf;
  };
  if (a_mode > 0) draw_a();
  if (v_mode > 0) draw_v();
  for (int k = 0; k < n; ++k) {
    const double t = k * kT;
    double x = 0.0;
    if (kind == 0 || kind == 4) {
      if (u01(rng) < 0.01) level = uni(-1.5, 1.5);
      x += level;
    }
    if (kind == 1 || kind == 4) {
      if (u01(rng) < 0.01) slope = uni(-5.0, 5.0);
      ramp += slope * kT;
      if (std::fabs(ramp) > 2.0) slope = -slope;
      x += ramp;
    }
    if (kind == 2 || kind == 3 || kind == 4) {
      x += amp1 * std::sin(2.0 * kPi * f1 * t + ph1) + amp2 * std::sin(2.0 * kPi * f2 * t + ph2);
    }
    x += noise * gauss(rng);
    if (a_mode == 2 && u01(rng) < 0.005) draw_a();
    if (v_mode == 2 && u01(rng) < 0.005) draw_v();
    s.target.push_back(x);
    s.a_lo.push_back(a_lo);
    s.a_hi.push_back(a_hi);
    s.v_lo.push_back(v_lo);
    s.v_hi.push_back(v_hi);
  }
  return s;
}

int env_int(const char* name, int fallback) {
  const char* s = std::getenv(name);
  return s ? std::atoi(s) : fallback;
}

TEST(JerkLimiter, PropertyJerkNeverExceededBoundsHeldOutputFinite) {
  const int cases = env_int("IAD_JERK_CASES", 2000);
  const int steps = 2000;
  std::mt19937_64 rng(20240607);
  long long suspended_steps = 0, checked_steps = 0, jerk_active = 0;
  for (int c = 0; c < cases; ++c) {
    const Sequence s = random_sequence(rng, steps);
    const double jt = s.jerk * kT, unit = jt * kT;
    auto lim = make(s.jerk);
    // the state can still be kept within the bounds: the least ramp-down fits
    const auto v_feasible = [&](double v, double a, double lo, double hi) {
      const double tol = 1e-12 * (1.0 + std::fabs(v));
      return v <= hi + tol && v >= lo - tol &&
             v + unit * jerk_ramp_sum(std::max(0.0, a / jt - 1.0)) <= hi + tol &&
             v - unit * jerk_ramp_sum(std::max(0.0, -a / jt - 1.0)) >= lo - tol;
    };
    const auto a_feasible = [&](double a, double lo, double hi) {
      return a - jt <= hi && a + jt >= lo;
    };
    bool v_armed = true, a_armed = true;
    for (int k = 0; k < steps; ++k) {
      auto in = lim.make_input(vec1(s.target[k]));
      in.accel_lo << s.a_lo[k];
      in.accel_hi << s.a_hi[k];
      in.velocity_lo << s.v_lo[k];
      in.velocity_hi << s.v_hi[k];
      const double v = lim.velocity()[0], a_prev = lim.acceleration()[0];
      const bool changed = k > 0 && (s.a_lo[k] != s.a_lo[k - 1] || s.a_hi[k] != s.a_hi[k - 1] ||
                                     s.v_lo[k] != s.v_lo[k - 1] || s.v_hi[k] != s.v_hi[k - 1]);
      if (changed || k == 0) {
        // bounds that moved faster than the jerk allows suspend the bound checks
        if (!v_feasible(v, a_prev, s.v_lo[k], s.v_hi[k])) v_armed = false;
        if (!a_feasible(a_prev, s.a_lo[k], s.a_hi[k])) a_armed = false;
      }
      const auto out = lim.step(in);
      const double vn = out.velocity[0], a = out.acceleration[0];
      ASSERT_TRUE(std::isfinite(vn) && std::isfinite(a)) << c << " " << k;
      ASSERT_LE(std::fabs(a - a_prev), jt * (1.0 + 1e-12)) << "case " << c << " step " << k;
      ASSERT_FALSE(out.flags.invalid.any());
      if (out.jerk_limited.any()) ++jerk_active;
      if (v_armed) {
        const double tol = 1e-12 * (1.0 + std::fabs(vn));
        ASSERT_LE(vn, s.v_hi[k] + tol) << "case " << c << " step " << k;
        ASSERT_GE(vn, s.v_lo[k] - tol) << "case " << c << " step " << k;
      }
      if (a_armed && v_armed) {
        const double tol = 1e-12 * (1.0 + std::fabs(a));
        ASSERT_LE(a, s.a_hi[k] + tol) << "case " << c << " step " << k;
        ASSERT_GE(a, s.a_lo[k] - tol) << "case " << c << " step " << k;
      }
      (v_armed && a_armed ? checked_steps : suspended_steps) += 1;
      // re-armed once the state is back inside
      if (!v_armed && v_feasible(vn, a, s.v_lo[k], s.v_hi[k])) v_armed = true;
      if (!a_armed && a >= s.a_lo[k] && a <= s.a_hi[k]) a_armed = true;
    }
  }
  EXPECT_GT(checked_steps, 10 * suspended_steps);
  EXPECT_GT(jerk_active, checked_steps / 20);  // the cap was active often enough to matter
  RecordProperty("checked_steps", std::to_string(checked_steps));
  std::printf("[ property ] %d sequences x %d steps: %lld checked, %lld suspended, %lld capped\n",
              cases, steps, checked_steps, suspended_steps, jerk_active);
}

}  // namespace
}  // namespace iad

// restart: the named axes start again from the given velocity with no acceleration, the others
// keep theirs; every previous target becomes the velocity (as reset); no axis named: no change.
TEST(JerkLimiter, RestartTakesTheNamedAxesFromTheirVelocityAtRest) {
  iad::JerkLimiterParams<2> p;
  p.jerk_limit.setConstant(100.0);
  auto lim = *iad::JerkLimiter<2>::create(p, 0.002);
  lim.reset(iad::Vec<2>(0.3, -0.2), iad::Vec<2>(1.0, -1.0));
  lim.restart(iad::AxisMask{}, iad::Vec<2>(9.0, 9.0));
  EXPECT_EQ(lim.velocity(), iad::Vec<2>(0.3, -0.2));
  EXPECT_EQ(lim.acceleration(), iad::Vec<2>(1.0, -1.0));
  iad::AxisMask one;
  one.set(1);
  lim.restart(one, iad::Vec<2>(9.0, 0.5));
  EXPECT_EQ(lim.velocity(), iad::Vec<2>(0.3, 0.5));
  EXPECT_EQ(lim.acceleration(), iad::Vec<2>(1.0, 0.0));
  // to_rest: target 0 within ±a under the given jerk
  auto in = lim.make_input(iad::Vec<2>(0.3, 0.5));
  EXPECT_TRUE(in.capped(0));
  in.to_rest(1, 2.5, 50.0);
  EXPECT_EQ(in.target[1], 0.0);
  EXPECT_EQ(in.accel_lo[1], -2.5);
  EXPECT_EQ(in.accel_hi[1], 2.5);
  EXPECT_EQ(in.jerk[1], 50.0);
  EXPECT_EQ(in.target[0], 0.3);
  in.jerk[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(in.capped(0));
  in.jerk[0] = 0.0;
  EXPECT_FALSE(in.capped(0));
}
