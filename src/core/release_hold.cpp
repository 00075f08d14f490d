#include "iad/core/release_hold.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

namespace iad {

template <int N>
Expected<ReleaseHold<N>> ReleaseHold<N>::create(const Params& params, AxisMask has_brake) {
  Validator v;
  params.validate(v);
  v.positive("current_max", params.current_max);
  for (int i = 0; i < N; ++i) {
    v.finite(Validator::indexed("current_lo", i), params.current_lo[i]);
    v.check(params.current_hi[i] >= params.current_lo[i], Validator::indexed("current_hi", i),
            "must be >= current_lo " + format_number(params.current_lo[i]) + " (got " +
                format_number(params.current_hi[i]) + ")");
  }
  if (!v.ok()) return unexpected(v.to_error("release hold"));
  AxisMask axes;
  for (int i = 0; i < N; ++i) {
    const bool gain =
        params.stiffness[i] > 0.0 || params.damping[i] > 0.0 || params.integral[i] > 0.0;
    if (has_brake.test(i) && gain) axes.set(i);
  }
  return ReleaseHold(params, axes);
}

template <int N>
double ReleaseHold<N>::stored_range(int i, double current) const noexcept {
  // NaN (no current known): the lower end, the axis's own weight
  const double lo = params_.current_lo[i];
  return std::isfinite(current) ? clamp(current, lo, params_.current_hi[i]) : lo;
}

template <int N>
double ReleaseHold<N>::start_current(int i, double safe_current) const noexcept {
  return stored_range(i, std::isfinite(stored_[i]) ? stored_[i] : safe_current);
}

template <int N>
void ReleaseHold<N>::step_axes(const Input& in, std::uint32_t todo, Output& out) noexcept {
  constexpr double eps = 1e-9;  // the timer adds up periods
  for (std::uint32_t bits = todo; bits != 0; bits &= bits - 1) {
    const int i = std::countr_zero(bits);
    const std::uint32_t bit = 1u << i;
    if (in.engaged.bits & bit) {
      // the current that held the axis as its brake engaged; the model's gravity otherwise
      stored_[i] = stored_range(i, in.powered.test(i) ? in.last_current[i] : in.safe_current[i]);
    }
    const double v = in.velocity[i];
    const double x = in.position[i];
    if ((in.braked.bits & bit) || !(in.measured.bits & bit) || !std::isfinite(v) ||
        !std::isfinite(x)) {
      active_.bits &= ~bit;
      continue;
    }
    if (in.released.bits & bit) {
      active_.bits |= bit;
      hold_position_[i] = x;
      integral_[i] = std::isfinite(in.current[i]) ? in.current[i] : start_current(i, 0.0);
      open_time_[i] = 0.0;
      open_charge_[i] = 0.0;
      seeded_.bits &= ~bit;
    }
    if (!(active_.bits & bit)) continue;
    const double imax = params_.current_max[i];
    const double e = hold_position_[i] - x;
    integral_[i] = clamp(integral_[i] + params_.integral[i] * in.dt * e, -imax, imax);
    const double u =
        clamp(integral_[i] + params_.stiffness[i] * e - params_.damping[i] * v, -imax, imax);
    const double th = params_.time;
    if (in.open.bits & bit) {
      if (open_time_[i] < th - eps) open_charge_[i] += in.dt * u;  // while the brake is open
      open_time_[i] += in.dt;
    }
    const double t = open_time_[i];
    if (t >= th - eps && !(seeded_.bits & bit)) {
      // the mean current while the brake was open: the momentum the load gains or loses over
      // t_h (a structure that still swings on its mode) averages out of it
      out.seed[i] = t > 0.0 ? open_charge_[i] / t : u;
      seeded_.bits |= bit;
    }
    // then the hold fades into the controller's current over another t_h
    const double w = th > 0.0 ? clamp(2.0 - t / th, 0.0, 1.0) : 0.0;
    out.current[i] = w * u + (1.0 - w) * in.current[i];
    if (w > 0.0) {
      out.active.bits |= bit;
    } else {
      active_.bits &= ~bit;
      stored_[i] = std::numeric_limits<double>::quiet_NaN();  // stored anew at the next brake
    }
  }
}

template class ReleaseHold<1>;
template class ReleaseHold<2>;
template class ReleaseHold<3>;
template class ReleaseHold<4>;
template class ReleaseHold<6>;

}  // namespace iad
