#pragma once
/// PowerStage<N>: what reaches the drives and the brakes at the end of a period, after the
/// velocity controller and the command limits (docs/safety.md):
///
/// <pre>
///   torque-off axis (STO):     u = 0                                        brake wanted
///   unmeasured axis:           u = u[k-1] + clamp(u_safe - u[k-1], ±Δ_safe)  brake wanted
///   powering up (after enable, STO or an unmeasured period), until |u* - u[k-1]| <= Δ_up
///   with v̂ known:              u = u[k-1] + clamp(u* - u[k-1], ±Δ_up)      brake wanted
///   SafeStop's brake:                                                        brake wanted
///   the brakes: BrakeControl (SBC) on the wanted axes
///   a brake that opens: ReleaseHold holds the axis where it is (its current replaces u)
/// </pre>
/// u is the current the command limits give, u_safe the safe state of the axis (the model's
/// gravity over K_f on a weight-carrying axis, else 0), u* the current the ramp goes to: u, or
/// on an axis with a release hold whose brake holds, the hold's start I_s (the current stored
/// when the brake engaged). Δ_safe = I_max T / t_ramp takes any current to the safe state
/// within t_ramp = safety.invalid_frame_ramp_time; Δ_up = max(Δ_safe, (M + p m_p,max) J_stop T
/// / K_f) brings it back no slower than a stop ramp's jerk changes it. A brake opens only once
/// the drive holds (the ramp is over), so that a weight never drops at enable, and an axis is
/// free to move once its hold is over. Units: A, s. RT-safe: step() is noexcept and
/// allocation-free.

#include <array>
#include <limits>

#include "iad/core/brake_control.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/release_hold.hpp"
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
  ReleaseHoldParams<N> hold;                  ///< the release of a brake (ReleaseHold)
};

template <int N>
class PowerStage {
 public:
  using Params = PowerStageParams<N>;

  struct Input {
    std::array<AxisStop, N> stop{};       ///< SafeStop's state of each axis
    AxisMask stop_brake;                  ///< SafeStop asks for the brake
    AxisMask measured;                    ///< axes with a position this period
    Vec<N> position{Vec<N>::Zero()};      ///< x [m] (the release hold)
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
    AxisMask released;  ///< brakes that are open (released for t_b) and held no more, and
                        ///< axes without one
    Vec<N> seed{Vec<N>::Constant(std::numeric_limits<double>::quiet_NaN())};
    ///< a release hold's current at its end (the payload estimate's seed), NaN elsewhere [A]
  };

  static Expected<PowerStage> create(const Params& params);

  [[nodiscard]] Output step(const Input& in) noexcept;

  /// Every axis starts unpowered: its current ramps up, its brake stays until the drive holds.
  void power_up() noexcept { ramping_.bits = (1u << N) - 1u; }

  /// The axes whose current is still ramping up (their brake, if any, is wanted).
  AxisMask ramping() const noexcept { return ramping_; }
  /// The brakes that held last period.
  AxisMask holds() const noexcept { return holds_; }
  /// The axes free to move last period: brake open and its hold over, or no brake.
  AxisMask released() const noexcept { return released_; }
  /// The axes whose force balance the payload estimate does not take last period: a brake that
  /// held, a current ramping up, a release hold before its seed.
  AxisMask unsettled() const noexcept {
    return {holds_.bits | ramping_.bits | hold_.unseeded().bits};
  }
  /// The release holds' seeds of last period (Output::seed).
  const Vec<N>& seed() const noexcept { return seed_; }
  const Params& params() const noexcept { return params_; }

 private:
  PowerStage(const Params& p, BrakeControl<N> brakes, ReleaseHold<N> hold);
  Params params_;
  BrakeControl<N> brakes_;
  ReleaseHold<N> hold_;
  Vec<N> seed_{Vec<N>::Constant(std::numeric_limits<double>::quiet_NaN())};
  AxisMask ramping_;
  AxisMask holds_;
  AxisMask released_;
};

}  // namespace iad
