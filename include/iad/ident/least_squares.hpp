#pragma once
/// Regressor, normalisation, condition number and batch least squares
/// (docs/identification.md#model-and-regressor,
/// docs/identification.md#normalisation-and-condition-number, docs/identification.md#estimators
/// (a), docs/identification.md#fit-metric).
///
/// Model per axis, in command units ((I1)-(I2)): y[k] = phi[k]^T theta + e[k] with
/// <pre>
///   phi[k] = [ xdd[k], xd[k], sign(xd[k]) ]^T,   theta = [ m_I, f_vI, f_cI ]^T
/// </pre>
/// (+sign(xd), docs/identification.md#model-and-regressor). xd [m/s or rad/s], xdd [m/s^2 or
/// rad/s^2], y [A]. Offline code: allocation is fine.

#include <Eigen/Core>
#include <span>

#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"

namespace iad::ident {

/// Number of parameters of the axis model.
inline constexpr int kAxisParams = 3;

using Regressor = Eigen::Matrix<double, Eigen::Dynamic, kAxisParams>;

/// phi = [xdd, xd, sign(xd)] for one sample (I2). RT-safe.
inline Vec<3> axis_regressor(double xd, double xdd) noexcept {
  return {xdd, xd, sign(xd)};
}

/// The stacked regressor of a record; xd and xdd of equal size.
Regressor axis_regressor(std::span<const double> xd, std::span<const double> xdd);

/// Column scales s_j = sqrt(mean_k phi_j[k]^2) (I6). A column that is all zero gets s_j = 0.
Vec<3> column_scales(const Regressor& phi);

/// Ratio of the extreme singular values sigma_max / sigma_min (I7); +inf when sigma_min = 0.
double condition_number(const Regressor& phi);

/// Result of the batch least squares.
struct LeastSquaresFit {
  Vec<3> theta{Vec<3>::Zero()};       ///< parameters in the units of phi and y
  Vec<3> theta_std{Vec<3>::Zero()};   ///< standard deviations sqrt(diag cov(theta))
  Mat<3> covariance{Mat<3>::Zero()};  ///< sigma^2 (Phi^T Phi)^-1
  double sigma{0.0};                  ///< residual std sqrt(|y - Phi theta|^2 / (N - 3))
  double condition_number{0.0};       ///< kappa of the normalised regressor Phi S^-1
  double condition_number_raw{0.0};   ///< kappa of Phi
};

/// Least squares by Householder QR of the normalised regressor Phi_n = Phi S^-1 (I6):
/// theta_n = R^-1 Q^T y, theta = S^-1 theta_n, sigma^2 = |y - Phi theta|^2 / (N - 3),
/// cov(theta) = S^-1 sigma^2 (R^T R)^-1 S^-1. Errors: sizes differ, fewer than 4 rows, a zero
/// column, or a rank-deficient regressor (kappa(Phi_n) > 1e10).
Expected<LeastSquaresFit> least_squares(const Regressor& phi, const Eigen::VectorXd& y);

/// Normalised-RMSE fit (I20): 100 (1 - |y - y_model| / |y - mean(y)|) [%]. NaN when y is
/// constant or the series are empty.
double fit_percent(std::span<const double> y, std::span<const double> y_model);

}  // namespace iad::ident
