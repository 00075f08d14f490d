#pragma once
/// Virtual workspace limits (paper §5.3; docs/control_law.md#virtual-limits): per-axis bounds that
/// the reference position x_ref = Σ T v_d never crosses, approached smoothly.
///
/// <pre>
///   D_up = x_max - d_0 - x_ref,  D_lo = x_ref - x_min - d_0,  ξ = clamp(D / w, 0, 1)      (C20)
///   both ξ = 1: x_ref <- x (re-synchronise outside the bands)                              (C21)
///   g <- g + clamp(S(ξ) - g, ±r_g T),  S(ξ) = ξ²(3 - 2ξ);  f_g = f g (toward the bound)     (C22)
///   f_g <- f_g - k_s w [(1 - ξ_up) - (1 - ξ_lo)]                                           (C23)
///   c_k = c + (c_lim - c)(1 - ξ_dir)²                                                      (C24)
///   E(D) = (a_b/v_j) D  (D <= v_j²/a_b),  sqrt(2 a_b D - v_j²) beyond;  v_s ∈ [-E(D_lo), E(D_up)]
///   hold: u += ρ λ_x K_fb (x_ref - x),  ρ = 1 - min(ξ_up, ξ_lo)                           (C28)
/// </pre>
/// The stage returns the shaped force, the damping, the velocity interval (the braking envelope)
/// and the hold term as a velocity correction λ_x ρ (x_ref - x), which the velocity controller
/// multiplies by its feedback gain. With a jerk cap J on v_d (the jerk limiter) the envelope is
/// also replanned for it, as bounds on the jerk limiter's velocity:
///
/// <pre>
///   v_+ = S⁻¹(x_max - d_0 - x_ref),   v_- = -S⁻¹(x_ref - x_min - d_0),   S⁻¹ = stopping_speed(·,
///   a_b, J)
/// </pre>
/// on the axes nearer a bound than 1.01 S(v_sat + δ) + 1 mm (farther, it cannot bind below the
/// fastest admittance state). Units: m, m/s, N (or rad, rad/s, N·m). RT-safe.

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

template <int N>
struct VirtualLimitsParams {
  bool enabled{false};                            ///< off unless configured
  Vec<N> lower{Vec<N>::Constant(-1.0)};           ///< x_min [m]
  Vec<N> upper{Vec<N>::Constant(1.0)};            ///< x_max [m], > x_min + 2 (margin + band)
  Vec<N> margin{Vec<N>::Constant(0.06)};          ///< d_0 [m], >= 0: x_ref stays d_0 inside
  Vec<N> band{Vec<N>::Constant(0.30)};            ///< w [m], > 0: width of the slowing band
  Vec<N> damping{Vec<N>::Constant(360.0)};        ///< c_lim [N·s/m], >= admittance damping
  double gain_rate{5.0};                          ///< r_g [1/s], > 0: rate limit of the gate
  double braking_fraction{0.8};                   ///< a_b / a⁻, in (0, 1]
  Vec<N> approach_speed{Vec<N>::Constant(0.1)};   ///< v_j [m/s], > 0, with T < v_j / a_b
  Vec<N> stiffness{Vec<N>::Zero()};               ///< k_s [N/m], >= 0 (0: no spring)
  Vec<N> hold_bandwidth{Vec<N>::Constant(10.0)};  ///< λ_x [1/s], >= 0 (0: no position hold)
  bool cancel_gated_force{false};                 ///< (C29): cancel the gated-out operator force

  void validate(Validator& v) const;
};

template <int N>
class VirtualLimits {
 public:
  using Params = VirtualLimitsParams<N>;

  struct Output {
    Vec<N> force;                ///< f_g: gated force for the admittance [N]
    Vec<N> damping;              ///< c_k: damping for the admittance [N·s/m]
    Vec<N> velocity_lo;          ///< -E(D_lo) <= 0
    Vec<N> velocity_hi;          ///< E(D_up) >= 0
    Vec<N> velocity_correction;  ///< ρ λ_x (x_ref - x) [m/s], added to the feedback error
    Vec<N> force_cancel;         ///< (1 - g_dir) f [N] to subtract from the motor force, (C29)
    StageFlags flags;            ///< limited: inside a band; invalid: non-finite input
  };

  /// The envelope for the jerk limiter: velocity bounds on the `active` axes.
  struct JerkEnvelope {
    Vec<N> lo;        ///< v_- <= 0 [m/s]
    Vec<N> hi;        ///< v_+ >= 0 [m/s]
    AxisMask active;  ///< the axes near enough a bound for it to bind
  };

  /// decel: a⁻ per axis (a_b = braking_fraction a⁻); nominal_damping: the admittance's c;
  /// speed_max: the fastest admittance state, v_sat + δ; jerk: the jerk limiter's cap J (0 or
  /// +inf: none, and no jerk envelope).
  static Expected<VirtualLimits> create(const Params& params, const Vec<N>& decel,
                                        const Vec<N>& nominal_damping, double period,
                                        const Vec<N>& speed_max = Vec<N>::Zero(),
                                        const Vec<N>& jerk = Vec<N>::Zero());

  /// Shapes force and damping from the reference at this sample and gives the envelope.
  [[nodiscard]] Output shape(const Vec<N>& force, const Vec<N>& position,
                             const Vec<N>& admittance_velocity) noexcept;

  /// Integrates the reference: x_ref <- x_ref + T v_d[k+1] (C27).
  void advance(const Vec<N>& velocity_next) noexcept { reference_ += period_ * velocity_next; }

  /// x_ref = x, gates open.
  void reset(const Vec<N>& position) noexcept;
  /// x_ref_i = x_i on one axis (its measurement was re-acquired).
  void resync(int i, double position) noexcept { reference_[i] = position; }

  /// Braking envelope E(D) of axis i (C25).
  double envelope(int i, double distance) const noexcept;
  /// The envelope replanned with the jerk cap, from the reference as it is (after shape()).
  JerkEnvelope jerk_envelope() const noexcept;

  const Vec<N>& reference() const noexcept { return reference_; }
  const Params& params() const noexcept { return params_; }

 private:
  VirtualLimits(const Params& p, const Vec<N>& decel, const Vec<N>& nominal_damping, double period,
                const Vec<N>& speed_max, const Vec<N>& jerk);
  Params params_;
  double period_;
  Vec<N> braking_;          // a_b
  Vec<N> nominal_damping_;  // c
  Vec<N> jerk_;             // J of the jerk limiter
  Vec<N> jerk_reach_;       // from a bound, where the jerk envelope can bind [m]
  Vec<N> reference_{Vec<N>::Zero()};
  Vec<N> gate_up_{Vec<N>::Ones()};
  Vec<N> gate_lo_{Vec<N>::Ones()};
};

}  // namespace iad
