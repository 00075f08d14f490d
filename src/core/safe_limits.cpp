#include "iad/core/safe_limits.hpp"

#include <cmath>

#include "iad/core/jerk_limiter.hpp"

namespace iad {

template <int N>
Expected<SafeSpeed<N>> SafeSpeed<N>::create(const Vec<N>& speed_limit) {
  Validator v;
  v.positive("speed_limit", speed_limit);
  if (!v.ok()) return unexpected(v.to_error("safe speed"));
  return SafeSpeed(speed_limit);
}

template <int N>
AxisMask SafeSpeed<N>::step(const Vec<N>& velocity, AxisMask measured) const noexcept {
  AxisMask over;
  for (int i = 0; i < N; ++i) {
    if (measured.test(i) && std::fabs(velocity[i]) > limit_[i]) over.set(i);
  }
  return over;
}

template <int N>
Expected<SafePosition<N>> SafePosition<N>::create(const Params& params) {
  Validator v;
  if (params.enabled) {
    v.finite("lower", params.lower);
    v.finite("upper", params.upper);
    v.non_negative("tolerance", params.tolerance);
    v.positive("stop_decel", params.stop_decel);
    v.positive("stop_jerk", params.stop_jerk);
    v.non_negative("standstill_velocity", params.standstill_velocity);
    v.non_negative("reaction_time", params.reaction_time);
  }
  if (!v.ok()) return unexpected(v.to_error("safe position"));
  return SafePosition(params);
}

template <int N>
double SafePosition<N>::braking_distance(int i, double v) const noexcept {
  if (!(v > 0.0)) return 0.0;
  return v * params_.reaction_time[i] +
         stopping_distance(v, params_.stop_decel[i], params_.stop_jerk[i]);
}

template <int N>
typename SafePosition<N>::Output SafePosition<N>::step(const Vec<N>& position,
                                                       const Vec<N>& velocity,
                                                       AxisMask measured) const noexcept {
  Output out;
  if (!params_.enabled) return out;
  for (int i = 0; i < N; ++i) {
    if (!measured.test(i)) continue;
    const double x = position[i];
    const double v = std::isfinite(velocity[i]) ? velocity[i] : 0.0;
    const double vss = params_.standstill_velocity[i];
    if (x > params_.upper[i]) out.beyond_upper.set(i);
    if (x < params_.lower[i]) out.beyond_lower.set(i);
    if ((v > vss && x + braking_distance(i, v) > params_.upper[i] + params_.tolerance[i]) ||
        (v < -vss && x - braking_distance(i, -v) < params_.lower[i] - params_.tolerance[i])) {
      out.violation.set(i);
    }
  }
  return out;
}

#define IAD_INSTANTIATE(N)     \
  template class SafeSpeed<N>; \
  template class SafePosition<N>;
IAD_FOR_EACH_AXES(IAD_INSTANTIATE)
#undef IAD_INSTANTIATE

}  // namespace iad
