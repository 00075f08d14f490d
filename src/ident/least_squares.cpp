#include "iad/ident/least_squares.hpp"

#include <Eigen/Cholesky>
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

// R_aug by a blocked Householder QR (tall-skinny QR): each block of rows is reduced together
// with the R of the rows before it.
Eigen::Matrix4d householder_r(const Regressor& phi, const Eigen::VectorXd& y, const Vec<3>& s_inv) {
  using Aug = Eigen::Matrix<double, Eigen::Dynamic, 4>;
  constexpr Eigen::Index kBlock = 512;
  const Eigen::Index n = phi.rows();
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
  return r_aug;
}

// R_aug by the Cholesky factor of the Gram matrix [Phi_n | y]^T [Phi_n | y] ("Cholesky QR"):
// one pass over the data instead of a QR of it. The Gram squares the condition number (the
// estimate's relative error grows as about cond(R)^2 1e-16 instead of cond(R) 1e-16), so it is
// used only where that costs nothing that matters, cond(R) < 1e3 (errors below about 1e-10;
// a normalised identification regressor has 3 to 10); otherwise false, and the caller takes
// the Householder QR. Its R_aug(3, 3), the residual norm,
// is a difference y^T y - |Q^T y|^2 that cancels for a close fit: the caller recomputes it.
bool cholesky_r(const Eigen::Matrix4d& gram, const Vec<3>& s_inv, Eigen::Matrix4d& r_aug) {
  Eigen::Matrix4d g = gram;
  Eigen::Vector4d d;
  d << s_inv, 1.0;
  g = d.asDiagonal() * g * d.asDiagonal();
  const Eigen::LLT<Eigen::Matrix4d> llt(g);
  if (llt.info() != Eigen::Success) return false;
  r_aug = llt.matrixU();
  if (!r_aug.allFinite()) return false;
  return condition_of_square(r_aug.topLeftCorner<3, 3>()) < 1e3;
}

// [Phi | y]^T [Phi | y], in one pass over the rows (ten running sums)
Eigen::Matrix4d gram_matrix(const Regressor& phi, const Eigen::VectorXd& y) {
  const double* a = phi.col(0).data();
  const double* b = phi.col(1).data();
  const double* c = phi.col(2).data();
  const double* e = y.data();
  double aa = 0, ab = 0, ac = 0, ae = 0, bb = 0, bc = 0, be = 0, cc = 0, ce = 0, ee = 0;
  for (Eigen::Index k = 0; k < phi.rows(); ++k) {
    aa += a[k] * a[k];
    ab += a[k] * b[k];
    ac += a[k] * c[k];
    ae += a[k] * e[k];
    bb += b[k] * b[k];
    bc += b[k] * c[k];
    be += b[k] * e[k];
    cc += c[k] * c[k];
    ce += c[k] * e[k];
    ee += e[k] * e[k];
  }
  Eigen::Matrix4d g;
  g << aa, ab, ac, ae, ab, bb, bc, be, ac, bc, cc, ce, ae, be, ce, ee;
  return g;
}

// |y - Phi theta|, in one pass
double residual_norm(const Regressor& phi, const Eigen::VectorXd& y, const Vec<3>& theta) {
  const double* a = phi.col(0).data();
  const double* b = phi.col(1).data();
  const double* c = phi.col(2).data();
  double sum = 0.0;
  for (Eigen::Index k = 0; k < phi.rows(); ++k) {
    const double e = y[k] - a[k] * theta[0] - b[k] * theta[1] - c[k] * theta[2];
    sum += e * e;
  }
  return std::sqrt(sum);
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
  const Eigen::Matrix4d gram = gram_matrix(phi, y);
  const Vec<3> s = (gram.diagonal().head<3>() / static_cast<double>(n)).cwiseSqrt();  // (I6)
  static constexpr const char* kColumn[3] = {"acceleration", "velocity", "sign(velocity)"};
  for (int j = 0; j < 3; ++j) {
    if (!(s[j] > 0.0) || !std::isfinite(s[j])) {
      return unexpected(ErrorCode::InvalidArgument,
                        std::string("least squares: rank-deficient regressor: the ") + kColumn[j] +
                            " column is " + (s[j] > 0.0 ? "not finite" : "zero"));
    }
  }

  // normalise (I6) and reduce the augmented [Phi_n | y] to its 4x4 triangular factor R_aug
  // (Phi_n = QR; the last column holds Q^T y and the residual norm)
  const Vec<3> s_inv = s.cwiseInverse();
  Eigen::Matrix4d r_aug;
  const bool by_gram = cholesky_r(gram, s_inv, r_aug);
  if (!by_gram) r_aug = householder_r(phi, y, s_inv);
  const Mat<3> r = r_aug.topLeftCorner<3, 3>();
  const Vec<3> qty = r_aug.topRightCorner<3, 1>();

  // condition numbers of Phi_n = QR and Phi = QRS (I7)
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
  if (by_gram) r_aug(3, 3) = residual_norm(phi, y, fit.theta);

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
