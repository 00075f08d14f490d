#include "iad/core/jerk_limiter.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace iad {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Hinv (J3), inline for step(): |h| <= 1 is the common case near the target (u = h, no sqrt);
// m from the truncation of a non-negative double (no libm floor call)
inline double ramp_sum_inverse(double h) noexcept {
  const double x = std::fabs(h);
  if (!(x > 1.0)) return h;
  double u;
  if (x < 1e30) {
    const double m =
        static_cast<double>(static_cast<std::int64_t>(0.5 * (std::sqrt(8.0 * x + 1.0) - 1.0)));
    u = (x + 0.5 * m * (m + 1.0)) / (m + 1.0);
  } else {
    // H(u) = u²/2 + u/2 + f(1 - f)/2 (f the fraction of u): u = sqrt(2h) - 1/2 to 1e-30
    u = std::sqrt(2.0 * (x < 1e300 ? x : 1e300)) - 0.5;
  }
  return std::copysign(u, h);
}

// true when H(u) <= room for sure: H(u) <= u(u+1)/2 + 1/8 for u >= 0, H(u) <= u for u < 0
// (a velocity bound this far away cannot bind the largest admissible acceleration)
inline bool ramp_within(double u, double room) noexcept {
  return room >= (u > 0.0 ? 0.5 * u * (u + 1.0) + 0.125 : u);
}

}  // namespace

double jerk_ramp_sum(double u) noexcept {
  const double x = std::fabs(u);
  const double m = std::floor(x);
  return std::copysign((m + 1.0) * x - 0.5 * m * (m + 1.0), u);
}

double jerk_ramp_sum_inverse(double h) noexcept {
  return ramp_sum_inverse(h);
}

double stopping_distance(double v, double a_b, double jerk) noexcept {
  const double s = std::fabs(v);
  if (!(a_b > 0.0) || std::isnan(s) || std::isnan(jerk)) return kInf;
  if (!(jerk > 0.0) || jerk == kInf) return s * s / (2.0 * a_b);
  // trapezoid once the braking reaches a_b (v >= a_b²/J), else triangle
  if (s * jerk >= a_b * a_b) return s * s / (2.0 * a_b) + s * a_b / (2.0 * jerk);
  return s * std::sqrt(s / jerk);
}

double stopping_speed(double distance, double a_b, double jerk) noexcept {
  if (!(distance > 0.0) || !(a_b > 0.0) || std::isnan(jerk)) return 0.0;
  if (distance == kInf) return kInf;
  if (!(jerk > 0.0) || jerk == kInf) return std::sqrt(2.0 * a_b * distance);
  // triangle up to D_c = a_b³/J²: D = v^{3/2}/sqrt(J)
  const double d_c = a_b * a_b * a_b / (jerk * jerk);
  if (distance <= d_c) {
    const double c = std::cbrt(distance);
    return c * c * std::cbrt(jerk);
  }
  // trapezoid: v² + v a_b²/J - 2 a_b D = 0, the positive root in its stable form
  const double b = a_b * a_b / jerk;
  const double q = 2.0 * a_b * distance;
  return 2.0 * q / (b + std::sqrt(b * b + 4.0 * q));
}

template <int N>
void JerkLimiterParams<N>::validate(Validator& v) const {
  for (int i = 0; i < N; ++i) {
    const double j = jerk_limit[i];
    v.check(j >= 0.0, Validator::indexed("jerk_limit", i),
            "must be >= 0, 0 or inf for off (got " + format_number(j) + ")");
  }
}

template <int N>
JerkLimiter<N>::JerkLimiter(const Params& p, double period)
    : params_(p), period_(period), inv_period_(1.0 / period) {
  for (int i = 0; i < N; ++i) {
    jt_nominal_[i] = p.jerk_limit[i] * period;
    inv_u_nominal_[i] = 1.0 / (jt_nominal_[i] * period);
  }
}

template <int N>
Expected<JerkLimiter<N>> JerkLimiter<N>::create(const Params& params, double period) {
  Validator v;
  params.validate(v);
  v.positive("period", period);
  if (!v.ok()) return unexpected(v.to_error("jerk limiter"));
  return JerkLimiter(params, period);
}

template <int N>
typename JerkLimiter<N>::Output JerkLimiter<N>::step(const Input& in) noexcept {
  Output out;
  const double t = period_;
  for (int i = 0; i < N; ++i) {
    const double target = in.target[i];
    const double v = velocity_[i];
    const double a_prev = acceleration_[i];
    const double j = in.jerk[i];
    const double a_lo = in.accel_lo[i];
    const double a_hi = in.accel_hi[i];
    const double v_lo = in.velocity_lo[i];
    const double v_hi = in.velocity_hi[i];
    double a = 0.0;
    double v_next = v;
    bool safe = !(std::isfinite(target) && j >= 0.0 && a_lo <= a_hi && a_lo < kInf &&
                  a_hi > -kInf && v_lo <= v_hi && v_lo < kInf && v_hi > -kInf);

    // the cap of this period; a nominal cap uses the values computed at construction
    const bool nominal = j == params_.jerk_limit[i];
    const double jt = nominal ? jt_nominal_[i] : j * t;
    const double inv_u = nominal ? inv_u_nominal_[i] : 1.0 / (jt * t);

    if (safe) {
      // invalid input: the safe output below
    } else if (!(jt > 0.0 && jt < kInf && inv_u < kInf)) {
      // cap off (J = 0 or inf): pass-through inside the velocity interval
      v_next = std::min(std::max(target, v_lo), v_hi);
      a = (v_next - v) / t;
      if (v_next != target) out.flags.limited.set(i);
    } else {
      // tracking in error coordinates (J4): the target assumed to keep its acceleration a*
      const double a_star = (target - target_prev_[i]) * inv_period_;
      const double e = v - target_prev_[i];
      const double a_goal = a_star - jt * ramp_sum_inverse(e * inv_u);

      // the acceleration interval, then the velocity interval planned with the jerk (J5),
      // skipped when the largest admissible acceleration ramps down within it
      a = std::min(std::max(a_goal, a_lo), a_hi);
      const double inv_jt = inv_u * t;
      const double room_lo = (v - v_lo) * inv_u;
      if (!ramp_within((jt - a_prev) * inv_jt, room_lo)) {
        a = std::max(a, -jt * ramp_sum_inverse(room_lo));
      }
      const double room_hi = (v_hi - v) * inv_u;
      if (!ramp_within((a_prev + jt) * inv_jt, room_hi)) {
        a = std::min(a, jt * ramp_sum_inverse(room_hi));
      }

      // the jerk box (J1), last
      const double a_box = std::min(std::max(a, a_prev - jt), a_prev + jt);
      if (a_box != a) out.jerk_limited.set(i);
      a = a_box;
      v_next = v + t * a;
      const double tol = 64.0 * std::numeric_limits<double>::epsilon() *
                         (std::fabs(target) + std::fabs(v) + t * std::fabs(a));
      if (a_star == 0.0 && v_next != target && std::fabs(v_next - target) <= tol) {
        // the last step onto a constant target lands on it exactly (a rest is a rest)
        const double a_exact = (target - v) * inv_period_;
        if (std::fabs(a_exact - a_prev) <= jt) {
          a = a_exact;
          v_next = target;
        }
      }
      if (a_box != a_goal || !(std::fabs(v_next - target) <= tol)) out.flags.limited.set(i);
    }
    if (!safe && !(std::isfinite(a) && std::isfinite(v_next))) safe = true;  // overflow only

    if (safe) {
      // invalid input: a steps toward 0 within the jerk box (the configured cap if this
      // period's is unusable), the velocity follows, the bounds are ignored
      double box = j > 0.0 && j < kInf ? j * t : jt_nominal_[i];
      if (!(box > 0.0 && box < kInf)) box = kInf;
      a = std::min(std::max(0.0, a_prev - box), a_prev + box);
      v_next = v + t * a;
      if (!(std::isfinite(a) && std::isfinite(v_next))) {
        a = 0.0;
        v_next = v;
      }
      out.flags.invalid.set(i);
    }

    out.velocity[i] = v_next;
    out.acceleration[i] = a;
    velocity_[i] = v_next;
    acceleration_[i] = a;
    target_prev_[i] = std::isfinite(target) ? target : v_next;
  }
  return out;
}

template struct JerkLimiterParams<1>;
template struct JerkLimiterParams<2>;
template struct JerkLimiterParams<3>;
template struct JerkLimiterParams<4>;
template struct JerkLimiterParams<6>;
template class JerkLimiter<1>;
template class JerkLimiter<2>;
template class JerkLimiter<3>;
template class JerkLimiter<4>;
template class JerkLimiter<6>;

}  // namespace iad
