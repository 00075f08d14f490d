#pragma once
/// SafetyDetectors<N>: the detectors that need state of their own, on the measured device and
/// the previous period's command (docs/safety.md):
///
/// <pre>
///   force-saturated   |f_i| >= f_sat,i
///   hands-off         every |f_i| < f_ho,i (the monitor times it)
///   force unchanged   every f_i equal to the last while one is pushed (force-stuck, timed)
///   following error   |v̂_i - v_d,i[k-1]| > e_max,i (timed by the monitor)
///   standstill        while |v_d,i[k-1]| <= v_ss,i:  e_i <- e_i + dt (v̂_i - v_d,i[k-1]);
///                     |e_i| > w_i raises it, and it stays raised while |v̂_i - v_d,i| > v_ss,i
///   command saturated |u_i[k-1]| >= I_max,i (timed by the monitor)
///   stop ramp         axis i ramping at k-1 and |v̂_i| > |v_d,i[k-1]| + e_max,i
/// </pre>
/// Only measured axes are watched (the stop ramp: those with a finite v̂). Units: N, m, m/s, A,
/// s. RT-safe.

#include <limits>

#include "iad/core/expected.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/input_check.hpp"
#include "iad/core/safety_monitor.hpp"

namespace iad {

/// The input check's part of a period's observations: what the frame's time, its inputs and the
/// device's words say. `stepped`: the controller runs its chain on the frame (fresh, and enabled
/// or every axis measured): every input's verdict counts. Otherwise a frame that measured
/// nothing (stale, backward, far ahead, not finite) gives only its time, the operator inputs and
/// the drives' faults; a fresh frame not yet measured on every axis (before enable) also its
/// invalid positions and forces.
template <int N>
SafetyObservation<N> input_observation(const Measurement<N>& m, bool stepped) noexcept {
  SafetyObservation<N> obs;
  obs.estop = m.estop;
  obs.enabling_released = !m.enabling;
  obs.drive_fault = m.drive_fault;  // the device's word, whatever the frame's time
  obs.position_invalid = m.position_invalid;
  obs.force_invalid = m.force_invalid;
  obs.force_silent = m.force_silent;
  if (stepped) {
    obs.encoder_jump = m.encoder_jump;
    return obs;
  }
  obs.fresh = m.fresh();
  obs.time_valid = m.time != FrameTime::NotFinite;
  obs.time_frozen = m.time == FrameTime::Frozen;
  obs.time_jump = m.time == FrameTime::Ahead;
  obs.time_reverse = m.time == FrameTime::Backward;
  if (!m.fresh()) {
    obs.position_invalid = AxisMask{};
    obs.force_invalid = AxisMask{};
    obs.force_silent = AxisMask{};
  }
  return obs;
}

template <int N>
class SafetyDetectors {
 public:
  static Expected<SafetyDetectors> create(const SafetyParams<N>& params, const Vec<N>& current_max);

  /// Fills the detectors' part of obs from this period's measurement and the last command.
  void observe(const Measurement<N>& m, const CommandFrame<N>& last, double dt,
               SafetyObservation<N>& obs) noexcept;

  /// The standstill travel restarts (a reset, a re-enable).
  void reset() noexcept;

  /// Axis i's standstill window from the next period [m] (the payload estimate's confidence:
  /// PayloadEstimationParams); the safety parameters' until then.
  void set_standstill_window(int i, double window) noexcept { window_[i] = window; }
  /// Axis i's standstill travel is measured anew from here, unless its alarm is raised.
  void rearm_standstill(int i) noexcept {
    if (!moved_.test(i)) travel_[i] = 0.0;
  }

 private:
  SafetyDetectors(const SafetyParams<N>& p, const Vec<N>& imax)
      : params_(p), current_max_(imax), window_(p.standstill_window) {}
  SafetyParams<N> params_;
  Vec<N> current_max_;
  Vec<N> last_force_{Vec<N>::Constant(std::numeric_limits<double>::quiet_NaN())};
  Vec<N> window_;                  // w [m]
  Vec<N> travel_{Vec<N>::Zero()};  // e [m]
  AxisMask moved_;
};

}  // namespace iad
