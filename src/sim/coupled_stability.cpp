#include "iad/sim/coupled_stability.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

namespace iad::sim {

namespace {

using C = std::complex<double>;

// the 2nd-order Butterworth low-pass (Lowpass2); 1 when off
C lowpass2(C s, double hz) {
  if (!(hz > 0.0)) return 1.0;
  const double w = 2.0 * std::numbers::pi * hz;
  return w * w / (s * s + std::numbers::sqrt2 * w * s + w * w);
}

// the frequencies of the argument principle: log-spaced from 1e-3 rad/s to the Nyquist frequency
std::vector<double> frequencies(double period) {
  constexpr int kPoints = 40000;
  const double lo = std::log(1e-3), hi = std::log(std::numbers::pi / period);
  std::vector<double> w(kPoints);
  for (int k = 0; k < kPoints; ++k)
    w[static_cast<std::size_t>(k)] = std::exp(lo + (hi - lo) * k / (kPoints - 1));
  return w;
}

// zeros of 1 + Y Z_h with Re s > 0: Y is stable and Z_h has its pole at 0. Along s = jω the
// phase of 1 + L turns by D, the half circle around 0 by -π, the mirror image by D again:
// Z = -(2 D - π) / (2 π)
int rhp_zeros(const std::vector<double>& w, const std::vector<C>& y, double k, double b, double m) {
  double turned = 0.0;
  double last = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const C s(0.0, w[i]);
    const double phase = std::arg(1.0 + y[i] * (m * s + b + k / s));
    if (i > 0) {
      double d = phase - last;
      while (d > std::numbers::pi)
        d -= 2.0 * std::numbers::pi;
      while (d < -std::numbers::pi)
        d += 2.0 * std::numbers::pi;
      turned += d;
    }
    last = phase;
  }
  return static_cast<int>(
      std::lround(-(2.0 * turned - std::numbers::pi) / (2.0 * std::numbers::pi)));
}

}  // namespace

std::complex<double> handle_admittance(const ControllerParams<4>& c, const SimulatedDeviceParams& d,
                                       int axis, ControllerType law, double omega) {
  const auto i = static_cast<std::size_t>(axis);
  const AxisPlantParams& a = d.plant.axes[i];
  const double t = c.period;
  const C s(0.0, omega);
  const double m1 = a.drive_fraction * a.mass;
  const double m2_0 = (1.0 - a.drive_fraction) * a.mass;
  const double mu = m1 * m2_0 / (m1 + m2_0);
  const double m2 = m2_0 + d.plant.payload * a.payload_inertia;  // the spring set at zero (S1)
  const double wm = 2.0 * std::numbers::pi * a.mode_frequency_hz;
  const C zs = wm * wm * mu / s + 2.0 * a.mode_damping_ratio * wm * mu;
  const C act = std::exp(-s * ((d.plant.command_delay + 0.5) * t)) /
                (a.current_time_constant * s + 1.0);  // the delay, the ZOH, the drive
  const C hv = std::exp(-s * (0.5 * t));              // v̂ = (x[k] - x[k-1]) / T
  const C vd = lowpass2(s, c.force.lowpass_hz[axis]) /
               (c.admittance.mass[axis] * s + c.admittance.damping[axis]);  // V_d / F_H
  const double kf = c.drive.force_constant[axis];
  C p, q;
  if (law == ControllerType::ComputedTorque) {
    const auto& ct = c.computed_torque;
    const C ff = (ct.beta_inertia[axis] * c.model.mass[axis] * s +
                  ct.beta_friction[axis] * c.model.viscous[axis]) *
                 vd;
    const double rho_h = ct.force_feedforward ? 1.0 : 0.0;
    p = act *
        (lowpass2(s, ct.model_lowpass_hz[axis]) * (ff - rho_h) + kf * ct.feedback_gain[axis] * vd);
    q = act * kf * ct.feedback_gain[axis] * hv;
  } else {
    p = act * kf * c.pid.kp[axis] * vd;
    q = act * kf * c.pid.kp[axis] * hv;
  }
  const C a1 = m1 * s + a.viscous + zs + q;
  return (p * zs + a1) / (a1 * (m2 * s + zs) - zs * zs);
}

Expected<CoupledLoop> coupled_loop(const ControllerParams<4>& c, const SimulatedDeviceParams& d,
                                   int axis, ControllerType law, double arm_damping,
                                   double arm_mass) {
  if (axis < 0 || axis >= 4)
    return unexpected(ErrorCode::InvalidArgument, "coupled loop: axis out of range");
  if (law != ControllerType::Pid && law != ControllerType::ComputedTorque)
    return unexpected(ErrorCode::InvalidArgument,
                      "coupled loop: the law is PID or computed torque");
  if (!(arm_damping >= 0.0) || !(arm_mass >= 0.0) || !std::isfinite(arm_damping) ||
      !std::isfinite(arm_mass)) {
    return unexpected(ErrorCode::InvalidArgument, "coupled loop: the arm is finite and >= 0");
  }
  const std::vector<double> w = frequencies(c.period);
  std::vector<C> y(w.size());
  CoupledLoop out;
  out.min_re_y = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < w.size(); ++k) {
    y[k] = handle_admittance(c, d, axis, law, w[k]);
    if (y[k].real() < out.min_re_y) {
      out.min_re_y = y[k].real();
      out.min_re_y_hz = w[k] / (2.0 * std::numbers::pi);
    }
  }
  // the onset by bisection on log K_a, where the loop is stable at 100 N/m and not at 2e4
  double lo = 100.0, hi = 2e4;
  if (rhp_zeros(w, y, lo, arm_damping, arm_mass) != 0) {
    out.onset_stiffness = lo;
    return out;
  }
  if (rhp_zeros(w, y, hi, arm_damping, arm_mass) == 0) {
    out.onset_stiffness = std::numeric_limits<double>::infinity();
    return out;
  }
  for (int k = 0; k < 40; ++k) {
    const double mid = std::sqrt(lo * hi);
    (rhp_zeros(w, y, mid, arm_damping, arm_mass) == 0 ? lo : hi) = mid;
  }
  out.onset_stiffness = hi;
  return out;
}

}  // namespace iad::sim
