#pragma once
/// The device coupled with a person's arm, linearised per axis
/// (docs/safety.md#the-coupled-loop-linear; scripts/coupled-stability is the same model in
/// Python). From the controller's parameters and the simulated plant's (S1, S2), without Coulomb
/// friction, the dead band or any limit:
///
/// <pre>
///   Y(s)   = V_handle / F_hand: the plant's two masses and mode, the command delay and ZOH,
///            the drive's lag, v̂ by a backward difference, the force filter, eqs. 1-2 and the
///            law (computed torque (C36)-(C37) or PID)
///   Z_h(s) = m_a s + B_a + K_a / s                 a passive arm
///   stable ⇔ 1 + Y Z_h has no zero with Re s > 0   (argument principle along s = jω)
/// </pre>
/// The model is conservative against the nonlinear simulation (docs/safety.md): check-config
/// reports it as an advisory. Not RT code.

#include <complex>

#include "iad/core/controller_params.hpp"
#include "iad/core/expected.hpp"
#include "iad/sim/simulated_device.hpp"

namespace iad::sim {

/// One axis's coupled loop.
struct CoupledLoop {
  double min_re_y{0.0};     ///< min over ω of Re Y(jω) [m/(N·s)]: passive when >= 0
  double min_re_y_hz{0.0};  ///< where [Hz]
  /// The smallest arm stiffness K_a [N/m] in [100, 2e4] with which the loop is unstable, at
  /// the arm's damping and mass; +inf when there is none.
  double onset_stiffness{0.0};
};

/// The handle admittance Y(jω) of `axis` under `law` (Pid or ComputedTorque), ω [rad/s] > 0.
std::complex<double> handle_admittance(const ControllerParams<4>& c, const SimulatedDeviceParams& d,
                                       int axis, ControllerType law, double omega);

/// The coupled loop of `axis` with an arm of damping B_a [N·s/m] and mass m_a [kg]. Errors: an
/// axis outside [0, 4), a law other than PID or computed torque, an arm not finite or < 0.
Expected<CoupledLoop> coupled_loop(const ControllerParams<4>& c, const SimulatedDeviceParams& d,
                                   int axis, ControllerType law, double arm_damping,
                                   double arm_mass);

}  // namespace iad::sim
