#pragma once
/// Variable admittance from the operator's intent (not in the paper;
/// docs/control_law.md#variable-admittance): per axis, the damping of the admittance falls while
/// the operator speeds the load up and rises while they slow it down, so that large motions take
/// less effort and stopping is firm. This project's law, in the spirit of Ikeura & Inooka (1995),
/// Duchaine & Gosselin (2007) and Lecours, Mayer-St-Onge & Gosselin (ICRA 2012); not quoted from
/// them.
///
/// <pre>
///   a_s[k-1] = (v_s[k] - v_s[k-1]) / T           the admittance's own acceleration, last period
///   |v_s[k]| <= v_db:            c* = c_0                                   (deadband)
///   v_s[k] a_s[k-1] > 0:         c* = max(c_min, c_0 - α_acc |a_s[k-1]|)    (accelerating)
///   otherwise:                   c* = min(c_max, c_0 + α_dec |a_s[k-1]|)    (decelerating)
///   c[k] = c[k-1] + clamp(c* - c[k-1], -ċ_max T, ċ_max T)                   (rate bound)
/// </pre>
/// The virtual mass m stays constant, so m v̇ + c(t) v = f is passive for every c(t) >= 0:
/// d/dt (½ m v²) = f v - c v² <= f v. With c >= c_min > 0 the model is strictly dissipative;
/// the rate bound keeps the jerk that a changing damping adds, ċ v / m, below ċ_max v / m.
/// Intent comes from the previous period (no algebraic loop with this period's admittance).
/// Units per axis: c [N·s/m or N·m·s/rad], v [m/s or rad/s], a [m/s² or rad/s²],
/// α [N·s³/m² or N·m·s³/rad²], ċ_max [N·s/m per s]. RT-safe: step() is noexcept and
/// allocation-free; a non-finite velocity gives the nominal damping and the invalid flag.

#include <cmath>

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

template <int N>
struct VariableAdmittanceParams {
  bool enabled{false};                             ///< off unless configured
  Vec<N> damping_min{Vec<N>::Constant(20.0)};      ///< c_min [N·s/m], > 0, <= c_0
  Vec<N> damping_max{Vec<N>::Constant(120.0)};     ///< c_max [N·s/m], >= c_0
  Vec<N> accel_gain{Vec<N>::Constant(80.0)};       ///< α_acc [N·s³/m²], >= 0
  Vec<N> decel_gain{Vec<N>::Constant(120.0)};      ///< α_dec [N·s³/m²], >= 0
  Vec<N> speed_deadband{Vec<N>::Constant(0.005)};  ///< v_db [m/s], >= 0: below, c -> c_0
  Vec<N> damping_rate{Vec<N>::Constant(500.0)};    ///< ċ_max [N·s/m/s], > 0

  /// The stage's own bounds, when enabled (c_0 is checked by validate_nominal()).
  void validate(Validator& v) const;
  /// When enabled, the bounds that involve the admittance's c_0: c_min <= c_0 <= c_max.
  void validate_nominal(Validator& v, const Vec<N>& nominal_damping) const;
};

template <int N>
class VariableAdmittance {
 public:
  using Params = VariableAdmittanceParams<N>;

  struct Output {
    Vec<N> damping;         ///< c[k] for this period [N·s/m], in [c_min, c_max]
    Vec<N> acceleration;    ///< a_s[k-1], the intent's measure [m/s²]
    AxisMask accelerating;  ///< v_s a_s > 0 outside the deadband
    AxisMask decelerating;  ///< v_s a_s <= 0 outside the deadband
    AxisMask rate_limited;  ///< c* was farther than ċ_max T
    StageFlags flags;       ///< invalid: non-finite velocity (nominal damping used)
  };

  /// nominal_damping: the admittance's c_0; period: T [s], > 0.
  static Expected<VariableAdmittance> create(const Params& params, const Vec<N>& nominal_damping,
                                             double period);

  /// The damping for this period from v_s[k], the admittance's velocity at its start.
  [[nodiscard]] Output step(const Vec<N>& velocity) noexcept;

  /// c = c_0 and the previous velocity v (no acceleration seen).
  void reset(const Vec<N>& velocity = Vec<N>::Zero()) noexcept;

  const Vec<N>& damping() const noexcept { return damping_; }
  const Vec<N>& nominal_damping() const noexcept { return nominal_; }
  const Params& params() const noexcept { return params_; }

 private:
  VariableAdmittance(const Params& p, const Vec<N>& nominal_damping, double period);
  Params params_;
  Vec<N> nominal_;  // c_0
  double period_;
  Vec<N> damping_;                   // c[k-1]
  Vec<N> velocity_{Vec<N>::Zero()};  // v_s[k-1]
};

/// The damping of the admittance when the virtual limits also shape it (docs/control_law.md):
/// the variable part fades out as the limits' damping c_k rises from c_0 to c_lim,
/// <pre>
///   c = c_k + (c_va - c_0) s,   s = clamp((c_lim - c_k) / (c_lim - c_0), 0, 1)   (1 if c_lim <=
///   c_0)
/// </pre>
/// so c = c_va outside the bands, c = c_lim at a bound, and c in [c_min, max(c_max, c_lim)].
template <int N>
Vec<N> combine_damping(const Vec<N>& variable, const Vec<N>& limits, const Vec<N>& nominal,
                       const Vec<N>& limit_damping) noexcept {
  Vec<N> c;
  for (int i = 0; i < N; ++i) {
    const double span = limit_damping[i] - nominal[i];
    double s = 1.0;
    if (span > 0.0) s = std::fmin(1.0, std::fmax(0.0, (limit_damping[i] - limits[i]) / span));
    c[i] = limits[i] + (variable[i] - nominal[i]) * s;
  }
  return c;
}

}  // namespace iad
