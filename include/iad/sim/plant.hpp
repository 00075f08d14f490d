#pragma once
/// AxisPlant: one axis of the simulated IAD, the two-mass model of
/// docs/simulator.md#the-plant-per-axis.
///
/// <pre>
///   m_1 = ρ M,   m_2 = (1 − ρ) M + p m_p,   μ_0 = m_1 m_2⁰ / (m_1 + m_2⁰), m_2⁰ = (1 − ρ) M  (S1)
///   k = (2π f_fl)² μ_0,   d = 2 ζ (2π f_fl) μ_0          (spring set at zero payload)
///   m_1 ẍ_1 = K_f i − F_fr(ẋ_1) − k (x_1 − x_2) − d (ẋ_1 − ẋ_2) − m_1 g              (S2)
///   m_2 ẍ_2 = f_H + k (x_1 − x_2) + d (ẋ_1 − ẋ_2) − (m_2⁰ + m_p) g
///   F_fr(v) = [f_c + (f_s − f_c) e^{−(v/v_str)²}] sign(v) + f_v v,   f_s = r_s f_c     (S3)
///   Karnopp: |ẋ_1| < v_stick and |F_a| <= f_s  ⇒  ẋ_1 = 0, ẍ_1 = 0  (F_a: every force on
///            m_1 but friction); |ẋ_1| < v_stick and |F_a| > f_s ⇒ friction = f_s sign(F_a)
///   di/dt = (sat(i_ref, ±I_max) − i) / τ_i                                              (S4)
/// </pre>
/// x_1 is the drive side (carriage, motor, encoder, friction), x_2 the structure side (column,
/// end effector, handle, payload, operator force f_H). ρ is the drive fraction (0.7), p the
/// payload inertia factor (1 for a translation, r_p² for θ), g the gravity acceleration acting
/// towards −x (z only). For θ read kg·m², N·m, rad.
///
/// Holding brake (optional, on the drive side): a spring-applied friction brake of holding force
/// F_b. Engaged, it adds F_b to the breakaway force and F_b sign(ẋ_1) to the sliding friction,
/// so that it holds the axis while |F_a| <= f_s + F_b and slips beyond. It engages (and
/// releases) brake_delay after its command, rounded up to whole periods of advance(): it acts
/// from the first period that starts at least brake_delay after the command.
///
/// Integration over a substep h (semi-implicit, "symplectic", Euler; first order globally):
/// <pre>
///   a = f(x_n, v_n, i_n);   v_{n+1} = v_n + h a;   x_{n+1} = x_n + h v_{n+1}
///   i_{n+1} = i_ref + (i_n − i_ref) e^{−h/τ_i}         (exact for a constant reference)
/// </pre>
/// A drive velocity that would change sign within one substep while |F_a| <= f_s stops at 0
/// (the stick event of Karnopp's model, resolved to the substep).
/// RT-safe: advance() is noexcept, allocation-free.

#include <array>

#include "iad/core/expected.hpp"
#include "iad/core/validation.hpp"

namespace iad::sim {

/// Parameters of one axis [SI; θ in kg·m², N·m, rad]. Defaults: the X axis
/// (docs/simulator.md#truth-values-and-sources).
struct AxisPlantParams {
  double mass{507.0};                  ///< M at zero payload [kg], in (0, 1e5] (Table 1)
  double drive_fraction{0.7};          ///< ρ = m_1/M, in (0, 1) (S1)
  double viscous{369.0};               ///< f_v [N·s/m], in [0, 1e5] (Table 1)
  double coulomb{88.0};                ///< f_c [N], in [0, 1e4] (Table 1)
  double stiction_ratio{1.3};          ///< f_s / f_c, in [1, 5] (S3)
  double stribeck_velocity{0.01};      ///< v_str [m/s], in (0, 1] (S3)
  double stick_velocity{1e-4};         ///< Karnopp band v_stick [m/s], in (0, 0.01]
  double mode_frequency_hz{8.0};       ///< f_fl at zero payload [Hz], in (0, 200] (S1)
  double mode_damping_ratio{0.04};     ///< ζ, in [0, 2] (S1)
  double force_constant{50.0};         ///< K_f [N/A], in (0, 1e4] (docs/simulator.md)
  double current_max{30.0};            ///< I_max [A], in (0, 1e3] (assumed peak)
  double current_time_constant{5e-4};  ///< τ_i [s], in [0, 0.1]; 0: ideal current loop (S4)
  double gravity{0.0};                 ///< g acting towards −x [m/s²], in [0, 20] (z: 9.81)
  double payload_inertia{1.0};         ///< p: inertia per kg of payload [1 or m²], in [0, 100]
  double initial_position{1.65};       ///< x_1 = x_2 at start [m], finite
  double brake_force{0.0};   ///< F_b, holding force of the brake [N], in [0, 1e5]; 0: none
  double brake_delay{0.03};  ///< engage and release time of the brake [s], in [0, 1]
  /// The drive's quick-stop ramp (CiA 402 0x6085) [m/s²], in (0, 1e3]: drive_quick_stop.hpp
  double quick_stop_deceleration{1.8};

  void validate(Validator& v) const;
};

/// Defaults per axis of the IAD, configs/iad4.yaml's plant: 0 x, 1 y (Table 1 measured set: M and
/// f_c measured, f_v identified), each at mid-stroke, 2 z, 3 θ (placeholders,
/// docs/simulator.md#the-device-and-its-units: M_Z = 150 kg, J_θ = 30 kg·m² + m_p r_p², r_p = 0.3
/// m).
AxisPlantParams default_axis_plant(int axis) noexcept;

/// The true state of one axis.
struct AxisState {
  double drive_position{0.0};      ///< x_1 [m]
  double drive_velocity{0.0};      ///< ẋ_1 [m/s]
  double structure_position{0.0};  ///< x_2 [m]
  double structure_velocity{0.0};  ///< ẋ_2 [m/s]
  double current{0.0};             ///< i, the actual motor current [A]
  bool stuck{false};               ///< the drive side is held by stiction
  bool brake_engaged{false};       ///< the holding brake acts (brake_delay after its command)
};

class AxisPlant {
 public:
  using Params = AxisPlantParams;

  /// Builds the axis for payload m_p [kg] >= 0 and substep h [s], at rest at initial_position
  /// in static equilibrium: i = hold_current(), the spring carrying m_2's weight, stuck; an
  /// axis with a brake rests on its engaged brake with i = 0 (a device at power-up).
  static Expected<AxisPlant> create(const Params& params, double payload, double substep);

  /// Moves n substeps of h with a constant current reference [A] (saturated here at ±I_max)
  /// and a constant operator force f_H [N].
  void advance(double current_reference, double operator_force, int substeps) noexcept;

  /// advance() of four independent axes with their substeps interleaved (bit-identical to
  /// four advance() calls; faster, since the four integrations overlap in the CPU).
  static void advance_axes(std::array<AxisPlant, 4>& axes,
                           const std::array<double, 4>& current_reference,
                           const std::array<double, 4>& operator_force, int substeps) noexcept;

  /// F_fr(v) of (S3) for a sliding drive (v != 0); F_fr(0) = 0.
  double friction(double v) const noexcept;

  /// Kinetic + spring + gravity potential energy (reference: x = 0) [J].
  double energy() const noexcept;

  /// Commands the holding brake (no effect without one); it acts brake_delay later.
  void command_brake(bool engage) noexcept;
  bool brake_commanded() const noexcept { return brake_commanded_; }

  /// Changes m_2 (the spring k, d stay those of zero payload). m_p >= 0 [kg].
  void set_payload(double payload) noexcept;
  void set_state(const AxisState& s) noexcept { state_ = s; }
  const AxisState& state() const noexcept { return state_; }

  double drive_mass() const noexcept { return m1_; }
  double structure_mass() const noexcept { return m2_; }
  double stiffness() const noexcept { return k_; }
  double damping() const noexcept { return d_; }
  double breakaway_force() const noexcept { return fs_; }
  double payload() const noexcept { return payload_; }
  /// The current that holds the axis against gravity at rest [A].
  double hold_current() const noexcept;
  const Params& params() const noexcept { return params_; }

 private:
  AxisPlant(const Params& p, double payload, double substep);
  void advance_brake(int substeps) noexcept;
  struct Kernel;

  Params params_;
  double payload_{0.0};
  double h_{1e-4};
  double m1_{1.0}, m2_{1.0}, k_{0.0}, d_{0.0}, fs_{0.0};
  double inv_m1_{1.0}, inv_m2_{1.0};
  double current_decay_{0.0};     // e^{-h/τ_i}
  double stribeck_cutoff2_{0.0};  // v² beyond which the Stribeck term is below 1 ulp of f_c
  AxisState state_;
  bool brake_commanded_{false};
  double brake_timer_{0.0};  // from the command to the start of the coming period [s]
};

}  // namespace iad::sim
