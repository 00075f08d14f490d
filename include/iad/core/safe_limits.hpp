#pragma once
/// The limit functions of IEC 61800-5-2 on the measured state (docs/safety.md):
///
/// <pre>
///   SLS  (SafeSpeed):     |v̂_i| > v_lim,i                                    -> speed-limit
///   SLP  (SafePosition):  x_i + S_i(v̂_i) > x_max,i + tol_i  while v̂_i > v_ss  -> bound-violation
///                         x_i - S_i(-v̂_i) < x_min,i - tol_i while v̂_i < -v_ss
///                         S(v) = v t_r + stopping_distance(v, a_stop, J_stop)  (v > 0; else 0)
///   SDI  (SafePosition):  beyond a bound (x > x_max or x < x_min) only motion away from it:
///                         the commanded velocity toward that bound is clamped to 0
/// </pre>
/// t_r is the reaction time of the chain: the detection period, the command delay and the
/// current loop. A device at rest beyond a bound raises nothing (SDI lets it leave); moving
/// further out raises SLP again. Units: m, m/s, m/s², m/s³, s. RT-safe.

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// SLS: a limit on the measured speed per axis.
template <int N>
class SafeSpeed {
 public:
  static Expected<SafeSpeed> create(const Vec<N>& speed_limit);
  /// The measured axes whose speed exceeds the limit.
  [[nodiscard]] AxisMask step(const Vec<N>& velocity, AxisMask measured) const noexcept;
  const Vec<N>& limit() const noexcept { return limit_; }

 private:
  explicit SafeSpeed(const Vec<N>& limit) : limit_(limit) {}
  Vec<N> limit_;
};

template <int N>
struct SafePositionParams {
  bool enabled{false};                                  ///< on with the virtual limits
  Vec<N> lower{Vec<N>::Constant(-1.0)};                 ///< x_min [m]
  Vec<N> upper{Vec<N>::Constant(1.0)};                  ///< x_max [m]
  Vec<N> tolerance{Vec<N>::Constant(0.03)};             ///< tol [m], >= 0
  Vec<N> stop_decel{Vec<N>::Constant(3.0)};             ///< a_stop [m/s²], > 0
  Vec<N> stop_jerk{Vec<N>::Constant(100.0)};            ///< J_stop [m/s³], > 0
  Vec<N> standstill_velocity{Vec<N>::Constant(0.005)};  ///< v_ss [m/s], >= 0
  Vec<N> reaction_time{Vec<N>::Constant(0.006)};        ///< t_r [s], >= 0
};

/// SLP with SDI.
template <int N>
class SafePosition {
 public:
  using Params = SafePositionParams<N>;
  struct Output {
    AxisMask violation;     ///< SLP: would stop beyond a bound
    AxisMask beyond_upper;  ///< SDI: only motion toward x_min allowed
    AxisMask beyond_lower;  ///< SDI: only motion toward x_max allowed
  };

  static Expected<SafePosition> create(const Params& params);

  [[nodiscard]] Output step(const Vec<N>& position, const Vec<N>& velocity,
                            AxisMask measured) const noexcept;

  /// S_i(v): the distance axis i travels from speed v >= 0 until at rest.
  double braking_distance(int i, double v) const noexcept;

  const Params& params() const noexcept { return params_; }

 private:
  explicit SafePosition(const Params& p) : params_(p) {}
  Params params_;
};

}  // namespace iad
