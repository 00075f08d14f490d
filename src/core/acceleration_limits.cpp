#include "iad/core/acceleration_limits.hpp"
#include "iad/core/fast_math.hpp"

#include <cmath>
#include <limits>

namespace iad {

template <int N>
void AccelerationLimitsParams<N>::validate(Validator& v) const {
  if (mode == AccelerationLimitMode::Off) return;
  v.positive("accel", accel);
  v.positive("decel", decel);
  if (mode != AccelerationLimitMode::Basic) v.positive("gamma", gamma);
}

template <int N>
Expected<AccelerationLimits<N>> AccelerationLimits<N>::create(const Params& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("acceleration limits"));
  return AccelerationLimits(params);
}

namespace {
// h(z) = 1 - e^{-z}(1 + z) for z > 0, else 0: C¹ ramp from 0 to 1 (strict mode,
// docs/control_law.md#acceleration-limits)
double ramp(double z) noexcept {
  return z <= 0.0 ? 0.0 : 1.0 - exp_neg(z) * (1.0 + z);
}
}  // namespace

template <int N>
typename AccelerationLimits<N>::Interval AccelerationLimits<N>::interval(
    const Vec<N>& velocity) const noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Interval out;
  for (int i = 0; i < N; ++i) {
    const double ap = params_.accel[i];
    const double am = params_.decel[i];
    const double v = velocity[i];
    if (params_.mode == AccelerationLimitMode::Off) {
      out.lo[i] = -inf;
      out.hi[i] = inf;
      continue;
    }
    if (!std::isfinite(v)) {
      const double a = std::fmin(ap, am);
      out.lo[i] = -a;
      out.hi[i] = a;
      out.flags.invalid.set(i);
      continue;
    }
    switch (params_.mode) {
      case AccelerationLimitMode::Basic:
        out.hi[i] = v >= 0.0 ? ap : am;
        out.lo[i] = v <= 0.0 ? -ap : -am;
        break;
      case AccelerationLimitMode::Smooth: {
        const double zeta = sign(v) * one_minus_exp_neg(params_.gamma[i] * std::fabs(v));
        const double mean = 0.5 * (ap + am);
        const double half = 0.5 * (ap - am);
        out.hi[i] = mean + half * zeta;
        out.lo[i] = -(mean - half * zeta);
        break;
      }
      case AccelerationLimitMode::Strict: {
        const double g = params_.gamma[i];
        out.hi[i] = ap + (am - ap) * ramp(-g * v);
        out.lo[i] = -(ap + (am - ap) * ramp(g * v));
        break;
      }
      case AccelerationLimitMode::Off:
        break;
    }
  }
  return out;
}

template struct AccelerationLimitsParams<1>;
template struct AccelerationLimitsParams<2>;
template struct AccelerationLimitsParams<3>;
template struct AccelerationLimitsParams<4>;
template struct AccelerationLimitsParams<6>;
template class AccelerationLimits<1>;
template class AccelerationLimits<2>;
template class AccelerationLimits<3>;
template class AccelerationLimits<4>;
template class AccelerationLimits<6>;

}  // namespace iad
