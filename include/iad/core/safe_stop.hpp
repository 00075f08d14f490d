#pragma once
/// SafeStop<N>: the stop functions of IEC 61800-5-2 per axis, on the measured state: SS1, SS2
/// with SOS, and STO (docs/safety.md).
///
/// <pre>
///   normal --(ss1 | ss2 requested)--> ramping: a jerk-limited ramp to rest (the controller's
///            jerk limiter runs it; `started` tells it when) from the commanded state, or from
///            the measured one (`resync`) when the axis was not measured before
///   ramping --(the ramp's command at rest)--> holding: the position held at x_stop = x
///   holding --(|v̂| <= v_ss for t_settle)--> SOS engaged: |x - x_stop| <= w_sos is watched;
///            ss1 (unless the axis must keep power): torque-off, a braked axis once its brake
///            holds
///   holding, engaged --(|x - x_stop| > w_sos)--> ramping again, from the measured state
///   any --(sto requested)--> torque-off;   any --(nothing requested: reset)--> normal
/// </pre>
/// A braked axis that moves by itself (standstill, following error) while it stops is braked
/// at once, to the end of the stop.
/// Power goes only when the device is at rest, not the model: the measured speed decides. An axis
/// without a measurement (unmeasured, or frames invalid) does not advance; when measurement
/// resumes, a ramping or holding axis restarts its ramp from the measured state.
/// Units: m, m/s, s. RT-safe: step() is noexcept and allocation-free.

#include <array>
#include <cstdint>
#include <type_traits>

#include "iad/core/expected.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"

namespace iad {

/// The stop of an axis. Unmeasured is a report's state only (axis_stop()): an axis without a
/// measurement is neither ramped nor held, whatever its stop, until it is measured again.
enum class AxisStop : std::uint8_t { Normal, Ramping, Holding, TorqueOff, Unmeasured };

constexpr const char* to_string(AxisStop s) noexcept {
  switch (s) {
    case AxisStop::Normal:
      return "normal";
    case AxisStop::Ramping:
      return "ramping";
    case AxisStop::Holding:
      return "holding";
    case AxisStop::TorqueOff:
      return "torque-off";
    case AxisStop::Unmeasured:
      return "unmeasured";
  }
  return "unknown";
}

/// The stop state of axis i in a frame's safety report (an axis in STO is torque-off, measured
/// or not; an unmeasured one is neither ramping nor holding).
constexpr AxisStop axis_stop(const SafetyReport& r, int i) noexcept {
  return r.torque_off.test(i)   ? AxisStop::TorqueOff
         : r.unmeasured.test(i) ? AxisStop::Unmeasured
         : r.holding.test(i)    ? AxisStop::Holding
         : r.ramping.test(i)    ? AxisStop::Ramping
                                : AxisStop::Normal;
}

template <int N>
struct SafeStopParams {
  Vec<N> standstill_velocity{Vec<N>::Constant(0.005)};  ///< v_ss [m/s], >= 0
  double settle_time{0.2};                              ///< t_settle [s], >= 0
  Vec<N> sos_window{Vec<N>::Constant(0.05)};            ///< w_sos [m], > 0
  AxisMask brake;       ///< axes whose SS1 brakes before the current goes
  AxisMask keep_power;  ///< axes that carry a weight without a brake: SS1 ends in SOS
};

template <int N>
class SafeStop {
 public:
  using Params = SafeStopParams<N>;

  struct Input {
    StopFunctions<N> request{};       ///< the monitor's function per axis (Warn: none)
    Vec<N> position{Vec<N>::Zero()};  ///< measured [m]
    Vec<N> velocity{Vec<N>::Zero()};  ///< measured v̂ [m/s]; NaN: unknown
    AxisMask measured;                ///< axes with a position and a velocity this period
    AxisMask brake_holds;             ///< the axis's brake holds (BrakeControl, last period)
    AxisMask moved;                   ///< the axis moves by itself (standstill, following error)
    AxisMask ramp_done;               ///< the ramp's command is at rest (v_d = 0, a_d = 0)
    double dt{0.0};                   ///< real time since the last step [s]
  };
  struct Output {
    std::array<AxisStop, N> state{};
    AxisMask started;        ///< a ramp starts this period
    AxisMask resync;         ///< ... after the axis was unmeasured: from the measured state
    AxisMask resumed;        ///< back to normal this period
    AxisMask sos_violation;  ///< a held axis left its window this period
    AxisMask brake;          ///< brake now: a braked SS1 axis at rest, or one that moved by itself
    AxisMask runaway;        ///< moved by itself since its stop began (standstill, following error)
    Vec<N> hold_position;    ///< x_stop of the holding axes
  };

  static Expected<SafeStop> create(const Params& params);

  [[nodiscard]] Output step(const Input& in) noexcept;

  /// Frames were invalid: the next measured step restarts the ramps of stopping axes.
  void interrupt() noexcept { restart_.bits = (1u << N) - 1u; }
  /// The measurement of `axes` moved by `by` (an encoder on a new track): x_stop moves with it,
  /// so that SOS holds the same place.
  void shift(AxisMask axes, const Vec<N>& by) noexcept {
    for (int i = 0; i < N; ++i) {
      if (axes.test(i)) hold_position_[i] += by[i];
    }
  }
  /// Every axis back to normal (a full re-enable).
  void reset() noexcept;

  const std::array<AxisStop, N>& state() const noexcept { return state_; }
  const Params& params() const noexcept { return params_; }

 private:
  explicit SafeStop(const Params& p) : params_(p) {}
  Params params_;
  std::array<AxisStop, N> state_{};
  std::array<StopFunction, N> function_{};  // the function of the running stop
  Vec<N> settle_{Vec<N>::Zero()};
  Vec<N> hold_position_{Vec<N>::Zero()};
  AxisMask restart_;  // ramps to restart from the measured state once measured
  AxisMask runaway_;  // moved by itself since its stop began: braked at once
  AxisMask engaged_;  // holding, and at rest for the settle time: SOS watched
};

/// The safety part of a command frame: the monitor's decision, the stop state of each axis and
/// the mode they add up to (an axis not measured and not in STO anywhere: unmeasured; else a
/// ramp anywhere: stopping; else SOS anywhere: holding; else STO anywhere: stopped; else
/// hands-off or normal). An axis that is not measured is never reported ramping or holding:
/// its stop does not act while nothing measures it.
template <int N>
SafetyReport safety_report(const SafetyDecision<N>& d,
                           const std::type_identity_t<std::array<AxisStop, N>>& state, Fault first,
                           bool hands_off, AxisMask measured) noexcept {
  SafetyReport r;
  r.active = d.active;
  r.latched = d.latched;
  r.axes = d.axes;
  r.first = first;
  for (int i = 0; i < N; ++i) {
    const AxisStop s = state[static_cast<std::size_t>(i)];
    if (!measured.test(i) && s != AxisStop::TorqueOff) {
      r.unmeasured.set(i);
      continue;
    }
    switch (s) {
      case AxisStop::Ramping:
        r.ramping.set(i);
        break;
      case AxisStop::Holding:
        r.holding.set(i);
        break;
      case AxisStop::TorqueOff:
        r.torque_off.set(i);
        break;
      case AxisStop::Normal:
      case AxisStop::Unmeasured:
        break;
    }
  }
  r.mode = r.unmeasured.any()   ? SafetyMode::Unmeasured
           : r.ramping.any()    ? SafetyMode::Stopping
           : r.holding.any()    ? SafetyMode::Holding
           : r.torque_off.any() ? SafetyMode::Stopped
           : hands_off          ? SafetyMode::HandsOff
                                : SafetyMode::Normal;
  return r;
}

}  // namespace iad
