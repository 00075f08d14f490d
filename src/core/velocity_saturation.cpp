#include "iad/core/velocity_saturation.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace iad {

namespace {
constexpr double kSqrt2 = std::numbers::sqrt2;
// cubic, normalised (C13)
constexpr double kC2 = 3.0 * kSqrt2 - 5.0;
constexpr double kC3 = 3.0 - 2.0 * kSqrt2;
// quintic, normalised (C14)
constexpr double kA5 = 10.0 * kSqrt2 - 16.0;
constexpr double kB5 = 23.0 - 15.0 * kSqrt2;
constexpr double kC5 = 6.0 * kSqrt2 - 9.0;
}  // namespace

template <int N>
void VelocitySaturationParams<N>::validate(Validator& v) const {
  v.positive("limit", limit);
  for (int i = 0; i < N; ++i) {
    v.in_range(Validator::indexed("delta", i), delta[i], 0.0, kSqrt2 * limit[i]);
  }
}

ShapedVelocity shape_velocity(SaturationShape shape, double v, double limit,
                              double delta) noexcept {
  const double mag = std::fabs(v);
  const double sgn = sign(v);
  if (shape == SaturationShape::None) return {v, 1.0};
  if (shape == SaturationShape::Clamp || delta <= 0.0) {
    return mag <= limit ? ShapedVelocity{v, 1.0} : ShapedVelocity{sgn * limit, 0.0};
  }
  const double v1 = limit - delta / kSqrt2;
  const double v2 = limit + delta;
  if (mag <= v1) return {v, 1.0};
  if (mag >= v2) return {sgn * limit, 0.0};
  const double len = v2 - v1;
  const double u = (mag - v1) / len;
  double value, slope;
  if (shape == SaturationShape::Cubic) {
    value = v1 + len * u * (1.0 + u * (kC2 + u * kC3));
    slope = 1.0 + u * (2.0 * kC2 + u * 3.0 * kC3);
  } else {
    const double u2 = u * u;
    value = v1 + len * u * (1.0 + u2 * (kA5 + u * (kB5 + u * kC5)));
    slope = 1.0 + u2 * (3.0 * kA5 + u * (4.0 * kB5 + u * 5.0 * kC5));
  }
  return {sgn * value, slope};
}

template <int N>
VelocitySaturation<N>::VelocitySaturation(const Params& p) : params_(p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < N; ++i) {
    switch (p.shape) {
      case SaturationShape::None:
        windup_bound_[i] = inf;
        linear_limit_[i] = inf;
        break;
      case SaturationShape::Clamp:
        windup_bound_[i] = p.anti_windup ? p.limit[i] : inf;
        linear_limit_[i] = p.limit[i];
        break;
      case SaturationShape::Cubic:
      case SaturationShape::Quintic:
        windup_bound_[i] = p.anti_windup ? p.limit[i] + p.delta[i] : inf;
        linear_limit_[i] = p.limit[i] - p.delta[i] / kSqrt2;
        break;
    }
  }
}

template <int N>
Expected<VelocitySaturation<N>> VelocitySaturation<N>::create(const Params& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("velocity saturation"));
  return VelocitySaturation(params);
}

template <int N>
typename VelocitySaturation<N>::Output VelocitySaturation<N>::apply(
    const Vec<N>& v) const noexcept {
  Output out;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) {
      out.velocity[i] = 0.0;
      out.flags.invalid.set(i);
      continue;
    }
    if (std::fabs(v[i]) <= linear_limit_[i]) {
      out.velocity[i] = v[i];
      continue;
    }
    out.velocity[i] = shape_velocity(params_.shape, v[i], params_.limit[i], params_.delta[i]).value;
    out.flags.limited.set(i);
  }
  return out;
}

template struct VelocitySaturationParams<1>;
template struct VelocitySaturationParams<2>;
template struct VelocitySaturationParams<3>;
template struct VelocitySaturationParams<4>;
template struct VelocitySaturationParams<6>;
template class VelocitySaturation<1>;
template class VelocitySaturation<2>;
template class VelocitySaturation<3>;
template class VelocitySaturation<4>;
template class VelocitySaturation<6>;

}  // namespace iad
