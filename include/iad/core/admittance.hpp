#pragma once
/// The admittance model f = m a_s + c v_s (paper eqs 1-2), integrated exactly under a
/// zero-order hold on the force (docs/control_law.md#the-admittance), with the constraints that the
/// other stages put on it (acceleration interval, velocity interval).
///
/// <pre>
///   a_free[k] = φ(c T/m) (f[k] - c v_s[k]) / m,     φ(z) = -expm1(-z)/z,  φ(0) = 1    (C7)
///   a_s[k]    = clamp(a_free[k], a_lo, a_hi)                                         (C18)
///   v_s[k+1]  = clamp(v_s[k] + T a_s[k], v_lo, v_hi)                                 (C8)
/// </pre>
/// Without constraints v_s[k+1] = r v_s[k] + (1 - r) f[k]/c, r = exp(-cT/m), the exact ZOH
/// solution (C6). The damping may change every sample (virtual limits, (C24)).
/// Units per axis: m [kg or kg·m²], c [N·s/m or N·m·s/rad], v [m/s or rad/s].
/// RT-safe: step() is noexcept and allocation-free.

#include <limits>

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

template <int N>
struct AdmittanceParams {
  Vec<N> mass{Vec<N>::Constant(36.0)};     ///< virtual mass m [kg], > 0 (paper §7.2: 36 kg)
  Vec<N> damping{Vec<N>::Constant(60.0)};  ///< virtual damping c [N·s/m], >= 0 (paper: 60)

  void validate(Validator& v) const;
};

/// φ(z) = (1 - e^{-z})/z, with φ(0) = 1 and a series near 0. Accurate to 1 ulp-ish for z >= 0.
double zoh_factor(double z) noexcept;

template <int N>
class Admittance {
 public:
  using Params = AdmittanceParams<N>;

  /// The inputs of one period. Defaults: nominal damping, no constraint.
  struct Input {
    Vec<N> force{Vec<N>::Zero()};  ///< force driving the model [N]
    Vec<N> damping;                ///< damping for this period [N·s/m], >= 0
    Vec<N> accel_lo{Vec<N>::Constant(-std::numeric_limits<double>::infinity())};
    Vec<N> accel_hi{Vec<N>::Constant(std::numeric_limits<double>::infinity())};
    Vec<N> velocity_lo{Vec<N>::Constant(-std::numeric_limits<double>::infinity())};
    Vec<N> velocity_hi{Vec<N>::Constant(std::numeric_limits<double>::infinity())};
  };

  struct Output {
    Vec<N> velocity;            ///< v_s[k+1]
    Vec<N> accel_free;          ///< a_free[k], (C7)
    Vec<N> accel;               ///< applied acceleration (v_s[k+1] - v_s[k]) / T
    AxisMask accel_limited;     ///< a_free was outside [accel_lo, accel_hi]
    AxisMask velocity_limited;  ///< the velocity interval was active
    AxisMask force_falling;     ///< |f[k]| < |f[k-1]|: the driving force lets up
    StageFlags flags;           ///< invalid: non-finite force or damping (zero force used)
  };

  static Expected<Admittance> create(const Params& params, double period);

  /// Advances the model one period with nominal damping and no constraints.
  [[nodiscard]] Output step(const Vec<N>& force) noexcept;

  /// Advances the model one period under the given damping and constraints.
  [[nodiscard]] Output step(const Input& in) noexcept;

  /// Input with the nominal damping and no constraints, to be filled in by the caller.
  Input make_input(const Vec<N>& force) const noexcept {
    Input in;
    in.force = force;
    in.damping = params_.damping;
    return in;
  }

  void reset(const Vec<N>& velocity = Vec<N>::Zero()) noexcept { velocity_ = velocity; }
  const Vec<N>& velocity() const noexcept { return velocity_; }
  const Params& params() const noexcept { return params_; }
  double period() const noexcept { return period_; }

 private:
  Admittance(const Params& p, double period);
  Params params_;
  double period_;
  Vec<N> phi_nominal_;  // φ(c T/m) at the nominal damping, computed once
  Vec<N> velocity_{Vec<N>::Zero()};
  Vec<N> force_{Vec<N>::Zero()};  // f[k-1], the last period's driving force (0 if invalid)
};

}  // namespace iad
