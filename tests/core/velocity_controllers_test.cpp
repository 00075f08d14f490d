#include "iad/core/velocity_controllers.hpp"

#include <gtest/gtest.h>

#include <cmath>

using iad::Vec;

namespace {

iad::DecoupledAxesModel<1> axis_model(double m, double fv, double fc, double g = 0.0) {
  iad::DecoupledAxesParams<1> p;
  p.mass.setConstant(m);
  p.viscous.setConstant(fv);
  p.coulomb.setConstant(fc);
  p.gravity.setConstant(g);
  return *iad::DecoupledAxesModel<1>::create(p);
}

iad::VelocityControlInput<1> input(double vd, double ad, double vhat) {
  iad::VelocityControlInput<1> in;
  in.velocity_desired.setConstant(vd);
  in.acceleration_desired.setConstant(ad);
  in.velocity.setConstant(vhat);
  return in;
}

const Vec<1> kKf = Vec<1>::Constant(50.0);

}  // namespace

// paper eq. 9 with eq. 16, (C32) of docs/control_law.md#velocity-control, X axis of Table 1 in
// amperes (K_f = 50 N/A)
TEST(OpenLoop, Eq9HandComputed) {
  const auto model = axis_model(507.0, 369.0, 92.0);
  auto ctl = *iad::OpenLoopController<1>::create(kKf);
  const auto out = ctl.step(model, input(0.3, 0.5, 0.0));
  // (507*0.5 + 369*0.3 + 92*(1 - e^-30)) / 50
  const double expected = (253.5 + 110.7 + 92.0 * (1.0 - std::exp(-30.0))) / 50.0;
  EXPECT_NEAR(out.current[0], expected, 1e-12);
}

// docs/control_law.md#friction-compensation test vector: f_c = 1.84 A, α = 100 s/m
TEST(FrictionCompensation, Eq16TestVector) {
  const auto model = axis_model(1.0, 0.0, 1.84 * 50.0);
  auto ctl = *iad::OpenLoopController<1>::create(kKf);
  EXPECT_NEAR(ctl.step(model, input(0.005, 0.0, 0.0)).current[0] - 0.005 / 50.0 * 0.0, 0.723984,
              1e-6);
  EXPECT_NEAR(ctl.step(model, input(0.01, 0.0, 0.0)).current[0], 1.163102, 1e-6);
  EXPECT_NEAR(ctl.step(model, input(-0.02, 0.0, 0.0)).current[0], -1.590983, 1e-6);
  EXPECT_EQ(ctl.step(model, input(0.0, 0.0, 0.0)).current[0], 0.0);
}

// paper eq. 10, docs/control_law.md#velocity-control (C34): u = K_P e + K_D Δe/T + K_I T Σe
TEST(Pid, Eq10HandComputed) {
  iad::PidParams<1> p;
  p.kp.setConstant(50.0);
  p.ki.setConstant(100.0);
  p.kd.setConstant(0.5);
  const auto model = axis_model(507.0, 369.0, 92.0);
  auto ctl = *iad::PidController<1>::create(p, kKf, Vec<1>::Constant(30.0), 0.002);
  ctl.reset(model, Vec<1>::Zero());
  const auto u1 = ctl.step(model, input(0.2, 0.0, 0.1));  // e = 0.1; no derivative kick
  EXPECT_NEAR(u1.current[0], 50.0 * 0.1 + 100.0 * 0.002 * 0.1, 1e-12);
  const auto u2 = ctl.step(model, input(0.2, 0.0, 0.15));  // e = 0.05
  EXPECT_NEAR(u2.current[0], 50.0 * 0.05 + 0.5 * (0.05 - 0.1) / 0.002 + 100.0 * 0.002 * 0.15,
              1e-12);
}

TEST(Pid, IntegralFrozenWhileSaturated) {
  iad::PidParams<1> p;
  p.kp.setConstant(50.0);
  p.ki.setConstant(1000.0);
  const auto model = axis_model(507.0, 0.0, 0.0);
  auto ctl = *iad::PidController<1>::create(p, kKf, Vec<1>::Constant(30.0), 0.002);
  ctl.reset(model, Vec<1>::Zero());
  for (int k = 0; k < 1000; ++k)
    (void)ctl.step(model, input(1.0, 0.0, 0.0));  // u = 50 > 30
  // without anti-windup the integral would be 2 s * 1 m/s; it stops where the clamp binds
  EXPECT_LT(ctl.integral()[0] * 1000.0 + 50.0, 30.0 + 1000.0 * 0.002 + 1e-9 + 50.0);
  const auto out = ctl.step(model, input(1.0, 0.0, 0.0));
  EXPECT_TRUE(out.flags.limited.test(0));
}

TEST(Pid, NanMeasuredVelocityGivesNoFeedbackAndInvalid) {
  iad::PidParams<1> p;
  const auto model = axis_model(507.0, 0.0, 0.0);
  auto ctl = *iad::PidController<1>::create(p, kKf, Vec<1>::Constant(30.0), 0.002);
  ctl.reset(model, Vec<1>::Zero());
  const auto out = ctl.step(model, input(0.2, 0.0, std::nan("")));
  EXPECT_TRUE(std::isfinite(out.current[0]));
  EXPECT_EQ(out.current[0], 0.0);
  EXPECT_TRUE(out.flags.invalid.test(0));
}

// paper eqs. 14-16, docs/control_law.md#velocity-control (C36)-(C37) with the low-pass off:
// exact value
TEST(ComputedTorque, Eq40And41HandComputed) {
  iad::ComputedTorqueParams<1> p;
  p.feedback_gain.setConstant(40.0);
  p.beta_inertia.setConstant(0.9);
  p.beta_friction.setConstant(0.9);
  p.model_lowpass_hz.setZero();
  const auto model = axis_model(507.0, 369.0, 92.0);
  auto ctl = *iad::ComputedTorqueController<1>::create(p, kKf, 0.002);
  ctl.reset(model, Vec<1>::Zero());
  const auto out = ctl.step(model, input(0.3, 0.5, 0.25));
  const double ff =
      (0.9 * 507.0 * 0.5 + 0.9 * (369.0 * 0.3 + 92.0 * (1.0 - std::exp(-30.0)))) / 50.0;
  EXPECT_NEAR(out.feedforward[0], ff, 1e-12);
  EXPECT_NEAR(out.current[0], ff + 40.0 * 0.05, 1e-12);
}

// the low-pass acts on the model part only: a step of a_d reaches the output through LP2,
// a step of the velocity error at once
TEST(ComputedTorque, LowpassFiltersOnlyTheModelPart) {
  iad::ComputedTorqueParams<1> p;
  p.model_lowpass_hz.setConstant(10.0);
  const auto model = axis_model(507.0, 0.0, 0.0);
  auto ctl = *iad::ComputedTorqueController<1>::create(p, kKf, 0.002);
  ctl.reset(model, Vec<1>::Zero());
  const auto first = ctl.step(model, input(0.0, 1.0, -0.1));
  const double full_ff = 0.9 * 507.0 / 50.0;
  EXPECT_LT(first.feedforward[0], 0.1 * full_ff);
  EXPECT_NEAR(first.current[0] - first.feedforward[0], 40.0 * 0.1, 1e-12);
  iad::VelocityControlOutput<1> out;
  for (int k = 0; k < 500; ++k)
    out = ctl.step(model, input(0.0, 1.0, 0.0));
  EXPECT_NEAR(out.feedforward[0], full_ff, 1e-9);  // unit DC gain
}

TEST(ComputedTorque, GravityCompensationHoldsAVerticalAxisAtRest) {
  iad::ComputedTorqueParams<1> p;
  const auto model = axis_model(150.0, 0.0, 0.0, 9.81);
  auto ctl = *iad::ComputedTorqueController<1>::create(p, Vec<1>::Constant(150.0), 0.002);
  ctl.reset(model, Vec<1>::Zero());
  const auto out = ctl.step(model, input(0.0, 0.0, 0.0));
  EXPECT_NEAR(out.current[0], 150.0 * 9.81 / 150.0, 1e-9);  // reset puts LP2 at rest at g
}

TEST(VelocityControllers, RejectNegativeGainsAndBadBeta) {
  iad::PidParams<1> p;
  p.kp.setConstant(-1.0);
  EXPECT_FALSE(iad::PidController<1>::create(p, kKf, Vec<1>::Constant(30.0), 0.002));
  iad::ComputedTorqueParams<1> c;
  c.beta_inertia.setConstant(3.0);
  EXPECT_FALSE(iad::ComputedTorqueController<1>::create(c, kKf, 0.002));
  c = {};
  c.model_lowpass_hz.setConstant(300.0);  // above Nyquist at 500 Hz
  EXPECT_FALSE(iad::ComputedTorqueController<1>::create(c, kKf, 0.002));
}
