#pragma once
/// Recursive estimators, usable sample by sample in the control loop
/// (docs/identification.md#estimators, (b) and (c)): recursive least squares with forgetting factor
/// (Rls) and recursive least squares with approximate maximum likelihood, i.e. extended least
/// squares with a moving-average noise model (Aml).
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
  double prediction_error{0.0};  ///< a-priori error y - psi^T theta[k-1] (I8) / (I13)
  bool updated{false};           ///< false when frozen (min_gain) or the input was invalid
  Status status{Status::Ok};     ///< InvalidInput for non-finite phi or y (state unchanged)
};

/// RLS with forgetting factor ((I8)-(I11)):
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

/// AML / extended least squares with an MA(NC) noise model ((I12)-(I18)):
/// <pre>
///   Theta = [theta^T, c_1..c_NC]^T,   psi[k] = [phi[k]^T, eps[k-L], ..., eps[k-NC L]]^T
///   e0 = y - psi^T Theta,   K = P psi / (lambda + psi^T P psi),   Theta += K e0,
///   P = (P - K psi^T P) / lambda,  P = (P + P^T)/2,   eps[k] = y - psi^T Theta  (stored)
/// </pre>
/// Init Theta = 0, P = p0 I, eps[k <= 0] = 0. theta() is the model part, noise() the c_i.
///
/// L (`residual_lag`, default 1 = (I12) as written) is the spacing in samples of the MA lags:
/// the noise model is e[k] = eta[k] + c_1 eta[k-L] + ... + c_NC eta[k-NC L]. On data low-passed
/// far below the sampling rate (the FIR of identification), lags of one sample see a residual
/// that barely changes; L of about 1/(4 f_cut T) lets the MA(NC) model span the filter band
/// (docs/identification.md). The residuals are kept for every sample in time order: call
/// update() for every sample used in the estimate and skip() for every sample in between that
/// is excluded (|xd| < v_dead, saturation), so that eps[k-L] belongs to the sample L periods
/// earlier. A frozen update (min_gain) stores its a-priori error.
template <int N, int NC = 2>
class Aml {
 public:
  using Params = RecursiveParams;
  static constexpr int kSize = N + NC;
  static constexpr int kMaxResidualLag = 64;  ///< largest residual_lag accepted by create()
  using Ext = Eigen::Matrix<double, kSize, 1>;
  using ExtMat = Eigen::Matrix<double, kSize, kSize>;

  /// residual_lag L in [1, kMaxResidualLag].
  static Expected<Aml> create(const Params& params, int residual_lag = 1);

  /// One sample. RT-safe.
  RecursiveUpdate update(const Vec<N>& phi, double y) noexcept;
  /// A sample excluded from the estimate (|xd| < v_dead, saturated command: the model does not
  /// hold there): Theta and P unchanged, its residual is unknown and stored as 0 (as eps[k <= 0]),
  /// so that the MA regressors of the next samples stay time-contiguous. RT-safe.
  void skip() noexcept;
  /// Theta = 0, P = p0 I, residual history 0.
  void reset() noexcept;
  /// P = p0 I and residual history 0, Theta kept (a new pass over the data).
  void reset_covariance() noexcept;

  Vec<N> theta() const noexcept { return big_theta_.template head<N>(); }
  Eigen::Matrix<double, NC, 1> noise() const noexcept { return big_theta_.template tail<NC>(); }
  const Ext& extended_theta() const noexcept { return big_theta_; }
  const ExtMat& covariance() const noexcept { return p_; }
  const Params& params() const noexcept { return params_; }
  int residual_lag() const noexcept { return lag_; }

 private:
  static constexpr int kHistory = NC * kMaxResidualLag;
  Aml(const Params& params, int residual_lag) : params_(params), lag_(residual_lag) { reset(); }
  Ext regressor(const Vec<N>& phi) const noexcept;  // psi[k] (I12)
  void push_residual(double eps) noexcept;
  Params params_;
  int lag_{1};
  Ext big_theta_{Ext::Zero()};
  ExtMat p_{ExtMat::Identity()};
  // residual ring buffer: eps[k-j] = history_[(next_ - j) mod kHistory], j = 1..NC L
  Eigen::Matrix<double, kHistory, 1> history_{Eigen::Matrix<double, kHistory, 1>::Zero()};
  int next_{0};
};

extern template class Rls<3>;
extern template class Aml<3, 1>;
extern template class Aml<3, 2>;
extern template class Aml<3, 3>;

}  // namespace iad::ident
