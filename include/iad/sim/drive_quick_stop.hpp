#pragma once
/// DriveQuickStop: the quick stop of one simulated drive (CiA 402 Quick stop active with quick
/// stop option code 6, "slow down on the quick stop ramp and stay in Quick stop active";
/// docs/simulator.md#the-drives-quick-stop), as a drive runs it on its own encoder while it
/// ignores the controller's current. One model for every simulated device: the project's plant,
/// MuJoCo behind sim::PlantEngine, and the CiA 402 drive emulator (`iadctl emulate drives`).
///
/// <pre>
///   at entry:   v_r = v, x_r = x, I = i              (the speed, position and current it has)
///   each period T, the drive's loop on the state at the period's start (no command delay):
///     e_v = v_r + ω_p (x_r − x) − v
///     u = I + (M / K_f) ω_v e_v,   i_ref = sat(u, ±I_max)
///     I ← I + (M / K_f) ω_v ω_i T e_v                (not while u is saturated the same way)
///     v_r ← v_r − sign(v_r) min(|v_r|, a_qs T)        the ramp: 0x6085, quick stop deceleration
///     x_r ← x_r + T (v_r,old + v_r) / 2, kept within ±e of x, e = K_f I_max / (M ω_v ω_p)
/// </pre>
/// Once v_r = 0 the drive holds x_r (`holding`): the position loop with its integral takes any
/// steady push and the weight. The clamp on x_r is the position error at which the loop's
/// current saturates: a ramp the drive cannot meet (a push, a payload) is not made up
/// afterwards by pulling the axis back. x is the drive's encoder (the device's quantum), v the
/// drive side's speed, i its actual current, M the axis's mass at zero payload (the inertia the
/// drive is tuned to). ω_v = 50 1/s (the emulator's CSV velocity loop, docs/devices.md#cia-402),
/// ω_p = 10 1/s (as the controller's SOS hold, safety.sos_bandwidth), ω_i = 5 1/s (the integral's
/// corner below both). Units: m, m/s, A, s (theta: rad). RT-safe: step() is noexcept and
/// allocation-free.

#include "iad/core/expected.hpp"

namespace iad::sim {

struct DriveQuickStopParams {
  double deceleration{1.8};     ///< a_qs [m/s²], > 0 (AxisPlantParams::quick_stop_deceleration)
  double mass{507.0};           ///< M [kg], > 0: the inertia the drive is tuned to
  double force_constant{50.0};  ///< K_f [N/A], > 0
  double current_max{30.0};     ///< I_max [A], > 0
  double period{0.002};         ///< T [s], > 0: the drive's loop runs once per device period
  double velocity_bandwidth{50.0};  ///< ω_v [1/s], > 0
  double position_bandwidth{10.0};  ///< ω_p [1/s], >= 0
  double integral_bandwidth{5.0};   ///< ω_i [1/s], >= 0
};

class DriveQuickStop {
 public:
  using Params = DriveQuickStopParams;

  struct Input {
    bool engage{false};    ///< the drive is in its quick stop (Quick stop active)
    double position{0.0};  ///< x: its encoder [m]
    double velocity{0.0};  ///< v: its speed [m/s]
    double current{0.0};   ///< i: its actual current [A]
  };
  struct Output {
    bool active{false};   ///< the quick stop gives the current (else the command does)
    bool holding{false};  ///< the ramp is over: it holds x_r
    double current{0.0};  ///< i_ref [A], within ±I_max (only while active)
  };

  static Expected<DriveQuickStop> create(const Params& params);

  [[nodiscard]] Output step(const Input& in) noexcept;

  bool active() const noexcept { return active_; }
  bool holding() const noexcept { return active_ && v_r_ == 0.0; }
  double position_reference() const noexcept { return x_r_; }
  const Params& params() const noexcept { return params_; }

 private:
  explicit DriveQuickStop(const Params& p);
  Params params_;
  double gain_{0.0};    // (M / K_f) ω_v [A per m/s]
  double window_{0.0};  // e [m]
  bool active_{false};
  double v_r_{0.0}, x_r_{0.0}, integral_{0.0};
};

}  // namespace iad::sim
