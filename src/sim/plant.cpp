#include "iad/sim/plant.hpp"

#include <cmath>
#include <numbers>

namespace iad::sim {

void AxisPlantParams::validate(Validator& v) const {
  v.check(mass > 0.0 && mass <= 1e5, "mass",
          "must be in (0, 1e5] (got " + format_number(mass) + ")");
  v.check(drive_fraction > 0.0 && drive_fraction < 1.0, "drive_fraction",
          "must be in (0, 1) (got " + format_number(drive_fraction) + ")");
  v.in_range("viscous", viscous, 0.0, 1e5);
  v.in_range("coulomb", coulomb, 0.0, 1e4);
  v.in_range("stiction_ratio", stiction_ratio, 1.0, 5.0);
  v.check(stribeck_velocity > 0.0 && stribeck_velocity <= 1.0, "stribeck_velocity",
          "must be in (0, 1] (got " + format_number(stribeck_velocity) + ")");
  v.check(stick_velocity > 0.0 && stick_velocity <= 0.01, "stick_velocity",
          "must be in (0, 0.01] (got " + format_number(stick_velocity) + ")");
  v.check(mode_frequency_hz > 0.0 && mode_frequency_hz <= 200.0, "mode_frequency_hz",
          "must be in (0, 200] (got " + format_number(mode_frequency_hz) + ")");
  v.in_range("mode_damping_ratio", mode_damping_ratio, 0.0, 2.0);
  v.check(force_constant > 0.0 && force_constant <= 1e4, "force_constant",
          "must be in (0, 1e4] (got " + format_number(force_constant) + ")");
  v.check(current_max > 0.0 && current_max <= 1e3, "current_max",
          "must be in (0, 1e3] (got " + format_number(current_max) + ")");
  v.in_range("current_time_constant", current_time_constant, 0.0, 0.1);
  v.in_range("gravity", gravity, 0.0, 20.0);
  v.in_range("payload_inertia", payload_inertia, 0.0, 100.0);
  v.finite("initial_position", initial_position);
  v.in_range("brake_force", brake_force, 0.0, 1e5);
  v.in_range("brake_delay", brake_delay, 0.0, 1.0);
  v.check(quick_stop_deceleration > 0.0 && quick_stop_deceleration <= 1e3,
          "quick_stop_deceleration",
          "must be in (0, 1e3] (got " + format_number(quick_stop_deceleration) + ")");
}

AxisPlantParams default_axis_plant(int axis) noexcept {
  AxisPlantParams p;  // x: Table 1 measured set (f_v identified), f_fl 8 Hz, at 1.65 m
  switch (axis) {
    case 1:  // y: Table 1 measured set (f_v identified), f_fl 10 Hz, mid-stroke of 2.15 m
      p.mass = 328.0;
      p.viscous = 32.0;
      p.coulomb = 51.0;
      p.mode_frequency_hz = 10.0;
      p.initial_position = 1.075;
      p.quick_stop_deceleration = 2.4;
      break;
    case 2:  // z: placeholder M_Z = 150 kg, ball-screw drive, gravity
      p.mass = 150.0;
      p.viscous = 300.0;
      p.coulomb = 60.0;
      p.mode_frequency_hz = 12.0;
      p.force_constant = 200.0;
      p.gravity = 9.81;
      p.brake_force = 4000.0;  // 1.5 times the weight at full payload, (150 + 113) g
      p.initial_position = 0.26;
      p.quick_stop_deceleration = 3.0;
      break;
    case 3:  // theta: placeholder J = 30 kg m^2 + m_p r_p^2, r_p = 0.3 m
      p.mass = 30.0;
      p.viscous = 20.0;
      p.coulomb = 6.0;
      p.stribeck_velocity = 0.02;
      p.mode_frequency_hz = 6.0;
      p.force_constant = 5.0;
      p.payload_inertia = 0.09;
      p.initial_position = 0.0;
      p.quick_stop_deceleration = 1.6;
      break;
    default:
      break;
  }
  return p;
}

AxisPlant::AxisPlant(const Params& p, double payload, double substep) : params_(p), h_(substep) {
  const double m1 = p.drive_fraction * p.mass;
  const double m2_0 = (1.0 - p.drive_fraction) * p.mass;
  const double mu0 = m1 * m2_0 / (m1 + m2_0);
  const double w = 2.0 * std::numbers::pi * p.mode_frequency_hz;
  m1_ = m1;
  inv_m1_ = 1.0 / m1;
  k_ = w * w * mu0;
  d_ = 2.0 * p.mode_damping_ratio * w * mu0;
  fs_ = p.stiction_ratio * p.coulomb;
  current_decay_ =
      p.current_time_constant > 0.0 ? std::exp(-substep / p.current_time_constant) : 0.0;
  // e^{-36} (f_s - f_c) is below 1e-15 f_c: beyond 6 v_str the exponential is skipped
  stribeck_cutoff2_ = 36.0 * p.stribeck_velocity * p.stribeck_velocity;
  set_payload(payload);
  // static equilibrium: the motor holds the weight, the spring carries m_2's share
  const double w2 = ((1.0 - p.drive_fraction) * p.mass + payload_) * p.gravity;
  state_.drive_position = p.initial_position;
  state_.structure_position = p.initial_position - w2 / k_;
  state_.current = hold_current();
  state_.stuck = true;
  if (p.brake_force > 0.0) {
    // a device at power-up rests on its spring-applied brake, without current
    state_.brake_engaged = brake_commanded_ = true;
    state_.current = 0.0;
  }
}

Expected<AxisPlant> AxisPlant::create(const Params& params, double payload, double substep) {
  Validator v;
  params.validate(v);
  v.check(payload >= 0.0 && payload <= 1e4, "payload",
          "must be in [0, 1e4] (got " + format_number(payload) + ")");
  v.check(substep > 0.0 && substep <= 0.01, "substep",
          "must be in (0, 0.01] s (got " + format_number(substep) + ")");
  if (v.ok()) {
    // explicit coupling: stable for ω h < 2; keep a wide margin for accuracy
    const double w = 2.0 * std::numbers::pi * params.mode_frequency_hz;
    v.check(w * substep < 0.5, "mode_frequency_hz",
            "2π f_fl h must be < 0.5 for the substep h = " + format_number(substep) + " s (got " +
                format_number(w * substep) + ")");
    const double m1 = params.drive_fraction * params.mass;
    v.check(params.viscous * substep / m1 < 0.5, "viscous",
            "f_v h / m_1 must be < 0.5 (got " + format_number(params.viscous * substep / m1) + ")");
  }
  if (!v.ok()) return unexpected(v.to_error("axis plant"));
  return AxisPlant(params, payload, substep);
}

void AxisPlant::set_payload(double payload) noexcept {
  if (!(payload >= 0.0) || !std::isfinite(payload)) return;
  payload_ = payload;
  m2_ = (1.0 - params_.drive_fraction) * params_.mass + params_.payload_inertia * payload;
  inv_m2_ = 1.0 / m2_;
}

void AxisPlant::command_brake(bool engage) noexcept {
  if (params_.brake_force <= 0.0) return;
  if (engage != brake_commanded_) brake_timer_ = 0.0;
  brake_commanded_ = engage;
}

void AxisPlant::advance_brake(int substeps) noexcept {
  if (brake_commanded_ == state_.brake_engaged) return;
  // the timer is the time from the command to the start of this period
  if (brake_timer_ >= params_.brake_delay - 1e-12) {
    state_.brake_engaged = brake_commanded_;
  } else {
    brake_timer_ += h_ * substeps;
  }
}

double AxisPlant::friction(double v) const noexcept {
  if (v == 0.0) return 0.0;
  const double fc = params_.coulomb;
  double level = fc;
  const double v2 = v * v;
  if (v2 < stribeck_cutoff2_) {
    const double vs = params_.stribeck_velocity;
    level += (fs_ - fc) * std::exp(-v2 / (vs * vs));
  }
  return (v > 0.0 ? level : -level) + params_.viscous * v;
}

double AxisPlant::energy() const noexcept {
  const AxisState& s = state_;
  const double dx = s.drive_position - s.structure_position;
  // gravity moves the translational masses (m_1 and the whole of m_2) along x
  const double m2_weight = (1.0 - params_.drive_fraction) * params_.mass + payload_;
  return 0.5 * m1_ * s.drive_velocity * s.drive_velocity +
         0.5 * m2_ * s.structure_velocity * s.structure_velocity + 0.5 * k_ * dx * dx +
         params_.gravity * (m1_ * s.drive_position + m2_weight * s.structure_position);
}

double AxisPlant::hold_current() const noexcept {
  const double weight = params_.gravity * (params_.mass + payload_);
  return weight / params_.force_constant;
}

// one axis's integration variables and constants over one call of advance
struct AxisPlant::Kernel {
  double x1, v1, x2, v2, i;
  bool stuck;
  double iref, fh, h, kf, vstick, w1, w2, k, d, fs, fb, inv_m1, inv_m2, decay;
  const AxisPlant* plant;

  Kernel(const AxisPlant& p, double current_reference, double operator_force) noexcept
      : x1(p.state_.drive_position),
        v1(p.state_.drive_velocity),
        x2(p.state_.structure_position),
        v2(p.state_.structure_velocity),
        i(p.state_.current),
        stuck(p.state_.stuck),
        h(p.h_),
        kf(p.params_.force_constant),
        vstick(p.params_.stick_velocity),
        k(p.k_),
        d(p.d_),
        fs(p.fs_),
        fb(p.state_.brake_engaged ? p.params_.brake_force : 0.0),
        inv_m1(p.inv_m1_),
        inv_m2(p.inv_m2_),
        decay(p.current_decay_),
        plant(&p) {
    const double imax = p.params_.current_max;
    const double u = std::isfinite(current_reference) ? current_reference : 0.0;
    iref = u < -imax ? -imax : (u > imax ? imax : u);
    fh = std::isfinite(operator_force) ? operator_force : 0.0;
    const double g = p.params_.gravity;
    w1 = p.m1_ * g;
    w2 = ((1.0 - p.params_.drive_fraction) * p.params_.mass + p.payload_) * g;
    fs += fb;  // an engaged brake raises the breakaway force
  }

  void substep() noexcept {
    // coupling through the flexible mode (S2)
    const double coupling = k * (x1 - x2) + d * (v1 - v2);
    const double fa = kf * i - coupling - w1;  // every force on m_1 but friction

    // drive side: Karnopp stick band, else sliding friction (S3)
    double v1n;
    if (std::fabs(v1) < vstick) {
      if (std::fabs(fa) <= fs) {
        v1n = 0.0;
        stuck = true;
      } else {
        v1n = v1 + h * (fa - (fa > 0.0 ? fs : -fs)) * inv_m1;
        stuck = false;
      }
    } else {
      v1n = v1 + h * (fa - plant->friction(v1) - (v1 > 0.0 ? fb : -fb)) * inv_m1;
      stuck = false;
      // a sign change within the substep under a force below breakaway is a stick event
      if (v1n * v1 < 0.0 && std::fabs(fa) <= fs) {
        v1n = 0.0;
        stuck = true;
      }
    }

    // structure side: operator force, coupling, weight
    const double v2n = v2 + h * (fh + coupling - w2) * inv_m2;

    // positions with the new velocities (semi-implicit Euler)
    v1 = v1n;
    v2 = v2n;
    x1 += h * v1;
    x2 += h * v2;

    // current loop, exact for the constant reference (S4)
    i = iref + (i - iref) * decay;
  }

  void store(AxisPlant& p) const noexcept {
    p.state_.drive_position = x1;
    p.state_.drive_velocity = v1;
    p.state_.structure_position = x2;
    p.state_.structure_velocity = v2;
    p.state_.current = i;
    p.state_.stuck = stuck;
  }
};

void AxisPlant::advance(double current_reference, double operator_force, int substeps) noexcept {
  advance_brake(substeps);
  Kernel kernel(*this, current_reference, operator_force);
  for (int n = 0; n < substeps; ++n)
    kernel.substep();
  kernel.store(*this);
}

void AxisPlant::advance_axes(std::array<AxisPlant, 4>& axes,
                             const std::array<double, 4>& current_reference,
                             const std::array<double, 4>& operator_force, int substeps) noexcept {
  // the axes are independent: interleaving their substeps gives the same numbers as four
  // advance() calls, with four dependency chains in flight instead of one
  for (auto& a : axes)
    a.advance_brake(substeps);
  Kernel k0(axes[0], current_reference[0], operator_force[0]);
  Kernel k1(axes[1], current_reference[1], operator_force[1]);
  Kernel k2(axes[2], current_reference[2], operator_force[2]);
  Kernel k3(axes[3], current_reference[3], operator_force[3]);
  for (int n = 0; n < substeps; ++n) {
    k0.substep();
    k1.substep();
    k2.substep();
    k3.substep();
  }
  k0.store(axes[0]);
  k1.store(axes[1]);
  k2.store(axes[2]);
  k3.store(axes[3]);
}

}  // namespace iad::sim
