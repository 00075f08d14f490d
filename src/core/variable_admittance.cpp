#include "iad/core/variable_admittance.hpp"

#include <cmath>

namespace iad {

template <int N>
void VariableAdmittanceParams<N>::validate(Validator& v) const {
  if (!enabled) return;
  v.positive("damping_min", damping_min);
  v.positive("damping_max", damping_max);
  v.non_negative("accel_gain", accel_gain);
  v.non_negative("decel_gain", decel_gain);
  v.non_negative("speed_deadband", speed_deadband);
  v.positive("damping_rate", damping_rate);
  for (int i = 0; i < N; ++i) {
    if (damping_max[i] < damping_min[i]) {
      v.fail(Validator::indexed("damping_max", i), "must be >= damping_min " +
                                                       format_number(damping_min[i]) + " (got " +
                                                       format_number(damping_max[i]) + ")");
    }
  }
}

template <int N>
void VariableAdmittanceParams<N>::validate_nominal(Validator& v,
                                                   const Vec<N>& nominal_damping) const {
  if (!enabled) return;
  for (int i = 0; i < N; ++i) {
    const double c0 = nominal_damping[i];
    if (damping_min[i] > c0) {
      v.fail(Validator::indexed("damping_min", i), "must be <= the admittance damping " +
                                                       format_number(c0) + " (got " +
                                                       format_number(damping_min[i]) + ")");
    }
    if (damping_max[i] < c0) {
      v.fail(Validator::indexed("damping_max", i), "must be >= the admittance damping " +
                                                       format_number(c0) + " (got " +
                                                       format_number(damping_max[i]) + ")");
    }
  }
}

template <int N>
VariableAdmittance<N>::VariableAdmittance(const Params& p, const Vec<N>& nominal_damping,
                                          double period)
    : params_(p), nominal_(nominal_damping), period_(period), damping_(nominal_damping) {}

template <int N>
Expected<VariableAdmittance<N>> VariableAdmittance<N>::create(const Params& params,
                                                              const Vec<N>& nominal_damping,
                                                              double period) {
  Validator v;
  v.check(period > 0.0 && std::isfinite(period), "period",
          "must be > 0 s (got " + format_number(period) + ")");
  params.validate(v);
  params.validate_nominal(v, nominal_damping);
  if (!v.ok()) return unexpected(v.to_error("variable admittance"));
  return VariableAdmittance(params, nominal_damping, period);
}

template <int N>
void VariableAdmittance<N>::reset(const Vec<N>& velocity) noexcept {
  damping_ = nominal_;
  for (int i = 0; i < N; ++i) {
    velocity_[i] = std::isfinite(velocity[i]) ? velocity[i] : 0.0;
  }
}

template <int N>
typename VariableAdmittance<N>::Output VariableAdmittance<N>::step(
    const Vec<N>& velocity) noexcept {
  const Params& p = params_;
  Output out;
  for (int i = 0; i < N; ++i) {
    const double v = velocity[i];
    const double c0 = nominal_[i];
    // a non-finite velocity: nominal damping, and the intent starts anew
    if (!std::isfinite(v)) {
      damping_[i] = c0;
      velocity_[i] = 0.0;
      out.acceleration[i] = 0.0;
      out.damping[i] = c0;
      out.flags.invalid.set(i);
      continue;
    }
    // the intent: the admittance's own acceleration over the last period
    const double a = (v - velocity_[i]) / period_;
    velocity_[i] = v;
    out.acceleration[i] = a;
    double target = c0;
    if (std::fabs(v) > p.speed_deadband[i]) {
      if (v * a > 0.0) {
        target = std::fmax(p.damping_min[i], c0 - p.accel_gain[i] * std::fabs(a));
        out.accelerating.set(i);
      } else {
        target = std::fmin(p.damping_max[i], c0 + p.decel_gain[i] * std::fabs(a));
        out.decelerating.set(i);
      }
    }
    // the rate bound
    const double step_max = p.damping_rate[i] * period_;
    const double dc = target - damping_[i];
    if (std::fabs(dc) > step_max) out.rate_limited.set(i);
    damping_[i] += std::fmax(-step_max, std::fmin(step_max, dc));
    out.damping[i] = damping_[i];
  }
  out.flags.limited = out.rate_limited;
  return out;
}

template struct VariableAdmittanceParams<1>;
template struct VariableAdmittanceParams<2>;
template struct VariableAdmittanceParams<3>;
template struct VariableAdmittanceParams<4>;
template struct VariableAdmittanceParams<6>;
template class VariableAdmittance<1>;
template class VariableAdmittance<2>;
template class VariableAdmittance<3>;
template class VariableAdmittance<4>;
template class VariableAdmittance<6>;

}  // namespace iad
