#pragma once
/// InputCheck<N>: the first stage of a control period. It decides what of the sensor frame can
/// be trusted and turns it into a Measurement: the real time elapsed since the last valid
/// frame, the accepted positions, the velocity estimate, the validated force, and the operator
/// inputs (emergency stop, enabling device). A frame that cannot be trusted (stale, from the
/// future, a rejected encoder sample) contributes nothing to any state or reference
/// (docs/safety.md#what-every-stop-ramp-obeys, docs/safety.md#frames-that-cannot-be-trusted).
///
/// <pre>
///   time     fresh:  0 < t - t_last <= (n_max + 3/2) T         (n_max = missed_periods_max)
///            else frozen (t = t_last), backward (t < t_last), ahead (a time jump), not finite:
///            t_last stays. kResyncFrames frames at period spacing that do not follow t_last
///            (a re-based clock) become the new time base; the velocity estimate restarts.
///   ages     a sample's time is t_s = t - age (SensorFrame::position_age, force_age: a device
///            behind a link stamps them). A force older than force_age_max is none (NaN,
///            force-silent). A position older than (n_max + 3/2) T is none (position-invalid,
///            stale). A position sample no newer than the last accepted one is the same sample
///            again: no new information, neither accepted nor rejected; the position is
///            predicted x_a + v̂ (t - r_a) (r_a: the frame time x_a was accepted at).
///   position accepted when finite, in [position_min, position_max] and
///            |x - (x_a + v̂ (t_s - t_a))| <= v_max T       (x_a, t_a: the last accepted sample)
///            and |x - x_a| <= v_max max(t_s - t_a, T)
///            (|x - x_a| <= v_max (t - t_a) while there is no velocity estimate). A rejected
///            sample is replaced by the prediction x_a + v̂ (t - t_a). A finite sample beyond
///            the travel that continues the measured motion is taken (the device is there) and
///            flagged position-invalid; after more than n_max
///            periods without an accepted sample the axis is unmeasured and is re-acquired only
///            after kResyncFrames mutually consistent samples.
///   velocity v̂ = v of the frame when it has a valid one, else
///            v̂ <- v̂ + g ((x - x_a)/(t - t_a) - v̂),  g = 1 - e^{-2π f_v (t - t_a)}  (g = 1: off)
/// </pre>
/// Units: s, m, m/s, N (rad, rad/s, N·m). RT-safe: step() is noexcept and allocation-free.

#include <array>
#include <cstdint>

#include "iad/core/expected.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// Plausibility limits of the sensor frame: beyond them a value is rejected as absurd.
template <int N>
struct InputLimitsParams {
  Vec<N> force_max{Vec<N>::Constant(500.0)};    ///< |f| above this is invalid [N], > 0
  Vec<N> position_min{Vec<N>::Constant(-1e3)};  ///< positions below are invalid [m]
  Vec<N> position_max{Vec<N>::Constant(1e3)};   ///< positions above are invalid [m]
  Vec<N> velocity_max{Vec<N>::Constant(10.0)};  ///< |v| above this is invalid [m/s], > 0
  Vec<N> velocity_filter_hz{Vec<N>::Zero()};    ///< 1st-order low-pass on v̂ [Hz], 0: off
  double force_age_max{0.02};  ///< a force sample older than this is no force [s], > 0

  void validate(Validator& v, double period) const;
};

/// How a frame's time relates to the last valid frame's.
enum class FrameTime : std::uint8_t {
  Fresh,      ///< newer, within the allowed gap: measured
  Frozen,     ///< the same time as the last valid frame
  Backward,   ///< older than the last valid frame
  Ahead,      ///< more than missed_periods_max periods ahead
  NotFinite,  ///< NaN or infinite
};

constexpr const char* to_string(FrameTime t) noexcept {
  switch (t) {
    case FrameTime::Fresh:
      return "fresh";
    case FrameTime::Frozen:
      return "frozen";
    case FrameTime::Backward:
      return "backward";
    case FrameTime::Ahead:
      return "ahead";
    case FrameTime::NotFinite:
      return "not-finite";
  }
  return "unknown";
}

/// What one period measured. Only a fresh measurement carries positions and velocities.
template <int N>
struct Measurement {
  FrameTime time{FrameTime::Fresh};
  bool rebased{false};  ///< a new time base was adopted with this frame
  double t{0.0};        ///< the frame's time (the last valid one when not fresh) [s]
  double dt{0.0};       ///< real time since the previous fresh frame [s] (0 at the first)
  int missed_periods{0};
  Vec<N> position{Vec<N>::Zero()};  ///< accepted, else predicted; last known when unmeasured
  Vec<N> velocity{Vec<N>::Zero()};  ///< v̂; NaN where there is no estimate (no feedback)
  Vec<N> force{Vec<N>::Zero()};     ///< the frame's force; NaN where invalid
  AxisMask accepted;                ///< the position sample was accepted
  AxisMask measured;                ///< a position is known (accepted or predicted)
  AxisMask repeated;                ///< the accepted sample again (no new one): predicted
  AxisMask reacquired;              ///< measured again after being unmeasured: re-sync references
  AxisMask force_invalid;           ///< not finite or beyond force_max
  AxisMask force_silent;            ///< the force sample older than force_age_max
  AxisMask drive_fault;             ///< the frame's: the drive has faulted
  AxisMask position_invalid;        ///< not finite or outside [position_min, position_max]
  AxisMask encoder_jump;            ///< finite and in range, but far from the prediction
  bool estop{false};                ///< the emergency-stop input is pressed
  bool enabling{true};              ///< the enabling (dead-man) input is held
  std::array<Cause, N> cause{};     ///< the first reason an input of the axis was rejected

  bool fresh() const noexcept { return time == FrameTime::Fresh; }
  bool all_measured() const noexcept { return measured.bits == (1u << N) - 1u; }
};

template <int N>
class InputCheck {
 public:
  using Params = InputLimitsParams<N>;
  /// Consecutive consistent frames that re-base the clock or re-acquire a lost axis.
  static constexpr int kResyncFrames = 3;
  /// Samples whose times differ by no more than this [s] are one sample (its age, stamped
  /// again a period later, differs only by rounding).
  static constexpr double kSameSample = 1e-6;

  /// missed_periods_max: periods that may be missing between two fresh frames, >= 1.
  static Expected<InputCheck> create(const Params& params, int missed_periods_max, double period);

  [[nodiscard]] Measurement<N> step(const SensorFrame<N>& frame) noexcept;

  /// Forgets everything: the next finite frame is the first.
  void reset() noexcept;

  const Params& params() const noexcept { return params_; }

 private:
  InputCheck(const Params& p, int missed_max, double period);
  FrameTime classify(double t) noexcept;
  double elapsed(double dt) const noexcept;
  void measure_axis(int i, const SensorFrame<N>& frame, double t, Measurement<N>& m) noexcept;

  Params params_;
  double period_;
  double gap_max_;  // (n_max + 3/2) T: the longest gap of a fresh frame
  bool started_{false};
  double last_time_{0.0};
  double candidate_time_{0.0};  // the last rejected frame, for a re-based clock
  int candidate_count_{0};
  Vec<N> accepted_position_{Vec<N>::Zero()};  // x_a
  Vec<N> accepted_time_{Vec<N>::Zero()};      // t_a, the sample's time
  Vec<N> accepted_read_{Vec<N>::Zero()};      // r_a, the frame time it was accepted at
  Vec<N> velocity_{Vec<N>::Zero()};           // v̂
  AxisMask have_velocity_;
  AxisMask acquired_;  // has an accepted sample within the allowance
  AxisMask ever_acquired_;
  std::array<int, N> acquire_count_{};
  Vec<N> acquire_position_{Vec<N>::Zero()};
  Vec<N> acquire_time_{Vec<N>::Zero()};
};

}  // namespace iad
