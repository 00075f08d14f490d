#include "iad/core/dynamics_model.hpp"
#include "iad/core/fast_math.hpp"

#include <algorithm>
#include <cmath>

namespace iad {

template <int N>
void DecoupledAxesParams<N>::validate(Validator& v) const {
  v.positive("mass", mass);
  v.non_negative("viscous", viscous);
  v.non_negative("coulomb", coulomb);
  v.positive("friction_alpha", friction_alpha);
  v.finite("gravity", gravity);
  v.non_negative("payload_inertia", payload_inertia);
  v.non_negative("payload", payload);
  v.check(payload_max >= payload && payload_max <= 1e6, "payload_max",
          "must be in [payload, 1e6] = [" + format_number(payload) + ", 1e6] kg (got " +
              format_number(payload_max) + ")");
}

template <int N>
DecoupledAxesModel<N>::DecoupledAxesModel(const Params& p) : params_(p) {
  set_payload(p.payload);
}

template <int N>
bool DecoupledAxesModel<N>::set_payload(double payload) noexcept {
  if (!std::isfinite(payload)) return false;
  const double m = std::clamp(payload, 0.0, params_.payload_max);
  params_.payload = m;
  inertia_ = params_.mass + m * params_.payload_inertia;
  // the weight of moving mass and payload acts along axes with gravity (z for the IAD)
  gravity_force_ = ((params_.mass.array() + m) * params_.gravity.array()).matrix();
  return true;
}

template <int N>
Expected<DecoupledAxesModel<N>> DecoupledAxesModel<N>::create(const Params& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("decoupled-axes model"));
  return DecoupledAxesModel(params);
}

template <int N>
Mat<N> DecoupledAxesModel<N>::mass_matrix(const Vec<N>&) const noexcept {
  return inertia_.asDiagonal();
}

template <int N>
Vec<N> DecoupledAxesModel<N>::coriolis(const Vec<N>&, const Vec<N>&, const Vec<N>&) const noexcept {
  return Vec<N>::Zero();
}

template <int N>
Vec<N> DecoupledAxesModel<N>::gravity(const Vec<N>&) const noexcept {
  return gravity_force_;
}

template <int N>
Vec<N> DecoupledAxesModel<N>::friction(const Vec<N>& v) const noexcept {
  Vec<N> tau;
  for (int i = 0; i < N; ++i) {
    const double smooth = one_minus_exp_neg(params_.friction_alpha[i] * std::fabs(v[i]));
    tau[i] = params_.viscous[i] * v[i] + params_.coulomb[i] * sign(v[i]) * smooth;
  }
  return tau;
}

template <int N>
Vec<N> DecoupledAxesModel<N>::inertia_force(const Vec<N>&, const Vec<N>& a) const noexcept {
  return inertia_.cwiseProduct(a);
}

template <int N>
std::unique_ptr<DynamicsModel<N>> DecoupledAxesModel<N>::clone() const {
  return std::make_unique<DecoupledAxesModel>(*this);
}

template struct DecoupledAxesParams<1>;
template struct DecoupledAxesParams<2>;
template struct DecoupledAxesParams<3>;
template struct DecoupledAxesParams<4>;
template struct DecoupledAxesParams<6>;
template class DecoupledAxesModel<1>;
template class DecoupledAxesModel<2>;
template class DecoupledAxesModel<3>;
template class DecoupledAxesModel<4>;
template class DecoupledAxesModel<6>;

}  // namespace iad
