#pragma once
/// The dynamics model the controller compensates:
///
/// <pre>
///   τ = M(q) q̈ + C(q, q̇) v + g(q) + τ_f(v)                        (paper eq. 8)
///   τ_f(v) = f_v v + f_c sign(v) (1 - e^{-α|v|})                    (paper eq. 16)
/// </pre>
/// in joint space (for the IAD: x, y, z [m], θ [rad]; τ in N and N·m). Implementations change
/// only through set_payload() (an online payload estimate); every query is noexcept and
/// allocation-free.

#include <memory>

#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

template <int N>
class DynamicsModel {
 public:
  virtual ~DynamicsModel() = default;

  /// M(q), symmetric positive definite [kg, kg·m²].
  virtual Mat<N> mass_matrix(const Vec<N>& q) const noexcept = 0;
  /// C(q, q̇) v: Coriolis and centrifugal forces of velocity q̇ applied to v [N].
  virtual Vec<N> coriolis(const Vec<N>& q, const Vec<N>& qd, const Vec<N>& v) const noexcept = 0;
  /// g(q): generalized gravity force [N].
  virtual Vec<N> gravity(const Vec<N>& q) const noexcept = 0;
  /// τ_f(v): friction force at velocity v [N], C¹ at v = 0.
  virtual Vec<N> friction(const Vec<N>& v) const noexcept = 0;

  /// M(q) a as a vector; the default multiplies the matrix.
  virtual Vec<N> inertia_force(const Vec<N>& q, const Vec<N>& a) const noexcept {
    return mass_matrix(q) * a;
  }

  virtual std::unique_ptr<DynamicsModel> clone() const = 0;

  /// Carries payload m_p [kg] from now on (an online estimate); false when the model has no
  /// payload to change (then nothing changes). RT-safe: no allocation.
  virtual bool set_payload(double /*payload*/) noexcept { return false; }
};

/// Parameters of a robot whose axes are mechanically decoupled (the IAD gantry, paper §3.1).
template <int N>
struct DecoupledAxesParams {
  Vec<N> mass{Vec<N>::Constant(1.0)};              ///< inertia at zero payload [kg or kg·m²], > 0
  Vec<N> viscous{Vec<N>::Zero()};                  ///< f_v [N·s/m], >= 0
  Vec<N> coulomb{Vec<N>::Zero()};                  ///< f_c [N], >= 0
  Vec<N> friction_alpha{Vec<N>::Constant(100.0)};  ///< α [s/m], > 0 (eq. 16)
  Vec<N> gravity{Vec<N>::Zero()};  ///< g₀ against the axis [m/s²]: +9.81 for an axis pointing up
  Vec<N> payload_inertia{Vec<N>::Ones()};  ///< added inertia per kg of payload [1 or m²], >= 0
  double payload{0.0};                     ///< payload mass m_p [kg], >= 0
  double payload_max{0.0};  ///< the heaviest payload the device carries [kg], >= payload

  void validate(Validator& v) const;
};

/// Decoupled axes: M = diag(m_i + p_i m_p), C = 0, g_i = (m_i + m_p) g_i for translations.
template <int N>
class DecoupledAxesModel final : public DynamicsModel<N> {
 public:
  using Params = DecoupledAxesParams<N>;
  static Expected<DecoupledAxesModel> create(const Params& params);

  Mat<N> mass_matrix(const Vec<N>& q) const noexcept override;
  Vec<N> coriolis(const Vec<N>& q, const Vec<N>& qd, const Vec<N>& v) const noexcept override;
  Vec<N> gravity(const Vec<N>& q) const noexcept override;
  Vec<N> friction(const Vec<N>& v) const noexcept override;
  Vec<N> inertia_force(const Vec<N>& q, const Vec<N>& a) const noexcept override;
  std::unique_ptr<DynamicsModel<N>> clone() const override;
  /// M and g at payload m_p, clamped to [0, payload_max]; false (unchanged) when not finite.
  bool set_payload(double payload) noexcept override;

  /// The diagonal of M at the configured (or last set) payload.
  const Vec<N>& inertia() const noexcept { return inertia_; }
  const Params& params() const noexcept { return params_; }

 private:
  explicit DecoupledAxesModel(const Params& p);
  Params params_;
  Vec<N> inertia_;
  Vec<N> gravity_force_;
};

}  // namespace iad
