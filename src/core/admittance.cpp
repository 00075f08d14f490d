#include "iad/core/admittance.hpp"
#include "iad/core/fast_math.hpp"

#include <cmath>

namespace iad {

template <int N>
void AdmittanceParams<N>::validate(Validator& v) const {
  v.positive("mass", mass);
  v.non_negative("damping", damping);
}

double zoh_factor(double z) noexcept {
  if (std::fabs(z) < 1e-5) return 1.0 - z * (0.5 - z / 6.0);
  return z > 0.0 ? one_minus_exp_neg(z) / z : -std::expm1(-z) / z;
}

template <int N>
Admittance<N>::Admittance(const Params& p, double period) : params_(p), period_(period) {
  for (int i = 0; i < N; ++i)
    phi_nominal_[i] = zoh_factor(p.damping[i] * period / p.mass[i]);
}

template <int N>
Expected<Admittance<N>> Admittance<N>::create(const Params& params, double period) {
  Validator v;
  params.validate(v);
  v.positive("period", period);
  if (!v.ok()) return unexpected(v.to_error("admittance"));
  return Admittance(params, period);
}

template <int N>
typename Admittance<N>::Output Admittance<N>::step(const Vec<N>& force) noexcept {
  return step(make_input(force));
}

template <int N>
typename Admittance<N>::Output Admittance<N>::step(const Input& in) noexcept {
  Output out;
  const double t = period_;
  for (int i = 0; i < N; ++i) {
    double f = in.force[i];
    double c = in.damping[i];
    if (!std::isfinite(f)) {
      f = 0.0;
      out.flags.invalid.set(i);
    }
    if (!(c >= 0.0) || !std::isfinite(c)) {
      c = params_.damping[i];
      out.flags.invalid.set(i);
    }
    const double m = params_.mass[i];
    const double v = velocity_[i];

    // exact ZOH acceleration (C7); φ recomputed only when the damping differs from nominal
    const double phi = c == params_.damping[i] ? phi_nominal_[i] : zoh_factor(c * t / m);
    const double a_free = phi * (f - c * v) / m;

    // acceleration interval (C18); a NaN bound leaves the acceleration unconstrained
    double a = a_free;
    if (a < in.accel_lo[i]) {
      a = in.accel_lo[i];
      out.accel_limited.set(i);
    } else if (a > in.accel_hi[i]) {
      a = in.accel_hi[i];
      out.accel_limited.set(i);
    }

    // integrate (C8) and apply the velocity interval
    double v_next = v + t * a;
    if (v_next > in.velocity_hi[i]) {
      v_next = in.velocity_hi[i];
      out.velocity_limited.set(i);
    } else if (v_next < in.velocity_lo[i]) {
      v_next = in.velocity_lo[i];
      out.velocity_limited.set(i);
    }
    if (!std::isfinite(v_next)) {  // only reachable through non-finite bounds
      v_next = v;
      out.flags.invalid.set(i);
    }

    if (std::fabs(f) < std::fabs(force_[i])) out.force_falling.set(i);
    force_[i] = f;
    out.accel_free[i] = a_free;
    out.accel[i] = (v_next - v) / t;
    out.velocity[i] = v_next;
    velocity_[i] = v_next;
  }
  if (out.accel_limited.any() || out.velocity_limited.any()) {
    out.flags.limited.bits = out.accel_limited.bits | out.velocity_limited.bits;
  }
  return out;
}

template struct AdmittanceParams<1>;
template struct AdmittanceParams<2>;
template struct AdmittanceParams<3>;
template struct AdmittanceParams<4>;
template struct AdmittanceParams<6>;
template class Admittance<1>;
template class Admittance<2>;
template class Admittance<3>;
template class Admittance<4>;
template class Admittance<6>;

}  // namespace iad
