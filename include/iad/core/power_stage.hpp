#pragma once
/// PowerStage<N>: what reaches the drives and the brakes at the end of a period, after the
/// velocity controller and the command limits (docs/safety.md):
///
/// <pre>
///   torque-off axis (STO):     u = 0                                        brake wanted
///   unmeasured axis:           u = u[k-1] + clamp(u_safe - u[k-1], ±Δ_safe)  brake wanted
///   powering up (after enable, STO or an unmeasured period), until |u - u[k-1]| <= Δ_up
///   with v̂ known:              u = u[k-1] + clamp(u - u[k-1], ±Δ_up)       brake wanted
///   a stop ramp restarted from the measured speed: the same ramp, with no brake wanted
///   SafeStop's brake:                                                        brake wanted
///   the brakes: BrakeControl (SBC) on the wanted axes
/// </pre>
/// u is the current the command limits give, u_safe the safe state of the axis (the model's
/// gravity over K_f on a weight-carrying axis, else 0). Δ_safe = I_max T / t_ramp takes any
/// current to the safe state within t_ramp = safety.invalid_frame_ramp_time; Δ_up =
/// max(Δ_safe, (M + p m_p,max) J_stop T / K_f) brings it back no slower than a stop ramp's jerk
/// changes it. A brake opens only once the drive holds (the ramp is over), so that a weight
/// never drops at enable. Units: A, s. RT-safe: step() is noexcept and allocation-free.

#include <array>

#include "iad/core/brake_control.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/safe_stop.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"

namespace iad {

template <int N>
struct PowerStageParams {
  Vec<N> safe_step{Vec<N>::Constant(0.6)};    ///< Δ_safe [A per period], > 0
  Vec<N> resume_step{Vec<N>::Constant(0.6)};  ///< Δ_up [A per period], >= Δ_safe
  AxisMask brake;                             ///< the axes with a holding brake
  double brake_engage_time{0.05};             ///< t_b [s], in [0, 1] (BrakeControl)
};

template <int N>
class PowerStage {
 public:
  using Params = PowerStageParams<N>;

  struct Input {
    std::array<AxisStop, N> stop{};       ///< SafeStop's state of each axis
    AxisMask stop_brake;                  ///< SafeStop asks for the brake
    AxisMask measured;                    ///< axes with a position this period
    Vec<N> velocity{Vec<N>::Zero()};      ///< v̂ [m/s]; NaN: unknown
    Vec<N> current{Vec<N>::Zero()};       ///< u: what the command limits give [A]
    Vec<N> last_current{Vec<N>::Zero()};  ///< u[k-1]: what was sent last period [A]
    Vec<N> safe_current{Vec<N>::Zero()};  ///< u_safe [A]
    bool fresh{true};                     ///< the frame was measured (else no brake opens)
    double dt{0.0};                       ///< the time since the last step [s]
  };
  struct Output {
    Vec<N> current;     ///< what the drives get [A]
    AxisMask brake;     ///< the brake commands
    AxisMask holds;     ///< brakes that hold (commanded for t_b)
    AxisMask released;  ///< brakes that are open (released for t_b), and axes without one
  };

  static Expected<PowerStage> create(const Params& params);

  [[nodiscard]] Output step(const Input& in) noexcept;

  /// Every axis starts unpowered: its current ramps up, its brake stays until the drive holds.
  void power_up() noexcept { ramping_.bits = (1u << N) - 1u; }
  /// The axes of `axes` take their current to the computed one through the ramp, their brake
  /// left as it is (a stop ramp restarted from the measured speed: the command changes at once,
  /// the current by Δ_up per period at most).
  void resume(AxisMask axes) noexcept { resuming_.bits |= axes.bits; }

  /// The axes whose current is still ramping up (their brake, if any, is wanted).
  AxisMask ramping() const noexcept { return ramping_; }
  /// The brakes that held last period.
  AxisMask holds() const noexcept { return holds_; }
  /// The axes free to move last period: brake open, or none.
  AxisMask released() const noexcept { return released_; }
  const Params& params() const noexcept { return params_; }

 private:
  PowerStage(const Params& p, BrakeControl<N> brakes);
  Params params_;
  BrakeControl<N> brakes_;
  AxisMask ramping_;
  AxisMask resuming_;  // ramping with the brake left as it is
  AxisMask holds_;
  AxisMask released_;
};

}  // namespace iad
