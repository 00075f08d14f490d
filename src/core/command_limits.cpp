#include "iad/core/command_limits.hpp"

#include <cmath>

namespace iad {

template <int N>
void DriveParams<N>::validate(Validator& v) const {
  v.positive("force_constant", force_constant);
  v.positive("current_max", current_max);
  v.non_negative("current_rate_max", current_rate_max);
  v.in_range("current_time_constant", current_time_constant, 0.0, 0.1);
}

template <int N>
Expected<CommandLimits<N>> CommandLimits<N>::create(const Params& params, double period) {
  Validator v;
  params.validate(v);
  v.positive("period", period);
  if (!v.ok()) return unexpected(v.to_error("command limits"));
  return CommandLimits(params, period);
}

template <int N>
typename CommandLimits<N>::Output CommandLimits<N>::step(const Vec<N>& current) noexcept {
  Output out;
  for (int i = 0; i < N; ++i) {
    double u = current[i];
    if (!std::isfinite(u)) {
      u = 0.0;
      out.flags.invalid.set(i);
    }
    const double imax = params_.current_max[i];
    if (u > imax || u < -imax) {
      u = clamp(u, -imax, imax);
      out.flags.limited.set(i);
    }
    const double r = params_.current_rate_max[i];
    if (r > 0.0) {
      const double du = r * period_;
      const double lo = previous_[i] - du, hi = previous_[i] + du;
      if (u < lo || u > hi) {
        u = clamp(u, lo, hi);
        out.flags.limited.set(i);
      }
    }
    out.current[i] = u;
  }
  previous_ = out.current;
  return out;
}

template struct DriveParams<1>;
template struct DriveParams<2>;
template struct DriveParams<3>;
template struct DriveParams<4>;
template struct DriveParams<6>;
template class CommandLimits<1>;
template class CommandLimits<2>;
template class CommandLimits<3>;
template class CommandLimits<4>;
template class CommandLimits<6>;

}  // namespace iad
