#include "iad/core/virtual_limits.hpp"

#include <cmath>
#include <limits>

#include "iad/core/jerk_limiter.hpp"

namespace iad {

template <int N>
void VirtualLimitsParams<N>::validate(Validator& v) const {
  if (!enabled) return;
  v.finite("lower", lower);
  v.finite("upper", upper);
  v.non_negative("margin", margin);
  v.positive("band", band);
  v.non_negative("damping", damping);
  v.positive("gain_rate", gain_rate);
  v.check(braking_fraction > 0.0 && braking_fraction <= 1.0, "braking_fraction",
          "must be in (0, 1] (got " + format_number(braking_fraction) + ")");
  v.positive("approach_speed", approach_speed);
  v.non_negative("stiffness", stiffness);
  v.non_negative("hold_bandwidth", hold_bandwidth);
  for (int i = 0; i < N; ++i) {
    const double need = 2.0 * (margin[i] + band[i]);
    if (!(upper[i] - lower[i] > need)) {
      v.fail(Validator::indexed("upper", i),
             "must exceed lower + 2 (margin + band) = " + format_number(lower[i] + need) +
                 " so that the bands do not overlap (got " + format_number(upper[i]) + ")");
    }
  }
}

template <int N>
VirtualLimits<N>::VirtualLimits(const Params& p, const Vec<N>& decel, const Vec<N>& nominal_damping,
                                double period, const Vec<N>& speed_max, const Vec<N>& jerk)
    : params_(p),
      period_(period),
      braking_(p.braking_fraction * decel),
      nominal_damping_(nominal_damping),
      jerk_(jerk) {
  for (int i = 0; i < N; ++i) {
    // how far from a bound the jerk-replanned braking envelope can bind below v_sat + δ
    const double ab = p.braking_fraction * decel[i];
    jerk_reach_[i] = jerk[i] > 0.0 && ab > 0.0
                         ? 1.01 * stopping_distance(speed_max[i], ab, jerk[i]) + 1e-3
                         : 0.0;
  }
}

template <int N>
Expected<VirtualLimits<N>> VirtualLimits<N>::create(const Params& params, const Vec<N>& decel,
                                                    const Vec<N>& nominal_damping, double period,
                                                    const Vec<N>& speed_max, const Vec<N>& jerk) {
  Validator v;
  params.validate(v);
  if (params.enabled) {
    for (int i = 0; i < N; ++i) {
      const double ab = params.braking_fraction * decel[i];
      if (!(ab > 0.0)) {
        v.fail(Validator::indexed("braking_fraction", i),
               "needs a deceleration limit > 0 on this axis (acceleration limits on)");
      } else if (!(period < params.approach_speed[i] / ab)) {
        v.fail(Validator::indexed("approach_speed", i),
               "must exceed T a_b = " + format_number(period * ab) + " m/s (got " +
                   format_number(params.approach_speed[i]) + ")");
      }
      if (params.damping[i] < nominal_damping[i]) {
        v.fail(Validator::indexed("damping", i), "must be >= the admittance damping " +
                                                     format_number(nominal_damping[i]) + " (got " +
                                                     format_number(params.damping[i]) + ")");
      }
    }
  }
  if (!v.ok()) return unexpected(v.to_error("virtual limits"));
  return VirtualLimits(params, decel, nominal_damping, period, speed_max, jerk);
}

template <int N>
typename VirtualLimits<N>::JerkEnvelope VirtualLimits<N>::jerk_envelope() const noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  JerkEnvelope out;
  out.lo.setConstant(-inf);
  out.hi.setConstant(inf);
  if (!params_.enabled) return out;
  for (int i = 0; i < N; ++i) {
    const double j = jerk_[i];
    if (!(j > 0.0 && std::isfinite(j))) continue;
    const double m_up = params_.upper[i] - params_.margin[i];
    const double m_lo = params_.lower[i] + params_.margin[i];
    const double x = reference_[i];
    // farther than its reach from both bounds it cannot bind below v_sat + δ
    if (!(std::fmin(m_up - x, x - m_lo) < jerk_reach_[i])) continue;
    out.hi[i] = stopping_speed(m_up - x, braking_[i], j);
    out.lo[i] = -stopping_speed(x - m_lo, braking_[i], j);
    out.active.set(i);
  }
  return out;
}

template <int N>
void VirtualLimits<N>::reset(const Vec<N>& position) noexcept {
  reference_ = position;
  gate_up_.setOnes();
  gate_lo_.setOnes();
}

template <int N>
double VirtualLimits<N>::envelope(int i, double distance) const noexcept {
  if (!(distance > 0.0)) return 0.0;
  const double ab = braking_[i];
  const double vj = params_.approach_speed[i];
  if (distance <= vj * vj / ab) return ab / vj * distance;
  return std::sqrt(2.0 * ab * distance - vj * vj);
}

template <int N>
typename VirtualLimits<N>::Output VirtualLimits<N>::shape(
    const Vec<N>& force, const Vec<N>& position, const Vec<N>& admittance_velocity) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Output out;
  out.force = force;
  out.damping = nominal_damping_;
  out.velocity_lo.setConstant(-inf);
  out.velocity_hi.setConstant(inf);
  out.velocity_correction.setZero();
  out.force_cancel.setZero();
  if (!params_.enabled) {
    for (int i = 0; i < N; ++i) {
      if (std::isfinite(position[i])) reference_[i] = position[i];
    }
    return out;
  }

  const double step = params_.gain_rate * period_;
  for (int i = 0; i < N; ++i) {
    const double x = position[i];
    const double f = force[i];
    const double w = params_.band[i];
    const double hi = params_.upper[i] - params_.margin[i];
    const double lo = params_.lower[i] + params_.margin[i];
    const bool valid = std::isfinite(x) && std::isfinite(f);
    if (!valid) out.flags.invalid.set(i);

    // distances to the bounds (C20), re-synchronised outside the bands (C21)
    double d_up = hi - reference_[i];
    double d_lo = reference_[i] - lo;
    double xi_up = clamp(d_up / w, 0.0, 1.0);
    double xi_lo = clamp(d_lo / w, 0.0, 1.0);
    if (valid && xi_up == 1.0 && xi_lo == 1.0) {
      reference_[i] = x;
      d_up = hi - x;
      d_lo = x - lo;
      xi_up = clamp(d_up / w, 0.0, 1.0);
      xi_lo = clamp(d_lo / w, 0.0, 1.0);
    }
    if (xi_up < 1.0 || xi_lo < 1.0) {
      out.flags.limited.set(i);
    } else if (valid && gate_up_[i] == 1.0 && gate_lo_[i] == 1.0) {
      // outside both bands with the gates open (the common case): the force passes, the
      // damping is nominal, no spring, no hold; only the envelope remains. Same values as below.
      out.velocity_hi[i] = envelope(i, d_up);
      out.velocity_lo[i] = -envelope(i, d_lo);
      continue;
    }

    // force gate toward the near bound, rate limited (C22), and the optional spring (C23)
    const double s_up = xi_up * xi_up * (3.0 - 2.0 * xi_up);
    const double s_lo = xi_lo * xi_lo * (3.0 - 2.0 * xi_lo);
    gate_up_[i] += clamp(s_up - gate_up_[i], -step, step);
    gate_lo_[i] += clamp(s_lo - gate_lo_[i], -step, step);
    const double f_in = valid ? f : 0.0;
    const double gate = f_in > 0.0 ? gate_up_[i] : gate_lo_[i];
    out.force[i] = f_in * gate - params_.stiffness[i] * w * ((1.0 - xi_up) - (1.0 - xi_lo));
    if (params_.cancel_gated_force) out.force_cancel[i] = (1.0 - gate) * f_in;

    // position-dependent damping (C24)
    const double v = admittance_velocity[i];
    const double xi_dir = v > 0.0 ? xi_up : (v < 0.0 ? xi_lo : 1.0);
    const double r = 1.0 - xi_dir;
    out.damping[i] = nominal_damping_[i] + (params_.damping[i] - nominal_damping_[i]) * r * r;

    // braking envelope (C25) and position hold (C28)
    out.velocity_hi[i] = envelope(i, d_up);
    out.velocity_lo[i] = -envelope(i, d_lo);
    const double rho = 1.0 - std::fmin(xi_up, xi_lo);
    if (valid) out.velocity_correction[i] = rho * params_.hold_bandwidth[i] * (reference_[i] - x);
  }
  return out;
}

template struct VirtualLimitsParams<1>;
template struct VirtualLimitsParams<2>;
template struct VirtualLimitsParams<3>;
template struct VirtualLimitsParams<4>;
template struct VirtualLimitsParams<6>;
template class VirtualLimits<1>;
template class VirtualLimits<2>;
template class VirtualLimits<3>;
template class VirtualLimits<4>;
template class VirtualLimits<6>;

}  // namespace iad
