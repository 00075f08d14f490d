#pragma once
/// ReleaseHold<N>: a brake that opens on a load the model may not know (SBC;
/// docs/safety.md#the-brake-on-a-carried-load). PowerStage owns it, beside BrakeControl:
///
/// <pre>
///   the brake engages (its command rises): I_s = clamp(u[k-1], I_lo, I_hi) if the current held
///     the axis (powered last period), else clamp(u_safe, I_lo, I_hi); none yet (power-up):
///     I_s = clamp(u_safe, I_lo, I_hi), u_safe the model's gravity over K_f
///   the current ramps up to I_s before the brake opens (PowerStage)
///   the brake's command falls: x_h = x, I = u (the current of that period, I_s after a ramp)
///   while the brake opens, and for t_h once it is open (BrakeControl's released):
///     e = x_h - x,   I <- clamp(I + K_i dt e, ±I_max),   u = clamp(I + K_p e - K_d v̂, ±I_max)
///   t_h after it is open the hold ends: the mean of u while open, the current that holds the
///   load (K_f ∫u dt = weight t_h + the momentum the load gained, ~0 at the ends of a hold), is
///   the seed of the payload estimate (PayloadSupervisor); over another t_h the hold fades into
///   the controller's current: u = w u_hold + (1 - w) u, w from 1 to 0
/// </pre>
/// [I_lo, I_hi] are the holding currents the payload range explains, the model's gravity over
/// K_f at 0 and at model.payload_max: a current beyond them (an axis that fell, a stop that
/// saturated) is no holding current. The hold ends early when the brake is commanded again or the
/// axis is not measured. Axes with all three gains 0 have no hold (their brake opens once the
/// current reached the controller's). Units: A, m, m/s, s. RT-safe: step() is noexcept and
/// allocation-free.

#include <cstdint>
#include <limits>

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// The config's `release_hold` section, and the currents ControllerParams::power() computes.
template <int N>
struct ReleaseHoldParams {
  Vec<N> stiffness{Vec<N>::Zero()};   ///< K_p [A/m], >= 0
  Vec<N> damping{Vec<N>::Zero()};     ///< K_d [A·s/m], >= 0
  Vec<N> integral{Vec<N>::Zero()};    ///< K_i [A/(m·s)], >= 0
  double time{0.1};                   ///< t_h [s] in [0, 10]: how long the open brake is held
  Vec<N> current_lo{Vec<N>::Zero()};  ///< I_lo [A] (power(): the model's gravity)
  Vec<N> current_hi{Vec<N>::Zero()};  ///< I_hi [A], >= I_lo
  Vec<N> current_max{Vec<N>::Constant(30.0)};  ///< I_max [A], > 0

  /// The section's keys (stiffness, damping, integral, time).
  void validate(Validator& v) const {
    v.non_negative("stiffness", stiffness);
    v.non_negative("damping", damping);
    v.non_negative("integral", integral);
    v.in_range("time", time, 0.0, 10.0);
  }
};

template <int N>
class ReleaseHold {
 public:
  using Params = ReleaseHoldParams<N>;

  struct Input {
    AxisMask engaged;   ///< the brake's command rose this period
    AxisMask powered;   ///< the current held the axis last period (u[k-1] is a holding current)
    AxisMask released;  ///< the brake's command fell this period: the hold begins
    AxisMask braked;    ///< the brake is commanded this period (no hold)
    AxisMask open;      ///< the brake is open (released for brake_engage_time)
    AxisMask measured;  ///< a position this period
    Vec<N> position{Vec<N>::Zero()};      ///< x [m]
    Vec<N> velocity{Vec<N>::Zero()};      ///< v̂ [m/s]; NaN: unknown (no hold)
    Vec<N> current{Vec<N>::Zero()};       ///< u of this period before the hold [A]
    Vec<N> last_current{Vec<N>::Zero()};  ///< u[k-1] [A]
    Vec<N> safe_current{Vec<N>::Zero()};  ///< u_safe, the model's gravity over K_f [A]
    double dt{0.0};                       ///< [s]
  };
  struct Output {
    AxisMask active;                 ///< the hold gives the current of these axes
    Vec<N> current{Vec<N>::Zero()};  ///< the hold's current where active [A]
    Vec<N> seed{Vec<N>::Constant(std::numeric_limits<double>::quiet_NaN())};
    ///< the current at the hold's end, NaN elsewhere [A]
  };

  static Expected<ReleaseHold> create(const Params& params, AxisMask has_brake);

  [[nodiscard]] Output step(const Input& in) noexcept {
    Output out;
    // the axes to store, start or hold (none in most periods)
    const std::uint32_t todo = (in.engaged.bits | in.released.bits | active_.bits) & axes_.bits;
    if (todo != 0) step_axes(in, todo, out);
    return out;
  }

  /// I_s of axis i: what its current ramps to before its brake opens [A].
  double start_current(int i, double safe_current) const noexcept;
  /// The axes with a hold (a brake and a gain).
  AxisMask axes() const noexcept { return axes_; }
  /// The axes held last period.
  AxisMask active() const noexcept { return active_; }
  /// The axes held last period whose seed is not out yet (their balance is not the estimate's).
  AxisMask unseeded() const noexcept { return {active_.bits & ~seeded_.bits}; }
  const Params& params() const noexcept { return params_; }

 private:
  ReleaseHold(const Params& p, AxisMask axes) : params_(p), axes_(axes) {}
  double stored_range(int i, double current) const noexcept;
  void step_axes(const Input& in, std::uint32_t todo, Output& out) noexcept;
  Params params_;
  AxisMask axes_;
  AxisMask active_;
  AxisMask seeded_;  // the hold's seed is out: it fades
  Vec<N> stored_{Vec<N>::Constant(std::numeric_limits<double>::quiet_NaN())};  // I_s [A]
  Vec<N> hold_position_{Vec<N>::Zero()};                                       // x_h [m]
  Vec<N> integral_{Vec<N>::Zero()};                                            // I [A]
  Vec<N> open_time_{Vec<N>::Zero()};    // since the brake is open [s]
  Vec<N> open_charge_{Vec<N>::Zero()};  // the current integrated since then [A·s]
};

}  // namespace iad
