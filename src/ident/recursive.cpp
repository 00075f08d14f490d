#include "iad/ident/recursive.hpp"

#include <cmath>
#include <string>

namespace iad::ident {

void RecursiveParams::validate(Validator& v) const {
  if (!(forgetting > 0.0 && forgetting <= 1.0)) {
    v.fail("forgetting", "must be in (0, 1] (got " + format_number(forgetting) + ")");
  }
  v.positive("p0", p0);
  v.non_negative("min_gain", min_gain);
}

template <int N>
Expected<Rls<N>> Rls<N>::create(const Params& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("RLS"));
  return Rls(params);
}

template <int N>
void Rls<N>::reset(const Vec<N>& theta0) noexcept {
  theta_ = theta0;
  reset_covariance();
}

template <int N>
void Rls<N>::reset_covariance() noexcept {
  p_ = params_.p0 * Mat<N>::Identity();
}

template <int N>
RecursiveUpdate Rls<N>::update(const Vec<N>& phi, double y) noexcept {
  if (!phi.allFinite() || !std::isfinite(y)) return {0.0, false, Status::InvalidInput};
  // a-priori error and gain (I8)-(I9)
  const double e0 = y - phi.dot(theta_);
  const Vec<N> p_phi = p_ * phi;
  const double g = phi.dot(p_phi);
  if (!(g > params_.min_gain)) return {e0, false, Status::Ok};
  const double lambda = params_.forgetting;
  const Vec<N> k = p_phi / (lambda + g);
  // parameter and covariance update, symmetrised (I10)-(I11)
  theta_ += k * e0;
  const Mat<N> p_new = (p_ - k * p_phi.transpose()) / lambda;
  p_ = 0.5 * (p_new + p_new.transpose());
  return {e0, true, Status::Ok};
}

template <int N, int NC>
Expected<Aml<N, NC>> Aml<N, NC>::create(const Params& params, int residual_lag) {
  Validator v;
  params.validate(v);
  v.check(residual_lag >= 1 && residual_lag <= kMaxResidualLag, "residual_lag",
          "must be in [1, " + std::to_string(kMaxResidualLag) + "] (got " +
              std::to_string(residual_lag) + ")");
  if (!v.ok()) return unexpected(v.to_error("AML"));
  return Aml(params, residual_lag);
}

template <int N, int NC>
void Aml<N, NC>::reset() noexcept {
  big_theta_.setZero();
  reset_covariance();
}

template <int N, int NC>
void Aml<N, NC>::reset_covariance() noexcept {
  p_ = params_.p0 * ExtMat::Identity();
  history_.setZero();
  next_ = 0;
}

template <int N, int NC>
typename Aml<N, NC>::Ext Aml<N, NC>::regressor(const Vec<N>& phi) const noexcept {
  Ext psi;
  psi.template head<N>() = phi;
  for (int i = 1; i <= NC; ++i) {
    const int j = next_ - i * lag_;
    psi[N + i - 1] = history_[j < 0 ? j + kHistory : j];
  }
  return psi;
}

template <int N, int NC>
void Aml<N, NC>::push_residual(double eps) noexcept {
  history_[next_] = eps;
  next_ = next_ + 1 == kHistory ? 0 : next_ + 1;
}

template <int N, int NC>
void Aml<N, NC>::skip() noexcept {
  push_residual(0.0);
}

template <int N, int NC>
RecursiveUpdate Aml<N, NC>::update(const Vec<N>& phi, double y) noexcept {
  if (!phi.allFinite() || !std::isfinite(y)) return {0.0, false, Status::InvalidInput};
  // extended regressor with past residuals (I12), a-priori error (I13)
  const Ext psi = regressor(phi);
  const double e0 = y - psi.dot(big_theta_);
  const Ext p_psi = p_ * psi;
  const double g = psi.dot(p_psi);
  if (!(g > params_.min_gain)) {
    push_residual(e0);  // frozen: the residual with Theta unchanged keeps the history in time
    return {e0, false, Status::Ok};
  }
  // gain, parameter and covariance update (I14)-(I17)
  const double lambda = params_.forgetting;
  const Ext k = p_psi / (lambda + g);
  big_theta_ += k * e0;
  const ExtMat p_new = (p_ - k * p_psi.transpose()) / lambda;
  p_ = 0.5 * (p_new + p_new.transpose());
  // a-posteriori residual, stored for the next regressors (I18)
  push_residual(y - psi.dot(big_theta_));
  return {e0, true, Status::Ok};
}

template class Rls<3>;
template class Aml<3, 1>;
template class Aml<3, 2>;
template class Aml<3, 3>;

}  // namespace iad::ident
