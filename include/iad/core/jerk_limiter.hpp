#pragma once
/// Exact online jerk limiter on a velocity reference: each period it follows the target
/// v*[k+1] as closely as a jerk cap J, an acceleration interval and a velocity interval allow,
/// and passes the target through unchanged when the target respects them.
///
/// <pre>
///   v[k+1] = v[k] + T a[k],   |a[k] - a[k-1]| <= J T                                    (J1)
///   U = J T²,   H(u) = (m+1) u - m(m+1)/2,  m = floor(u)  (u >= 0;  H(-u) = -H(u))        (J2)
///   Hinv(h) = (h + n(n+1)/2) / (n+1),  n = floor((sqrt(8h + 1) - 1)/2)  (h >= 0; odd)     (J3)
///   a* = (v*[k+1] - v*[k]) / T,   e = v[k] - v*[k]
///   a_G = a* - J T Hinv(e / U)                 (e + U H((a_G - a*)/(J T)) = 0)            (J4)
///   a_v± = J T Hinv((v_± - v[k]) / U)          (v[k] + U H(a/(J T)) within [v_-, v_+])    (J5)
///   a[k] = clamp(clamp(clamp(a_G, a_lo, a_hi), a_v-, a_v+), a[k-1] - J T, a[k-1] + J T)   (J6)
/// </pre>
/// U H(a/(J T)) is the velocity change of applying a now and then stepping it back to 0 by
/// J T per period; H is continuous, piecewise linear and strictly increasing, H(m) = m(m+1)/2.
/// (J4) is the time-optimal, overshoot-free approach in error coordinates, the target assumed
/// to keep its acceleration a*: on target (e = 0) a = a*, no lag. (J5) never overshoots a
/// velocity bound that moves no faster than the jerk allows; a bound already passed is
/// regained as fast as the jerk allows. The velocity interval wins over the acceleration
/// interval, the jerk box over both (it is applied last and never exceeded). J = 0 or +inf
/// on an axis: pass-through, v[k+1] = clamp(v*[k+1], v_-, v_+) bit-exact,
/// a[k] = (v[k+1] - v[k])/T. Derivation: docs/control_law.md#jerk-limiter.
///
/// Also the S-curve stopping distance and speed used by the virtual limits and safety stops.
/// Units per axis: v [m/s or rad/s], a [m/s² or rad/s²], J [m/s³ or rad/s³], T [s].
/// RT-safe: step() is noexcept and allocation-free; one sqrt per axis (two or three beside a
/// velocity bound).

#include <cmath>
#include <limits>

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// H(u) of (J2): the ramp-down velocity sum in units of U = J T². Odd, increasing.
double jerk_ramp_sum(double u) noexcept;

/// Hinv(h) of (J3): the u with H(u) = h. Odd, increasing; |h| up to 1e300 (clamped beyond).
double jerk_ramp_sum_inverse(double h) noexcept;

/// The distance to stop from speed v >= 0 (|v| is used) with a = 0 at the start, braking at
/// a_b > 0 under the jerk J (continuous S-curve):
///   v >= a_b²/J:  v²/(2 a_b) + v a_b/(2 J)      (trapezoid)
///   v <  a_b²/J:  v sqrt(v/J)                   (triangle)
/// J = 0 or +inf: no jerk limit, v²/(2 a_b). a_b <= 0 or NaN: +inf.
double stopping_distance(double v, double a_b, double jerk) noexcept;

/// The inverse of stopping_distance: the largest speed that stops within D >= 0 (0 for
/// D <= 0). J = 0 or +inf: sqrt(2 a_b D).
double stopping_speed(double distance, double a_b, double jerk) noexcept;

template <int N>
struct JerkLimiterParams {
  /// J [m/s³ or rad/s³], >= 0; 0 or +inf: off on that axis (pass-through)
  Vec<N> jerk_limit{Vec<N>::Zero()};

  void validate(Validator& v) const;
};

template <int N>
class JerkLimiter {
 public:
  using Params = JerkLimiterParams<N>;

  /// The inputs of one period. make_input() fills the bounds with ±inf and the jerk with
  /// the configured cap.
  struct Input {
    Vec<N> target;       ///< v*[k+1] [m/s]
    Vec<N> accel_lo;     ///< a_lo [m/s²], <= accel_hi (normally <= 0)
    Vec<N> accel_hi;     ///< a_hi [m/s²] (normally >= 0)
    Vec<N> velocity_lo;  ///< v_- [m/s], <= velocity_hi
    Vec<N> velocity_hi;  ///< v_+ [m/s]
    Vec<N> jerk;         ///< this period's cap J [m/s³], >= 0; 0 or +inf: pass-through

    /// Axis i is capped by a finite jerk this period (the bounds then act on its approach).
    bool capped(int i) const noexcept { return jerk[i] > 0.0 && std::isfinite(jerk[i]); }
    /// Axis i comes to rest: target 0, within ±decel, under the jerk cap j.
    void to_rest(int i, double decel, double j) noexcept {
      target[i] = 0.0;
      accel_lo[i] = -decel;
      accel_hi[i] = decel;
      jerk[i] = j;
    }
  };

  struct Output {
    Vec<N> velocity;        ///< v[k+1]
    Vec<N> acceleration;    ///< a[k] = (v[k+1] - v[k]) / T
    AxisMask jerk_limited;  ///< the jerk box was active (a subset of flags.limited)
    /// limited: the output differs from the target (beyond rounding);
    /// invalid: a NaN input, an infinite target, a negative jerk or an inverted interval
    /// (then a steps toward 0 within the jerk box, the velocity follows, bounds are ignored)
    StageFlags flags;
  };

  static Expected<JerkLimiter> create(const Params& params, double period);

  /// One period: chooses a[k] by (J4)-(J6) and advances v. RT-safe.
  [[nodiscard]] Output step(const Input& in) noexcept;

  /// Input for the target with no bounds and the configured jerk cap.
  Input make_input(const Vec<N>& target) const noexcept {
    constexpr double inf = std::numeric_limits<double>::infinity();
    Input in;
    in.target = target;
    in.accel_lo.setConstant(-inf);
    in.accel_hi.setConstant(inf);
    in.velocity_lo.setConstant(-inf);
    in.velocity_hi.setConstant(inf);
    in.jerk = params_.jerk_limit;
    return in;
  }

  /// Sets v[k] and a[k-1]; the previous target becomes the velocity (on target).
  void reset(const Vec<N>& velocity, const Vec<N>& acceleration = Vec<N>::Zero()) noexcept {
    velocity_ = velocity;
    acceleration_ = acceleration;
    target_prev_ = velocity;
  }
  /// The axes of `axes` start again from `velocity`, with a[k-1] = 0 (they were unpowered: the
  /// device coasted) unless `keep` names them (they were driven: a[k-1] stays); the others keep
  /// v[k] and a[k-1]. As reset(), every axis's previous target becomes its velocity. Nothing
  /// changes when `axes` is empty.
  void restart(AxisMask axes, const Vec<N>& velocity, AxisMask keep = {}) noexcept {
    if (!axes.any()) return;
    Vec<N> v = velocity_, a = acceleration_;
    for (int i = 0; i < N; ++i) {
      if (!axes.test(i)) continue;
      v[i] = velocity[i];
      if (!keep.test(i)) a[i] = 0.0;
    }
    reset(v, a);
  }

  const Vec<N>& velocity() const noexcept { return velocity_; }
  const Vec<N>& acceleration() const noexcept { return acceleration_; }
  const Params& params() const noexcept { return params_; }
  double period() const noexcept { return period_; }

 private:
  JerkLimiter(const Params& p, double period);
  Params params_;
  double period_;
  double inv_period_;
  Vec<N> jt_nominal_;     // J T of the configured cap
  Vec<N> inv_u_nominal_;  // 1 / (J T²) of the configured cap
  Vec<N> velocity_{Vec<N>::Zero()};
  Vec<N> acceleration_{Vec<N>::Zero()};
  Vec<N> target_prev_{Vec<N>::Zero()};
};

}  // namespace iad
