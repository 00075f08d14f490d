// VariableAdmittance<N>: the damping from the operator's intent
// (docs/control_law.md#variable-admittance), against hand-computed periods, its validation, and the
// controller with it on.
#include "iad/core/variable_admittance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "fixtures.hpp"
#include "iad/core/controller.hpp"

using iad::Vec;

namespace {

constexpr double kT = 0.002;

// one axis, c_0 = 60, c_min 20, c_max 120, α_acc 80, α_dec 120, v_db 0.005, ċ_max 500
iad::VariableAdmittanceParams<1> one_axis() {
  iad::VariableAdmittanceParams<1> p;
  p.enabled = true;
  p.damping_min << 20.0;
  p.damping_max << 120.0;
  p.accel_gain << 80.0;
  p.decel_gain << 120.0;
  p.speed_deadband << 0.005;
  p.damping_rate << 500.0;
  return p;
}

Vec<1> v1(double x) {
  Vec<1> v;
  v << x;
  return v;
}

iad::VariableAdmittance<1> make(const iad::VariableAdmittanceParams<1>& p, double v0) {
  auto va = iad::VariableAdmittance<1>::create(p, v1(60.0), kT);
  EXPECT_TRUE(va) << va.error().message;
  va->reset(v1(v0));
  return std::move(*va);
}

}  // namespace

// v 0.100 -> 0.101 m/s in 2 ms: a = 0.5 m/s² along v; c* = max(20, 60 - 80·0.5) = 20; the rate
// bound allows 500·0.002 = 1 N·s/m: c = 59
TEST(VariableAdmittance, AcceleratingLowersTheDampingAtTheRateBound) {
  auto va = make(one_axis(), 0.100);
  const auto out = va.step(v1(0.101));
  EXPECT_NEAR(out.acceleration[0], 0.5, 1e-9);
  EXPECT_TRUE(out.accelerating.test(0));
  EXPECT_FALSE(out.decelerating.test(0));
  EXPECT_TRUE(out.rate_limited.test(0));
  EXPECT_NEAR(out.damping[0], 59.0, 1e-9);
}

// without the rate bound binding (ċ_max 1e6): a = 0.25 m/s², c = 60 - 80·0.25 = 40
TEST(VariableAdmittance, AcceleratingGivesC0MinusGainTimesAcceleration) {
  auto p = one_axis();
  p.damping_rate << 1e6;
  auto va = make(p, -0.100);
  const auto out = va.step(v1(-0.1005));  // speeding up toward -x: v a > 0
  EXPECT_NEAR(out.acceleration[0], -0.25, 1e-9);
  EXPECT_TRUE(out.accelerating.test(0));
  EXPECT_NEAR(out.damping[0], 40.0, 1e-9);
  // a larger acceleration stops at c_min
  const auto out2 = va.step(v1(-0.1025));  // a = -1 m/s²: 60 - 80 = -20 -> 20
  EXPECT_NEAR(out2.damping[0], 20.0, 1e-12);
}

// v 0.2 -> 0.1996: a = -0.2 m/s², slowing down: c = min(120, 60 + 120·0.2) = 84; at -1 m/s²,
// 180 -> c_max 120
TEST(VariableAdmittance, DeceleratingRaisesTheDampingUpToCMax) {
  auto p = one_axis();
  p.damping_rate << 1e6;
  auto va = make(p, 0.2);
  const auto out = va.step(v1(0.1996));
  EXPECT_NEAR(out.acceleration[0], -0.2, 1e-9);
  EXPECT_TRUE(out.decelerating.test(0));
  EXPECT_NEAR(out.damping[0], 84.0, 1e-9);
  const auto out2 = va.step(v1(0.1976));
  EXPECT_NEAR(out2.damping[0], 120.0, 1e-12);
}

// |v| <= v_db: c* = c_0 whatever the acceleration, reached at the rate bound
TEST(VariableAdmittance, InsideTheSpeedDeadbandTheDampingReturnsToC0) {
  auto va = make(one_axis(), 0.2);
  for (int k = 0; k < 10; ++k)
    (void)va.step(v1(0.2 + 0.001 * (k + 1)));  // a = 0.5: c falls by 1 per period
  EXPECT_NEAR(va.damping()[0], 50.0, 1e-9);
  const auto out = va.step(v1(0.004));  // inside the deadband, a huge deceleration
  EXPECT_FALSE(out.accelerating.test(0));
  EXPECT_FALSE(out.decelerating.test(0));
  EXPECT_NEAR(out.damping[0], 51.0, 1e-9);  // toward 60 by ċ_max T = 1
  for (int k = 0; k < 20; ++k)
    (void)va.step(v1(0.004));
  EXPECT_NEAR(va.damping()[0], 60.0, 1e-12);
}

// the rate bound: |c[k] - c[k-1]| <= ċ_max T, however the intent jumps
TEST(VariableAdmittance, TheDampingNeverChangesFasterThanTheRateBound) {
  auto p = one_axis();
  p.damping_rate << 250.0;  // 0.5 N·s/m per period
  auto va = make(p, 0.0);
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> v(-0.7, 0.7);
  double c_prev = va.damping()[0];
  for (int k = 0; k < 20000; ++k) {
    const auto out = va.step(v1(v(rng)));
    ASSERT_LE(std::fabs(out.damping[0] - c_prev), 0.5 + 1e-12) << k;
    ASSERT_GE(out.damping[0], 20.0);
    ASSERT_LE(out.damping[0], 120.0);
    c_prev = out.damping[0];
  }
}

TEST(VariableAdmittance, NonFiniteVelocityGivesTheNominalDampingAndTheInvalidFlag) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    auto va = make(one_axis(), 0.1);
    (void)va.step(v1(0.102));
    const auto out = va.step(v1(bad));
    EXPECT_TRUE(out.flags.invalid.test(0));
    EXPECT_EQ(out.damping[0], 60.0);
    EXPECT_TRUE(std::isfinite(out.acceleration[0]));
    const auto next = va.step(v1(0.1));  // starts anew from 0: a = 50, still finite
    EXPECT_TRUE(std::isfinite(next.damping[0]));
    EXPECT_FALSE(next.flags.invalid.test(0));
  }
}

TEST(VariableAdmittance, CreateRejectsUnstableOrMeaninglessSettings) {
  const double nan = std::nan("");
  auto rejects = [](iad::VariableAdmittanceParams<1> p, double c0, const char* key) {
    auto va = iad::VariableAdmittance<1>::create(p, v1(c0), kT);
    ASSERT_FALSE(va) << key;
    EXPECT_NE(va.error().message.find(key), std::string::npos) << va.error().message;
  };
  auto p = one_axis();
  p.damping_min << 0.0;  // c_min <= 0: the model would no longer dissipate
  rejects(p, 60.0, "damping_min");
  p = one_axis();
  p.damping_min << -5.0;
  rejects(p, 60.0, "damping_min");
  p = one_axis();
  p.damping_max << 50.0;  // c_max < c_0
  rejects(p, 60.0, "damping_max");
  p = one_axis();
  rejects(p, 10.0, "damping_min");  // c_min > c_0
  p = one_axis();
  p.accel_gain << -1.0;
  rejects(p, 60.0, "accel_gain");
  p = one_axis();
  p.decel_gain << nan;
  rejects(p, 60.0, "decel_gain");
  p = one_axis();
  p.accel_gain << std::numeric_limits<double>::infinity();
  rejects(p, 60.0, "accel_gain");
  p = one_axis();
  p.damping_rate << 0.0;
  rejects(p, 60.0, "damping_rate");
  p = one_axis();
  p.damping_rate << nan;
  rejects(p, 60.0, "damping_rate");
  p = one_axis();
  p.speed_deadband << nan;
  rejects(p, 60.0, "speed_deadband");
  // and the controller rejects them through its config path, naming the section
  auto cp = iad::test::paper_params();
  cp.variable_admittance.enabled = true;
  cp.variable_admittance.damping_max[1] = 30.0;
  auto c = iad::Controller<4>::create(cp);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("variable_admittance.damping_max[1]"), std::string::npos)
      << c.error().message;
  // off, the settings are not looked at
  cp.variable_admittance.enabled = false;
  EXPECT_TRUE(iad::Controller<4>::create(cp));
}

// c = c_k + (c_va - c_0) s: c_va outside the bands, c_lim at a bound, within the bounds between
TEST(VariableAdmittance, CombinedWithTheVirtualLimitsTheBoundKeepsItsDamping) {
  const Vec<1> c0 = v1(60.0), clim = v1(360.0);
  EXPECT_DOUBLE_EQ(iad::combine_damping(v1(20.0), c0, c0, clim)[0], 20.0);
  EXPECT_DOUBLE_EQ(iad::combine_damping(v1(120.0), c0, c0, clim)[0], 120.0);
  EXPECT_DOUBLE_EQ(iad::combine_damping(v1(20.0), clim, c0, clim)[0], 360.0);
  // halfway: c_k 210, s = 0.5: 210 - 20 = 190
  EXPECT_DOUBLE_EQ(iad::combine_damping(v1(20.0), v1(210.0), c0, clim)[0], 190.0);
  for (double ck = 60.0; ck <= 360.0; ck += 7.5) {
    for (double cva : {20.0, 60.0, 120.0}) {
      const double c = iad::combine_damping(v1(cva), v1(ck), c0, clim)[0];
      EXPECT_GE(c, 20.0 - 1e-12);
      EXPECT_LE(c, 360.0 + 1e-12);
    }
  }
}

// the controller with the stage on, random pushes held for random times: v_d within v_sat,
// a_d within the acceleration interval, the jerk within the cap, finite outputs, the damping in
// [c_min, c_max]
TEST(VariableAdmittance, ControllerWithItNeverExceedsTheVelocityAccelerationAndJerkLimits) {
  for (auto type : {iad::ControllerType::Pid, iad::ControllerType::ComputedTorque}) {
    auto p = iad::test::paper_params(type);
    p.variable_admittance.enabled = true;
    p.virtual_limits = {};  // the ideal device wanders freely
    p.safety = {};
    p.safety.speed_limit = 1.1 * p.saturation.limit;
    p.input.position_min.setConstant(-1e3);
    p.input.position_max.setConstant(1e3);
    p.input.force_max.setConstant(500.0);
    p.input.acceleration_max.setZero();  // off: 500 N·m on theta is not the device's
    iad::test::IdealRig<4> rig(p, Vec<4>(1.6, 1.0, 0.26, 0.0));
    const auto& c = rig.c;
    const auto acc = *iad::AccelerationLimits<4>::create(p.acceleration);
    std::mt19937_64 rng(2012);
    std::uniform_real_distribution<double> force(-300.0, 300.0);
    std::uniform_int_distribution<int> hold(1, 600);
    Vec<4> push = Vec<4>::Zero();
    int left = 0;
    Vec<4> a_prev = Vec<4>::Zero();
    bool normal_prev = true;
    iad::AxisMask leaving;  // in a stop ramp, or coming back from one
    double excess = 0.0;    // the largest a_d beyond the interval [m/s²]
    long capped = 0;        // samples checked against the operator's jerk cap
    Vec<4> lowest = p.admittance.damping, highest = p.admittance.damping;
    for (int k = 0; k < 50000; ++k) {
      if (left-- <= 0) {
        for (int i = 0; i < 4; ++i)
          push[i] = force(rng);
        push[3] *= 0.1;                  // θ's torque range is a tenth of the force's
        if (k % 7 == 0) push.setZero();  // let go now and then: the stops
        left = hold(rng);
      }
      const Vec<4> vd_prev = c.admittance_velocity();
      const auto interval = acc.interval(vd_prev);
      const auto out = rig.step(push);
      ASSERT_TRUE(out.current.allFinite() && out.velocity_desired.allFinite() &&
                  out.acceleration_desired.allFinite() && out.position_reference.allFinite());
      ASSERT_FALSE(out.safety.any_latched()) << k << " " << iad::to_string(out.safety.first);
      const Vec<4>& cv = c.variable_damping();
      for (int i = 0; i < 4; ++i) {
        ASSERT_LE(std::fabs(out.velocity_desired[i]), p.saturation.limit[i] + 1e-12) << k;
        if (k > 0) {
          // the operator's limits: eq. 17's interval and the jerk cap; once let go (hands-off,
          // SS2) the stop ramp's: ±stop_deceleration and the stop jerk
          // (and after the ramp, until the jerk limiter has brought a_d back into the interval)
          // the jerk cap follows an interval that moves with v_s, at most one jerk step J T
          // behind it (so with the stage off too; controller_test's interval property runs
          // without the cap)
          const double a = out.acceleration_desired[i];
          const double lag = p.jerk.jerk_limit[i] * p.period + 1e-9;
          const bool inside =
              a >= std::min(0.0, interval.lo[i]) - lag && a <= std::max(0.0, interval.hi[i]) + lag;

          if (out.safety.mode != iad::SafetyMode::Normal) {
            leaving.set(i);
          } else if (inside) {
            leaving.bits &= ~(1u << i);
          }
          const bool ramp = leaving.test(i) || !normal_prev;
          if (ramp) {
            ASSERT_LE(std::fabs(a), p.stop_deceleration(i) + 1e-9) << k;
          } else {
            excess = std::max(excess, std::max(std::min(0.0, interval.lo[i]) - a,
                                               a - std::max(0.0, interval.hi[i])));
            ASSERT_TRUE(inside) << k << " axis " << i << ": " << a << " outside [" << interval.lo[i]
                                << ", " << interval.hi[i] << "]";
          }
          const double cap =
              ramp ? std::max(p.jerk.jerk_limit[i], p.safety.stop_jerk[i]) : p.jerk.jerk_limit[i];
          const double jerk = std::fabs(out.acceleration_desired[i] - a_prev[i]) / p.period;
          ASSERT_LE(jerk, cap * (1.0 + 1e-9) + 1e-9) << k << " axis " << i;
          if (!ramp) ++capped;
        }
        ASSERT_GE(cv[i], p.variable_admittance.damping_min[i] - 1e-12);
        ASSERT_LE(cv[i], p.variable_admittance.damping_max[i] + 1e-12);
        lowest[i] = std::min(lowest[i], cv[i]);
        highest[i] = std::max(highest[i], cv[i]);
      }
      a_prev = out.acceleration_desired;
      normal_prev = out.safety.mode == iad::SafetyMode::Normal;
    }
    EXPECT_GT(capped, 100000);
    std::printf("largest a_d beyond eq. 17's interval: %.4g m/s²\n",
                excess);  // most of the run is the operator's, not a stop's
    // the law did act: the damping went well below and above c_0 on x
    EXPECT_LT(lowest[0], 0.5 * p.admittance.damping[0]);
    EXPECT_GT(highest[0], 1.5 * p.admittance.damping[0]);
  }
}
