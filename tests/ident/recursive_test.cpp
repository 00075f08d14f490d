#include "iad/ident/recursive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "iad/ident/least_squares.hpp"
#include "no_alloc.hpp"

namespace iad::ident {
namespace {

TEST(Rls, EqualsBatchLeastSquaresWithoutForgetting) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 2000;
  Regressor phi(n, 3);
  Eigen::VectorXd y(n);
  const Vec<3> theta(1.5, -0.7, 0.3);
  for (int k = 0; k < n; ++k) {
    phi.row(k) = Vec<3>(g(rng), g(rng), g(rng) > 0 ? 1.0 : -1.0).transpose();
    y[k] = phi.row(k).dot(theta) + 0.05 * g(rng);
  }
  auto rls = *Rls<3>::create({});
  for (int k = 0; k < n; ++k)
    EXPECT_TRUE(rls.update(phi.row(k).transpose(), y[k]).updated);
  const auto ls = *least_squares(phi, y);
  EXPECT_TRUE(rls.theta().isApprox(ls.theta, 1e-5)) << rls.theta().transpose();
  EXPECT_TRUE(rls.covariance().isApprox(rls.covariance().transpose(), 1e-14));
}

TEST(Rls, ForgettingTracksAParameterChange) {
  auto rls = *Rls<3>::create({0.995, 1e4, 0.0});
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 4000; ++k) {
    const Vec<3> phi(g(rng), g(rng), 1.0);
    const Vec<3> theta = k < 2000 ? Vec<3>(1.0, 2.0, 3.0) : Vec<3>(1.5, 2.0, 3.0);
    (void)rls.update(phi, phi.dot(theta));
  }
  EXPECT_NEAR(rls.theta()[0], 1.5, 1e-3);
}

TEST(Rls, RejectsBadParamsAndNonFiniteInput) {
  EXPECT_FALSE(Rls<3>::create({0.0, 1e4, 0.0}));
  EXPECT_FALSE(Rls<3>::create({1.0, -1.0, 0.0}));
  EXPECT_FALSE((Aml<3, 2>::create({1.1, 1e4, 0.0})));
  auto rls = *Rls<3>::create({});
  const auto r = rls.update(Vec<3>(NAN, 0.0, 1.0), 1.0);
  EXPECT_EQ(r.status, Status::InvalidInput);
  EXPECT_FALSE(r.updated);
  EXPECT_TRUE(rls.theta().allFinite());
  auto aml = *Aml<3, 2>::create({});
  EXPECT_EQ(aml.update(Vec<3>(1.0, 0.0, 1.0), INFINITY).status, Status::InvalidInput);
  EXPECT_TRUE(aml.extended_theta().allFinite());
}

TEST(Rls, FreezesBelowMinimumGain) {
  auto rls = *Rls<3>::create({1.0, 1e4, 1e-3});
  const auto r = rls.update(Vec<3>::Zero(), 1.0);
  EXPECT_FALSE(r.updated);
  EXPECT_EQ(r.status, Status::Ok);
}

// ARMAX y[k] = a y[k-1] + b u[k] + d + e[k], e[k] = eta[k] + c1 eta[k-1] + c2 eta[k-2]:
// the lagged output is correlated with the coloured noise, so least squares is biased, while
// extended least squares (AML) models the MA part and is not.
TEST(Aml, LessBiasedThanLeastSquaresUnderColouredNoise) {
  const double a = 0.8, b = 1.0, d = 0.5, c1 = 0.9, c2 = 0.4;
  double ls_err = 0.0, aml_err = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    const int n = 20000;
    Regressor phi(n, 3);
    Eigen::VectorXd y(n);
    double y_prev = 0.0, eta1 = 0.0, eta2 = 0.0;
    for (int k = 0; k < n; ++k) {
      const double u = g(rng), eta = g(rng);
      phi.row(k) = Vec<3>(y_prev, u, 1.0).transpose();
      y[k] = a * y_prev + b * u + d + eta + c1 * eta1 + c2 * eta2;
      eta2 = eta1;
      eta1 = eta;
      y_prev = y[k];
    }
    const Vec<3> truth(a, b, d);
    const auto ls = *least_squares(phi, y);
    auto aml = *Aml<3, 2>::create({});
    for (int pass = 0; pass < 2; ++pass) {
      if (pass > 0) aml.reset_covariance();
      for (int k = 0; k < n; ++k)
        (void)aml.update(phi.row(k).transpose(), y[k]);
    }
    ls_err += std::abs(ls.theta[0] - a);
    aml_err += std::abs(aml.theta()[0] - a);
    EXPECT_LT(std::abs(aml.theta()[0] - a), 0.02) << seed;
    EXPECT_GT(std::abs(ls.theta[0] - a), 0.05) << seed;  // LS visibly biased
    EXPECT_NEAR(aml.noise()[0], c1, 0.05) << seed;
    EXPECT_NEAR(aml.noise()[1], c2, 0.05) << seed;
    (void)truth;
  }
  EXPECT_LT(aml_err, 0.2 * ls_err);
}

TEST(Recursive, OnlineUpdatesDoNotAllocate) {
  auto rls = *Rls<3>::create({0.999, 1e4, 1e-9});
  auto aml = *Aml<3, 2>::create({0.999, 1e4, 1e-9});
  const Vec<3> phi(0.3, -0.2, -1.0);
  (void)rls.update(phi, 1.0);  // warm up
  (void)aml.update(phi, 1.0);
  double sum = 0.0;
  {
    iad::test::AllocationCounter counter;
    for (int k = 0; k < 1000; ++k) {
      const Vec<3> p(std::sin(0.01 * k), std::cos(0.02 * k), k % 50 < 25 ? 1.0 : -1.0);
      sum += rls.update(p, 0.5 * p[0] + p[2]).prediction_error;
      sum += aml.update(p, 0.5 * p[0] + p[2]).prediction_error;
    }
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(std::isfinite(sum));
  static_assert(noexcept(rls.update(phi, 1.0)));
  static_assert(noexcept(aml.update(phi, 1.0)));
}

}  // namespace
}  // namespace iad::ident
