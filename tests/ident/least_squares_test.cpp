#include "iad/ident/least_squares.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <random>

namespace iad::ident {
namespace {

TEST(AxisRegressor, UsesPlusSignOfVelocity) {
  EXPECT_EQ(axis_regressor(0.5, 2.0), Vec<3>(2.0, 0.5, 1.0));
  EXPECT_EQ(axis_regressor(-0.5, 2.0), Vec<3>(2.0, -0.5, -1.0));
  EXPECT_EQ(axis_regressor(0.0, 1.0), Vec<3>(1.0, 0.0, 0.0));  // sign(0) = 0
}

TEST(LeastSquares, ExactOnConsistentDataWithScalesAndCondition) {
  // hand-sized regressor: columns of very different scales
  Regressor phi(4, 3);
  phi << 100.0, 0.1, 1.0,  //
      -100.0, 0.2, 1.0,    //
      50.0, -0.1, -1.0,    //
      -50.0, -0.3, -1.0;
  const Vec<3> theta(0.02, 3.0, 0.5);
  const Eigen::VectorXd y = phi * theta;
  const auto fit = *least_squares(phi, y);
  EXPECT_TRUE(fit.theta.isApprox(theta, 1e-12));
  EXPECT_NEAR(fit.sigma, 0.0, 1e-12);
  const Vec<3> s = column_scales(phi);
  EXPECT_NEAR(s[0], std::sqrt((1e4 + 1e4 + 2500 + 2500) / 4.0), 1e-12);
  EXPECT_NEAR(s[2], 1.0, 1e-15);
  const Regressor phi_n = phi * s.cwiseInverse().asDiagonal();
  EXPECT_NEAR(fit.condition_number, condition_number(phi_n), 1e-9);
  EXPECT_NEAR(fit.condition_number_raw, condition_number(phi), 1e-6);
  EXPECT_GT(fit.condition_number_raw, 100.0 * fit.condition_number);
}

TEST(LeastSquares, BlockedQrEqualsDirectSolveOnManyBlocks) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 5000;  // ten blocks, the last one partial
  Regressor phi(n, 3);
  Eigen::VectorXd y(n);
  for (int k = 0; k < n; ++k) {
    phi.row(k) = axis_regressor(0.5 * g(rng), 20.0 * g(rng)).transpose();
    y[k] = phi.row(k).dot(Vec<3>(10.0, 7.0, 1.8)) + 0.3 * g(rng);
  }
  const auto fit = *least_squares(phi, y);
  const Vec<3> direct = phi.colPivHouseholderQr().solve(y);
  EXPECT_TRUE(fit.theta.isApprox(direct, 1e-12)) << fit.theta.transpose();
  const double sigma = std::sqrt((y - phi * direct).squaredNorm() / (n - 3));
  EXPECT_NEAR(fit.sigma, sigma, 1e-12 * sigma);
  const Mat<3> cov = sigma * sigma * (phi.transpose() * phi).inverse();
  EXPECT_TRUE(fit.covariance.isApprox(cov, 1e-9));
}

TEST(LeastSquares, AnIllConditionedRegressorStaysAsAccurateAsAPivotedQr) {
  // the Gram (Cholesky QR) path serves cond(R) < 1e3, with a relative error of about
  // cond^2 1e-16; beyond, the Householder path, about cond 1e-16: on both sides of that
  // boundary the estimate matches a column-pivoted QR of the raw problem that closely
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (double eps : {1e-2, 1e-3, 1e-5, 1e-7}) {
    const int n = 3000;
    Regressor phi(n, 3);
    Eigen::VectorXd y(n);
    for (int k = 0; k < n; ++k) {
      const double a = g(rng);
      phi.row(k) = Vec<3>(a, g(rng), a + eps * g(rng)).transpose();  // c nearly a
      y[k] = phi.row(k).dot(Vec<3>(2.0, -1.0, 0.5)) + 0.01 * g(rng);
    }
    const auto fit = least_squares(phi, y);
    ASSERT_TRUE(fit) << eps;
    const Vec<3> direct = phi.colPivHouseholderQr().solve(y);
    const double cond = fit->condition_number;
    const double allowed = cond < 1e3 ? std::max(1e-13, cond * cond * 1e-15) : cond * 1e-13;
    EXPECT_LT((fit->theta - direct).norm(), allowed * direct.norm())
        << "eps " << eps << " cond " << cond;
    const double sigma = std::sqrt((y - phi * direct).squaredNorm() / (n - 3));
    EXPECT_NEAR(fit->sigma, sigma, 1e-9 * sigma) << eps;
  }
}

TEST(LeastSquares, StandardDeviationsMatchMonteCarloSpread) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const int n = 400;
  Regressor phi(n, 3);
  for (int k = 0; k < n; ++k)
    phi.row(k) = axis_regressor(uni(rng), 3.0 * uni(rng)).transpose();
  const Vec<3> theta(2.0, 1.0, 0.5);
  Vec<3> mean = Vec<3>::Zero(), sq = Vec<3>::Zero(), std_sum = Vec<3>::Zero();
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd y = phi * theta;
    for (int k = 0; k < n; ++k)
      y[k] += noise(rng);
    const auto fit = *least_squares(phi, y);
    mean += fit.theta;
    sq += fit.theta.cwiseAbs2();
    std_sum += fit.theta_std;
  }
  mean /= trials;
  const Vec<3> spread = (sq / trials - mean.cwiseAbs2()).cwiseSqrt();
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(std_sum[j] / trials / spread[j], 1.0, 0.15) << j;
}

TEST(LeastSquares, RejectsRankDeficientAndTooSmall) {
  Regressor phi(5, 3);
  phi << 1, 0.1, 1, 2, 0.2, 1, 3, 0.3, 1, 4, 0.4, 1, 5, 0.5, 1;  // column 2 = column 1 / 10
  const auto r = least_squares(phi, Eigen::VectorXd::Ones(5));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("rank-deficient"), std::string::npos);
  Regressor zero = Regressor::Zero(5, 3);
  zero.col(0).setOnes();
  zero(0, 1) = 1.0;
  const auto z = least_squares(zero, Eigen::VectorXd::Ones(5));
  ASSERT_FALSE(z);
  EXPECT_NE(z.error().message.find("sign(velocity) column is zero"), std::string::npos);
  EXPECT_FALSE(least_squares(Regressor::Ones(3, 3), Eigen::VectorXd::Ones(3)));
  EXPECT_FALSE(least_squares(Regressor::Ones(5, 3), Eigen::VectorXd::Ones(4)));
}

TEST(FitPercent, HundredForExactAndZeroForMean) {
  const std::vector<double> y{1.0, 2.0, 3.0, 6.0};
  EXPECT_DOUBLE_EQ(fit_percent(y, y), 100.0);
  const std::vector<double> mean(4, 3.0);
  EXPECT_NEAR(fit_percent(y, mean), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(fit_percent(mean, y)));
}

}  // namespace
}  // namespace iad::ident
