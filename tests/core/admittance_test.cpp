#include "iad/core/admittance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace iad {
namespace {

constexpr double kT = 0.002;

Admittance<1> paper_admittance() {
  AdmittanceParams<1> p;
  p.mass << 36.0;
  p.damping << 60.0;
  return *Admittance<1>::create(p, kT);
}

TEST(Admittance, StepResponseMatchesAlgorithmsVector) {
  // docs/control_law.md#the-admittance: 60 N from rest, 500 samples -> 0.811124397 m/s
  auto adm = paper_admittance();
  Vec<1> f;
  f << 60.0;
  for (int k = 0; k < 500; ++k)
    (void)adm.step(f);
  EXPECT_NEAR(adm.velocity()[0], 0.811124397, 1e-9);
  EXPECT_NEAR(adm.velocity()[0], 1.0 - std::exp(-1.0 / 0.6), 1e-14);
}

TEST(Admittance, EqualsExactZohRecursion) {
  // (C7)-(C8) reproduce v[k+1] = r v[k] + (1 - r) f/c exactly (1e-12) for a varying force
  auto adm = paper_admittance();
  const double r = std::exp(-60.0 * kT / 36.0);
  EXPECT_NEAR(r, 0.9966722161, 1e-10);
  double v = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double f = 70.0 * std::sin(2.0 * M_PI * 0.4 * k * kT) + 10.0 * std::cos(0.01 * k);
    Vec<1> fv;
    fv << f;
    (void)adm.step(fv);
    v = r * v + (1.0 - r) * f / 60.0;
    ASSERT_NEAR(adm.velocity()[0], v, 1e-12) << "k=" << k;
  }
}

TEST(Admittance, StepResponseEqualsContinuousSolutionAtSamples) {
  // with a constant force the ZOH solution is the continuous one at t_k, for any m, c
  for (double m : {5.0, 36.0, 400.0}) {
    for (double c : {1.0, 60.0, 900.0}) {
      AdmittanceParams<1> p;
      p.mass << m;
      p.damping << c;
      auto adm = *Admittance<1>::create(p, kT);
      Vec<1> f;
      f << 45.0;
      for (int k = 1; k <= 2000; ++k) {
        (void)adm.step(f);
        const double exact = 45.0 / c * (1.0 - std::exp(-c / m * k * kT));
        ASSERT_NEAR(adm.velocity()[0], exact, 1e-12 * (1.0 + std::fabs(exact))) << m << " " << c;
      }
    }
  }
}

TEST(Admittance, ZeroDampingIntegratesForceOverMass) {
  AdmittanceParams<1> p;
  p.mass << 36.0;
  p.damping << 0.0;
  auto adm = *Admittance<1>::create(p, kT);
  Vec<1> f;
  f << 72.0;
  const auto out = adm.step(f);
  EXPECT_DOUBLE_EQ(out.accel_free[0], 2.0);
  EXPECT_DOUBLE_EQ(adm.velocity()[0], 2.0 * kT);
}

TEST(Admittance, FreeAccelerationUsesZohFactor) {
  // φ(cT/m) c/m = (1 - r)/T = 1.663892 1/s (docs/control_law.md#the-admittance)
  auto adm = paper_admittance();
  Vec<1> f;
  f << 60.0;
  const auto out = adm.step(f);
  EXPECT_NEAR(out.accel_free[0] / 1.0, 1.663892, 1e-6);  // (f - c*0)/m * φ with f/c = 1
}

TEST(Admittance, ZohFactorSeriesMatchesClosedForm) {
  for (double z : {0.0, 1e-9, 1e-6, 9e-6, 1.1e-5, 1e-3, 0.1, 1.0, 10.0}) {
    const double ref = z == 0.0 ? 1.0 : -std::expm1(-z) / z;
    EXPECT_NEAR(zoh_factor(z), ref, 1e-15) << z;
  }
}

TEST(Admittance, ClampsAccelerationAndVelocityToInterval) {
  auto adm = paper_admittance();
  auto in = adm.make_input(Vec<1>::Constant(300.0));
  in.accel_lo << -3.0;
  in.accel_hi << 2.0;
  const auto out = adm.step(in);
  EXPECT_TRUE(out.accel_limited.test(0));
  EXPECT_DOUBLE_EQ(out.accel[0], 2.0);
  in.velocity_hi << 0.003;
  for (int k = 0; k < 10; ++k)
    (void)adm.step(in);
  EXPECT_DOUBLE_EQ(adm.velocity()[0], 0.003);
}

TEST(Admittance, NonFiniteForceCountsAsZeroAndIsReported) {
  auto adm = paper_admittance();
  Vec<1> f;
  f << 60.0;
  for (int k = 0; k < 100; ++k)
    (void)adm.step(f);
  const double v = adm.velocity()[0];
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    auto a = adm;
    Vec<1> fb;
    fb << bad;
    const auto out = a.step(fb);
    EXPECT_EQ(out.flags.status(), Status::InvalidInput);
    EXPECT_TRUE(std::isfinite(out.velocity[0]));
    EXPECT_LT(out.velocity[0], v);  // decays as with zero force
  }
}

TEST(Admittance, RejectsNonPositiveMass) {
  AdmittanceParams<1> p;
  p.mass << 0.0;
  const auto a = Admittance<1>::create(p, kT);
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("mass[0]: must be > 0"), std::string::npos) << a.error().message;
  p.mass << 1.0;
  p.damping << -1.0;
  EXPECT_FALSE(Admittance<1>::create(p, kT));
}

}  // namespace
}  // namespace iad
