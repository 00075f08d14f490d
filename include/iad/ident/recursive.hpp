#pragma once
/// Recursive estimators, usable sample by sample in the control loop (ALGORITHMS.md 2.5b-c):
/// recursive least squares with forgetting factor (Rls) and recursive least squares with
/// approximate maximum likelihood, i.e. extended least squares with a moving-average noise
/// model (Aml).
///
/// The regressor phi [any units, normalised is best] and the regressand y are supplied per
/// sample. create() validates; update() is RT-safe: noexcept, fixed-size Eigen, no allocation.

#include <Eigen/Core>

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad::ident {

struct RecursiveParams {
  double forgetting{1.0};  ///< lambda, in (0, 1]; 1 = off-line LS, 0.999-0.9999 for tracking
  double p0{1e4};          ///< initial covariance P[0] = p0 I, > 0 (units of phi^-2)
  double min_gain{0.0};    ///< freeze the update when psi^T P psi <= min_gain, >= 0 (wind-up)

  void validate(Validator& v) const;
};

/// What one update did.
struct RecursiveUpdate {
  double prediction_error{0.0};  ///< a-priori error y - psi^T theta[k-1] (eq 17 / 22)
  bool updated{false};           ///< false when frozen (min_gain) or the input was invalid
  Status status{Status::Ok};     ///< InvalidInput for non-finite phi or y (state unchanged)
};

/// RLS with forgetting factor (eq 17-20):
/// <pre>
///   e0 = y - phi^T theta,   K = P phi / (lambda + phi^T P phi),   theta += K e0,
///   P = (P - K phi^T P) / lambda,   P = (P + P^T) / 2
/// </pre>
/// Init theta = 0, P = p0 I.
template <int N>
class Rls {
 public:
  using Params = RecursiveParams;

  static Expected<Rls> create(const Params& params);

  /// One sample. RT-safe.
  RecursiveUpdate update(const Vec<N>& phi, double y) noexcept;
  /// theta = theta0, P = p0 I.
  void reset(const Vec<N>& theta0 = Vec<N>::Zero()) noexcept;
  /// P = p0 I, theta kept (a new pass over the data).
  void reset_covariance() noexcept;

  const Vec<N>& theta() const noexcept { return theta_; }
  const Mat<N>& covariance() const noexcept { return p_; }
  const Params& params() const noexcept { return params_; }

 private:
  explicit Rls(const Params& params) : params_(params) { reset(); }
  Params params_;
  Vec<N> theta_{Vec<N>::Zero()};
  Mat<N> p_{Mat<N>::Identity()};
};

/// AML / extended least squares with an MA(NC) noise model (eq 21-27):
/// <pre>
///   Theta = [theta^T, c_1..c_NC]^T,   psi[k] = [phi[k]^T, eps[k-1], ..., eps[k-NC]]^T
///   e0 = y - psi^T Theta,   K = P psi / (lambda + psi^T P psi),   Theta += K e0,
///   P = (P - K psi^T P) / lambda,  P = (P + P^T)/2,   eps[k] = y - psi^T Theta  (stored)
/// </pre>
/// Init Theta = 0, P = p0 I, eps[k <= 0] = 0. theta() is the model part, noise() the c_i.
template <int N, int NC = 2>
class Aml {
 public:
  using Params = RecursiveParams;
  static constexpr int kSize = N + NC;
  using Ext = Eigen::Matrix<double, kSize, 1>;
  using ExtMat = Eigen::Matrix<double, kSize, kSize>;

  static Expected<Aml> create(const Params& params);

  /// One sample. RT-safe.
  RecursiveUpdate update(const Vec<N>& phi, double y) noexcept;
  /// Theta = 0, P = p0 I, residual history 0.
  void reset() noexcept;
  /// P = p0 I and residual history 0, Theta kept (a new pass over the data).
  void reset_covariance() noexcept;

  Vec<N> theta() const noexcept { return big_theta_.template head<N>(); }
  Eigen::Matrix<double, NC, 1> noise() const noexcept { return big_theta_.template tail<NC>(); }
  const Ext& extended_theta() const noexcept { return big_theta_; }
  const ExtMat& covariance() const noexcept { return p_; }
  const Params& params() const noexcept { return params_; }

 private:
  explicit Aml(const Params& params) : params_(params) { reset(); }
  Params params_;
  Ext big_theta_{Ext::Zero()};
  ExtMat p_{ExtMat::Identity()};
  Eigen::Matrix<double, NC, 1> residuals_{Eigen::Matrix<double, NC, 1>::Zero()};  // eps[k-1..]
};

extern template class Rls<3>;
extern template class Aml<3, 1>;
extern template class Aml<3, 2>;
extern template class Aml<3, 3>;

}  // namespace iad::ident
