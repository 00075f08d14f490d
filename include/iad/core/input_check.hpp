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
///   force    finite and |f| <= force_max: taken; finite beyond: clamped to ±force_max and
///            flagged force_clamped (the monitor times it: force-invalid once it lasts
///            safety.force_saturation_time); not finite: none (NaN, force-invalid at once).
///   position judged by the motion it implies (Δ = t_s - t_a; x_a, t_a: the last accepted
///            sample; a_max = acceleration_max, t_j = sample_time_jitter, τ_v = 1/(2π f_v)):
///              accepted when |x - (x_a + v̂ Δ)| <= w(Δ) and |x - x_a| <= v_max max(Δ, T),
///              w(Δ) = ½ a_max (Δ + t_j)(Δ + t_j + T + 2 τ_v) + |v̂| t_j (1 + 2 Δ/T)
///            (the last term |v̂| t_j when v̂ is the frame's; a_max = 0: w = v_max T)
///            (|x - x_a| <= v_max max(Δ, T) alone while there is no v̂). A rejected sample is
///            counted and predicted over (x_a + v̂ (t - t_a)); encoder-jump when
///            rejections_max of them fall within rejection_window. kResyncFrames rejected
///            samples consistent with each other (each within w of the last one's prediction
///            at v̂) are the encoder's new track: it is adopted (re-acquired, v̂ kept), and an
///            offset from the prediction beyond the jump threshold v_max T + w(Δ) is
///            encoder-jump (the axis is stopped and held where it was re-acquired). After more
///            than n_max periods without an accepted sample the axis is unmeasured; it is
///            re-acquired after kResyncFrames samples consistent at v_max (wherever they are:
///            beyond the travel too), judged against the same jump threshold (not after a
///            re-based clock, whose old times predict nothing). A finite sample beyond
///            [position_min, position_max] is taken like any other and flagged
///            position-invalid, so that the stop acts on it.
///   velocity v̂ = v of the frame when it has a valid one, else
///            v̂ <- v̂ + clamp(g ((x - x_a)/max(Δ, T) - v̂), ±a_max max(dt, T)),
///            g = 1 - e^{-2π f_v Δ} (g = 1: off; a_max = 0: no clamp), dt the real time since the
///            last frame: no sample moves v̂ faster than the device can accelerate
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
  /// a_max: the largest acceleration of the encoder's side, the drive, the push, the weight and
  /// the encoder's quantum (2 q / T²) included [m/s²], >= 0; 0: off (a sample is judged by
  /// v_max alone: within v_max T of the prediction, and v̂ is not rate-limited)
  Vec<N> acceleration_max{Vec<N>::Zero()};
  /// t_j: how far a sample's time may be from when it was taken (a link that stamps on
  /// arrival) [s], >= 0; 0: sampled when stamped
  double sample_time_jitter{0.0};
  int rejections_max{10};        ///< M: rejected samples within the window: encoder-jump, [1, 32]
  double rejection_window{1.0};  ///< [s], > 0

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
  Vec<N> reading{Vec<N>::Zero()};   ///< the force as read, its bias in it (ForceBias takes
                                    ///< the bias out of `force`): a stuck sensor's is constant
  AxisMask accepted;                ///< the position sample was accepted
  AxisMask measured;                ///< a position is known (accepted or predicted)
  AxisMask repeated;                ///< the accepted sample again (no new one): predicted
  AxisMask reacquired;  ///< measured again after a loss, or on a new track: re-sync references
  AxisMask shifted;     ///< re-acquired on a new track while measured: the references move by
                        ///< `shift` (the hold terms are kept)
  Vec<N> shift{Vec<N>::Zero()};  ///< the new track's offset from the prediction [m]
  AxisMask force_invalid;        ///< not finite (no force)
  AxisMask force_clamped;        ///< finite beyond force_max: clamped to ±force_max
  AxisMask force_silent;         ///< the force sample older than force_age_max
  AxisMask drive_fault;          ///< the frame's: the drive has faulted
  AxisMask position_invalid;     ///< not finite or outside [position_min, position_max]
  AxisMask rejected;             ///< the sample implies an impossible motion: predicted over
  AxisMask encoder_jump;         ///< rejections_max rejections in the window, or a new track
                                 ///< beyond the jump threshold (the fault)
  bool estop{false};             ///< the emergency-stop input is pressed
  bool enabling{true};           ///< the enabling (dead-man) input is held
  std::array<Cause, N> cause{};  ///< the first reason an input of the axis was rejected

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
  /// The largest rejections_max (the ring of rejection times per axis).
  static constexpr int kRejectionsMax = 32;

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
  /// w(Δ): how far from the prediction the motion allows a sample [m].
  double window(int i, double since) const noexcept;
  /// Counts a rejected sample at t; true when it is the rejections_max-th in the window.
  bool count_rejection(int i, double t) noexcept;
  /// Takes x at t_s (frame time t) as the axis's last accepted sample.
  void take(int i, double x, double ts, double t) noexcept;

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
  AxisMask frame_velocity_;  // v̂ is the frame's, not a difference
  AxisMask acquired_;        // has an accepted sample within the allowance
  AxisMask ever_acquired_;
  AxisMask unpredicted_;  // re-based clock: the old samples predict nothing
  std::array<int, N>
      acquire_count_{};  // consistent candidates of a new track (or a re-acquisition)
  Vec<N> acquire_position_{Vec<N>::Zero()};
  Vec<N> acquire_time_{Vec<N>::Zero()};
  Vec<N> window_span_{Vec<N>::Zero()};  // T + 2 τ_v, τ_v = 1/(2π f_v) (0: the filter off)
  std::array<std::array<double, kRejectionsMax>, N> rejections_{};  // times, a ring per axis
  std::array<int, N> rejection_head_{};
};

}  // namespace iad
