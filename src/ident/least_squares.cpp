#include "iad/ident/least_squares.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "iad/core/validation.hpp"

namespace iad::ident {
namespace {

double condition_of_square(const Mat<3>& r) {
  const Eigen::JacobiSVD<Mat<3>> svd(r);
  const Vec<3>& s = svd.singularValues();
  if (!(s[2] > 0.0)) return std::numeric_limits<double>::infinity();
  return s[0] / s[2];
}

Mat<3> upper_r(const Eigen::HouseholderQR<Regressor>& qr) {
  return qr.matrixQR().topRows<3>().triangularView<Eigen::Upper>();
}

}  // namespace

Regressor axis_regressor(std::span<const double> xd, std::span<const double> xdd) {
  const std::size_t n = xd.size() < xdd.size() ? xd.size() : xdd.size();
  Regressor phi(static_cast<Eigen::Index>(n), 3);
  for (std::size_t k = 0; k < n; ++k) {
    phi.row(static_cast<Eigen::Index>(k)) = axis_regressor(xd[k], xdd[k]).transpose();
  }
  return phi;
}

Vec<3> column_scales(const Regressor& phi) {
  if (phi.rows() == 0) return Vec<3>::Zero();
  return (phi.colwise().squaredNorm().transpose() / static_cast<double>(phi.rows())).cwiseSqrt();
}

double condition_number(const Regressor& phi) {
  if (phi.rows() < 3) return std::numeric_limits<double>::infinity();
  const Eigen::HouseholderQR<Regressor> qr(phi);
  return condition_of_square(upper_r(qr));
}

Expected<LeastSquaresFit> least_squares(const Regressor& phi, const Eigen::VectorXd& y) {
  const Eigen::Index n = phi.rows();
  if (y.size() != n) {
    return unexpected(ErrorCode::InvalidArgument, "least squares: regressor has " +
                                                      std::to_string(n) + " rows but y has " +
                                                      std::to_string(y.size()));
  }
  if (n < 4) {
    return unexpected(ErrorCode::InvalidArgument,
                      "least squares: " + std::to_string(n) + " samples, need at least 4");
  }
  const Vec<3> s = column_scales(phi);
  static constexpr const char* kColumn[3] = {"acceleration", "velocity", "sign(velocity)"};
  for (int j = 0; j < 3; ++j) {
    if (!(s[j] > 0.0) || !std::isfinite(s[j])) {
      return unexpected(ErrorCode::InvalidArgument,
                        std::string("least squares: rank-deficient regressor: the ") + kColumn[j] +
                            " column is " + (s[j] > 0.0 ? "not finite" : "zero"));
    }
  }

  // normalise (eq 15) and QR of the augmented [Phi_n | y], blocked (tall-skinny QR): each block
  // of rows is reduced with the R of the rows before it, so Phi_n = QR and the last column
  // holds Q^T y and the residual norm
  using Aug = Eigen::Matrix<double, Eigen::Dynamic, 4>;
  constexpr Eigen::Index kBlock = 512;
  const Vec<3> s_inv = s.cwiseInverse();
  Aug work(kBlock + 4, 4);
  Eigen::Matrix4d r_aug = Eigen::Matrix4d::Zero();
  Eigen::HouseholderQR<Aug> qr(kBlock + 4, 4);
  for (Eigen::Index start = 0; start < n; start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, n - start);
    work.resize(rows + 4, 4);
    work.topRows<4>() = r_aug;
    work.block(4, 0, rows, 3) = phi.middleRows(start, rows) * s_inv.asDiagonal();
    work.block(4, 3, rows, 1) = y.segment(start, rows);
    qr.compute(work);
    r_aug = qr.matrixQR().topRows<4>().triangularView<Eigen::Upper>();
  }
  const Mat<3> r = r_aug.topLeftCorner<3, 3>();
  const Vec<3> qty = r_aug.topRightCorner<3, 1>();

  // condition numbers of Phi_n = QR and Phi = QRS (eq 16)
  LeastSquaresFit fit;
  fit.condition_number = condition_of_square(r);
  fit.condition_number_raw = condition_of_square(r * s.asDiagonal());
  if (!(fit.condition_number < 1e10)) {
    return unexpected(ErrorCode::InvalidArgument,
                      "least squares: rank-deficient regressor (condition number " +
                          format_number(fit.condition_number) + ")");
  }

  // theta_n = R^-1 Q^T y, theta = S^-1 theta_n
  const Vec<3> theta_n = r.triangularView<Eigen::Upper>().solve(qty);
  fit.theta = theta_n.cwiseProduct(s_inv);

  // residual variance (|y - Phi theta| = |r_aug(3, 3)|) and covariance S^-1 sigma^2 (R^T R)^-1 S^-1
  const double sigma2 = r_aug(3, 3) * r_aug(3, 3) / static_cast<double>(n - 3);
  fit.sigma = std::sqrt(sigma2);
  const Mat<3> r_inv = r.triangularView<Eigen::Upper>().solve(Mat<3>::Identity());
  const Mat<3> cov_n = sigma2 * r_inv * r_inv.transpose();
  fit.covariance = s_inv.asDiagonal() * cov_n * s_inv.asDiagonal();
  fit.theta_std = fit.covariance.diagonal().cwiseSqrt();
  return fit;
}

double fit_percent(std::span<const double> y, std::span<const double> y_model) {
  const std::size_t n = y.size() < y_model.size() ? y.size() : y_model.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    mean += y[k];
  mean /= static_cast<double>(n);
  double err = 0.0, var = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    err += (y[k] - y_model[k]) * (y[k] - y_model[k]);
    var += (y[k] - mean) * (y[k] - mean);
  }
  if (!(var > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * (1.0 - std::sqrt(err) / std::sqrt(var));
}

}  // namespace iad::ident
