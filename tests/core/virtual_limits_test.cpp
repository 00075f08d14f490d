#include "iad/core/virtual_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fixtures.hpp"
#include "iad/core/controller.hpp"

using iad::Vec;

namespace {

/// The paper's x axis alone (paper_controller_params()): its admittance, virtual bounds, margin
/// and model mass and Coulomb friction, the other settings one axis's defaults; the input bounds
/// wide, so that a start beyond a virtual bound is a valid position.
iad::ControllerParams<1> x_axis_with_limits() {
  const iad::ControllerParams<4> paper = iad::test::paper_params();
  const auto x = [](const Vec<4>& v) { return Vec<1>::Constant(v[0]); };
  iad::ControllerParams<1> p;
  p.admittance.mass = x(paper.admittance.mass);
  p.admittance.damping = x(paper.admittance.damping);
  p.input.position_min.setConstant(-1.0);
  p.input.position_max.setConstant(4.5);
  p.virtual_limits.enabled = true;
  p.virtual_limits.lower = x(paper.virtual_limits.lower);
  p.virtual_limits.upper = x(paper.virtual_limits.upper);
  p.virtual_limits.margin = x(paper.virtual_limits.margin);
  p.model.mass = x(paper.model.mass);
  p.model.coulomb = x(paper.model.coulomb);
  return p;
}

struct LimitRun {
  double x_max{-1e9}, x_min{1e9}, a_min{1e9}, a_max{-1e9};
  double v_end{0.0};
};

/// Drives the controller on an ideal device (position = reference) with a force sequence.
template <class ForceFn>
LimitRun drive(const iad::ControllerParams<1>& p, double x0, int steps, ForceFn force) {
  iad::test::IdealRig<1> rig(p, Vec<1>::Constant(x0));
  LimitRun r;
  for (int k = 0; k < steps; ++k) {
    const auto out = rig.step(Vec<1>::Constant(force(k)));
    r.x_max = std::max(r.x_max, out.position_reference[0]);
    r.x_min = std::min(r.x_min, out.position_reference[0]);
    r.a_min = std::min(r.a_min, out.acceleration_desired[0]);
    r.a_max = std::max(r.a_max, out.acceleration_desired[0]);
    r.v_end = out.velocity_desired[0];
  }
  return r;
}

}  // namespace

// docs/control_law.md#virtual-limits (C25): E is linear up to v_j²/a_b, then sqrt(2 a_b D - v_j²);
// C¹ at the junction
TEST(VirtualLimits, BrakingEnvelopeHandComputed) {
  iad::VirtualLimitsParams<1> p;
  p.enabled = true;
  p.lower.setConstant(0.0);
  p.upper.setConstant(3.3);
  const auto vl =
      *iad::VirtualLimits<1>::create(p, Vec<1>::Constant(3.0), Vec<1>::Constant(60.0), 0.002);
  const double ab = 0.8 * 3.0, vj = 0.1, d0 = vj * vj / ab;
  EXPECT_EQ(vl.envelope(0, -0.01), 0.0);
  EXPECT_NEAR(vl.envelope(0, 0.5 * d0), ab / vj * 0.5 * d0, 1e-12);
  EXPECT_NEAR(vl.envelope(0, 0.1), std::sqrt(2.0 * ab * 0.1 - vj * vj), 1e-12);
  EXPECT_NEAR(vl.envelope(0, d0), vj, 1e-12);
  const double h = 1e-7;
  EXPECT_NEAR((vl.envelope(0, d0 + h) - vl.envelope(0, d0 - h)) / (2 * h), ab / vj, 1e-3);
}

TEST(VirtualLimits, RejectsOverlappingBandsAndZeroApproachSpeed) {
  iad::VirtualLimitsParams<1> p;
  p.enabled = true;
  p.lower.setConstant(0.0);
  p.upper.setConstant(0.5);
  EXPECT_FALSE(
      iad::VirtualLimits<1>::create(p, Vec<1>::Constant(3.0), Vec<1>::Constant(60.0), 0.002));
  p.upper.setConstant(3.3);
  p.approach_speed.setZero();
  EXPECT_FALSE(
      iad::VirtualLimits<1>::create(p, Vec<1>::Constant(3.0), Vec<1>::Constant(60.0), 0.002));
}

// seeded property: for random force sequences up to 300 N the reference never crosses a bound
// (x_min + d_0, x_max - d_0) and the desired acceleration stays within [-a⁻, a⁻]
TEST(VirtualLimits, ReferenceNeverCrossesABoundForRandomForces) {
  const auto p = x_axis_with_limits();
  const double hi = p.virtual_limits.upper[0] - p.virtual_limits.margin[0];  // 3.3 - 0.06
  const double lo = p.virtual_limits.lower[0] + p.virtual_limits.margin[0];  // 0 + 0.06
  const double decel = p.acceleration.decel[0];                              // a⁻ 3 m/s²
  std::mt19937_64 rng(2012);
  for (int trial = 0; trial < 200; ++trial) {
    std::uniform_real_distribution<double> amp(-300.0, 300.0);
    std::uniform_int_distribution<int> hold(1, 1500);
    std::uniform_real_distribution<double> start(0.1, 3.2);
    std::vector<double> seq;
    while (seq.size() < 10000) {
      const double a = amp(rng);
      const int n = hold(rng);
      for (int i = 0; i < n; ++i)
        seq.push_back(a);
    }
    const LimitRun r =
        drive(p, start(rng), 10000, [&](int k) { return seq[static_cast<std::size_t>(k)]; });
    ASSERT_LE(r.x_max, hi) << "trial " << trial;
    ASSERT_GE(r.x_min, lo) << "trial " << trial;
    ASSERT_GE(r.a_min, -decel - 1e-9) << "trial " << trial;
    ASSERT_LE(r.a_max, decel + 1e-9) << "trial " << trial;
  }
}

// docs/control_law.md#virtual-limits scenarios: a sustained push toward the bound stops the
// reference inside it
TEST(VirtualLimits, SustainedPushesStopInsideTheMargin) {
  const auto p = x_axis_with_limits();
  const double hi = p.virtual_limits.upper[0] - p.virtual_limits.margin[0];  // 3.3 - 0.06
  for (double push : {40.0, 60.0, 150.0, 300.0}) {
    const LimitRun r = drive(p, 1.5, 10000, [&](int) { return push; });
    EXPECT_LE(r.x_max, hi) << push;
    EXPECT_GT(r.x_max, hi - 0.05) << push;  // it does get close: the band is not a wall
    EXPECT_NEAR(r.v_end, 0.0, 1e-3) << push;
  }
}

TEST(VirtualLimits, PullingAwayIsFree) {
  const auto p = x_axis_with_limits();
  const LimitRun toward = drive(p, 3.2, 2000, [](int) { return 100.0; });
  EXPECT_LE(toward.x_max, 3.24);
  const LimitRun away = drive(p, 3.2, 500, [](int) { return -100.0; });
  EXPECT_LT(away.x_min, 3.0);  // moved away, not held
}

TEST(VirtualLimits, EnabledBeyondALimitBlocksMotionTowardIt) {
  const auto p = x_axis_with_limits();
  const LimitRun r = drive(p, 3.4, 3000, [](int) { return 200.0; });
  EXPECT_LE(r.x_max, 3.4 + 1e-12);
}

// The envelope replanned with the jerk limiter's cap: a_b = 0.8 x 3 = 2.4 m/s², J = 100 m/s³,
// v_sat + δ = 0.93 m/s, so its reach is 1.01 S(0.93) + 1 mm with S(v) = v²/(2 a_b) + v a_b/(2 J)
// = 0.1913475 m: 0.1942610 m. Within it the bound is the speed that stops at the margin,
// S(v_+) = D (checked against the closed form, not the inverse the stage uses).
TEST(VirtualLimits, TheJerkEnvelopeBindsOnlyWithinItsReachAndStopsAtTheMargin) {
  iad::VirtualLimitsParams<1> p;
  p.enabled = true;
  p.lower.setConstant(0.0);
  p.upper.setConstant(3.3);
  auto vl = *iad::VirtualLimits<1>::create(p, Vec<1>::Constant(3.0), Vec<1>::Constant(60.0), 0.002,
                                           Vec<1>::Constant(0.93), Vec<1>::Constant(100.0));
  const double ab = 2.4, j = 100.0;
  const auto s = [&](double v) { return v * v / (2.0 * ab) + v * ab / (2.0 * j); };
  const double reach = 1.01 * s(0.93) + 1e-3;
  EXPECT_NEAR(reach, 0.194261, 1e-6);
  vl.reset(Vec<1>::Constant(1.65));  // mid-stroke: far from both bounds
  EXPECT_FALSE(vl.jerk_envelope().active.any());
  vl.reset(Vec<1>::Constant(3.24 - reach + 1e-6));  // just inside the reach of x_max - d_0
  auto e = vl.jerk_envelope();
  ASSERT_TRUE(e.active.test(0));
  EXPECT_NEAR(s(e.hi[0]), reach - 1e-6, 1e-12);
  EXPECT_LT(e.lo[0], -0.93);  // toward the far bound it does not bind below v_sat + δ
  vl.reset(Vec<1>::Constant(3.24 - reach - 1e-6));  // just outside
  EXPECT_FALSE(vl.jerk_envelope().active.any());
  vl.reset(Vec<1>::Constant(0.06 + 0.1));  // near x_min + d_0
  e = vl.jerk_envelope();
  ASSERT_TRUE(e.active.test(0));
  EXPECT_NEAR(s(-e.lo[0]), 0.1, 1e-12);
  vl.reset(Vec<1>::Constant(3.25));  // beyond the margin: no speed toward it
  EXPECT_EQ(vl.jerk_envelope().hi[0], 0.0);
}

TEST(VirtualLimits, NoJerkEnvelopeWithoutACapOrWithTheLimitsOff) {
  iad::VirtualLimitsParams<1> p;
  p.enabled = true;
  p.lower.setConstant(0.0);
  p.upper.setConstant(3.3);
  auto uncapped = *iad::VirtualLimits<1>::create(p, Vec<1>::Constant(3.0), Vec<1>::Constant(60.0),
                                                 0.002, Vec<1>::Constant(0.93), Vec<1>::Zero());
  uncapped.reset(Vec<1>::Constant(3.2));
  EXPECT_FALSE(uncapped.jerk_envelope().active.any());
  p.enabled = false;
  auto off = *iad::VirtualLimits<1>::create(p, Vec<1>::Constant(3.0), Vec<1>::Constant(60.0), 0.002,
                                            Vec<1>::Constant(0.93), Vec<1>::Constant(100.0));
  off.reset(Vec<1>::Constant(3.2));
  EXPECT_FALSE(off.jerk_envelope().active.any());
}
