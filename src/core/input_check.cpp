#include "iad/core/input_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "iad/core/fast_math.hpp"

namespace iad {

template <int N>
void InputLimitsParams<N>::validate(Validator& v, double period) const {
  v.positive("force_max", force_max);
  v.positive("velocity_max", velocity_max);
  v.cutoff("velocity_filter_hz", velocity_filter_hz, period);
  v.positive("force_age_max", force_age_max);
  v.non_negative("acceleration_max", acceleration_max);
  v.non_negative("sample_time_jitter", sample_time_jitter);
  v.check(rejections_max >= 1 && rejections_max <= InputCheck<N>::kRejectionsMax, "rejections_max",
          "must be in [1, " + std::to_string(InputCheck<N>::kRejectionsMax) + "] (got " +
              std::to_string(rejections_max) + ")");
  v.positive("rejection_window", rejection_window);
  for (int i = 0; i < N; ++i) {
    if (!(position_min[i] < position_max[i])) {
      v.fail(Validator::indexed("position_max", i), "must be > position_min " +
                                                        format_number(position_min[i]) + " (got " +
                                                        format_number(position_max[i]) + ")");
    }
  }
}

template <int N>
InputCheck<N>::InputCheck(const Params& p, int missed_max, double period)
    : params_(p), period_(period), gap_max_((missed_max + 1.5) * period) {
  for (int i = 0; i < N; ++i) {
    const double fv = p.velocity_filter_hz[i];
    window_span_[i] = period + (fv > 0.0 ? 2.0 / (2.0 * std::numbers::pi * fv) : 0.0);
  }
  for (auto& r : rejections_)
    r.fill(-std::numeric_limits<double>::infinity());
}

template <int N>
Expected<InputCheck<N>> InputCheck<N>::create(const Params& params, int missed_periods_max,
                                              double period) {
  Validator v;
  v.check(period > 0.0, "period", "must be > 0 (got " + format_number(period) + ")");
  if (period > 0.0) params.validate(v, period);
  v.check(missed_periods_max >= 1, "missed_periods_max",
          "must be >= 1 (got " + std::to_string(missed_periods_max) + ")");
  if (!v.ok()) return unexpected(v.to_error("input check"));
  return InputCheck(params, missed_periods_max, period);
}

template <int N>
void InputCheck<N>::reset() noexcept {
  started_ = false;
  candidate_count_ = 0;
  have_velocity_ = frame_velocity_ = acquired_ = ever_acquired_ = unpredicted_ = AxisMask{};
  acquire_count_.fill(0);
  velocity_.setZero();
  for (auto& r : rejections_)
    r.fill(-std::numeric_limits<double>::infinity());
  rejection_head_.fill(0);
}

template <int N>
double InputCheck<N>::window(int i, double since) const noexcept {
  const double a = params_.acceleration_max[i];
  if (!(a > 0.0)) return params_.velocity_max[i] * period_;  // off: v_max alone
  const double tj = params_.sample_time_jitter;
  const double d = since + tj;
  const double w = 0.5 * a * d * (d + window_span_[i]);
  if (!(tj > 0.0) || !have_velocity_.test(i)) return w;
  // the sample's time off by t_j, and a differenced v̂ (over at least T, of samples each off
  // by t_j) off by 2 |v̂| t_j / T over Δ
  const double lead = frame_velocity_.test(i) ? 1.0 : 1.0 + 2.0 * since / period_;
  return w + std::fabs(velocity_[i]) * tj * lead;
}

template <int N>
bool InputCheck<N>::count_rejection(int i, double t) noexcept {
  auto& ring = rejections_[static_cast<std::size_t>(i)];
  int& head = rejection_head_[static_cast<std::size_t>(i)];
  ring[static_cast<std::size_t>(head)] = t;
  head = (head + 1) % params_.rejections_max;
  // the oldest of the last rejections_max rejections, this one included
  return t - ring[static_cast<std::size_t>(head)] <= params_.rejection_window;
}

template <int N>
void InputCheck<N>::take(int i, double x, double ts, double t) noexcept {
  accepted_position_[i] = x;
  accepted_time_[i] = ts;
  accepted_read_[i] = t;
  acquire_count_[i] = 0;
}

template <int N>
double InputCheck<N>::elapsed(double dt) const noexcept {
  // whole periods within a part in 10^6 are whole periods: the timestamps' rounding (k T is
  // not exact in binary) does not enter the estimate
  // (round half up by a conversion: libm's round is an out-of-line call, five per period;
  // fewer than half a period, NaN or beyond 2^53 periods is no whole period)
  const double periods = dt / period_;
  if (!(periods >= 0.5 && periods < 0x1p53)) return dt;
  const auto whole = static_cast<double>(static_cast<std::int64_t>(periods + 0.5));
  return std::fabs(periods - whole) < 1e-6 * whole ? whole * period_ : dt;
}

template <int N>
FrameTime InputCheck<N>::classify(double t) noexcept {
  if (!std::isfinite(t)) return FrameTime::NotFinite;
  if (!started_) return FrameTime::Fresh;
  const double gap = t - last_time_;
  if (gap > 0.0 && gap <= gap_max_) {
    candidate_count_ = 0;
    return FrameTime::Fresh;
  }
  // not in sequence with the last valid frame: a run of frames in sequence with each other
  // is a re-based clock
  const double run = t - candidate_time_;
  candidate_count_ =
      candidate_count_ > 0 && run > 0.0 && run <= gap_max_ ? candidate_count_ + 1 : 1;
  candidate_time_ = t;
  if (candidate_count_ >= kResyncFrames) {
    candidate_count_ = 0;
    started_ = false;  // adopted below as the first frame of the new base
    return FrameTime::Fresh;
  }
  return gap == 0.0 ? FrameTime::Frozen : (gap < 0.0 ? FrameTime::Backward : FrameTime::Ahead);
}

template <int N>
void InputCheck<N>::measure_axis(int i, const SensorFrame<N>& frame, double t,
                                 Measurement<N>& m) noexcept {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const double vmax = params_.velocity_max[i];
  auto reject = [&](Cause c) {
    if (m.cause[i] == Cause::None) m.cause[i] = c;
  };

  // the force: recent, finite and plausible, else NaN (no force)
  const double f = frame.force[i];
  if (!(frame.force_age <= params_.force_age_max)) {  // NaN: no age, no force
    m.force_silent.set(i);
    reject(Cause::ForceStale);
    m.force[i] = nan;
  } else if (!std::isfinite(f)) {
    m.force_invalid.set(i);
    reject(Cause::ForceNotFinite);
    m.force[i] = nan;
  } else if (std::fabs(f) > params_.force_max[i]) {
    // beyond the range: saturated, not absurd (a noisy push); timed by the monitor
    m.force_clamped.set(i);
    reject(Cause::ForceOutOfRange);
    m.force[i] = std::copysign(params_.force_max[i], f);
  } else {
    m.force[i] = f;
  }

  // the sample's own time: a sample too old to be a measurement is none
  const double age = frame.position_age[i];
  const bool stale = !(age <= gap_max_);
  const double ts = stale ? t : t - std::max(age, 0.0);
  const double x = stale ? nan : frame.position[i];
  if (stale) {
    m.position_invalid.set(i);
    reject(Cause::PositionStale);
  }

  // the position sample: judged by the motion it implies. Beyond the travel a sample is
  // invalid (a fault), but it is judged like any other: where it continues the measured
  // motion, the device is there, and the stop acts on it
  const bool in_range =
      std::isfinite(x) && x >= params_.position_min[i] && x <= params_.position_max[i];
  if (!in_range && !stale) {
    m.position_invalid.set(i);
    reject(std::isfinite(x) ? Cause::PositionOutOfRange : Cause::PositionNotFinite);
  }
  // (no rounding to whole periods: gap_max_ lies half a period from any of them)
  if (acquired_.test(i) && t - accepted_time_[i] > gap_max_) {
    acquired_.bits &= ~(1u << i);  // lost: the newest accepted sample is too old
  }
  const double since = elapsed(ts - accepted_time_[i]);
  const bool predicted = have_velocity_.test(i);
  const double prediction = accepted_position_[i] + (predicted ? velocity_[i] * since : 0.0);
  if (std::isfinite(x) && acquired_.test(i) && since <= kSameSample && x == accepted_position_[i]) {
    // the accepted sample again (the link brought nothing new this period): predicted
    m.measured.set(i);
    m.repeated.set(i);
    m.position[i] =
        accepted_position_[i] + (predicted ? velocity_[i] * (t - accepted_read_[i]) : 0.0);
    m.velocity[i] = predicted ? velocity_[i] : nan;
    return;
  }
  // the velocity of the frame, when it has a valid one
  bool frame_velocity = false;
  if (frame.has_velocity) {
    const double v = frame.velocity[i];
    if (std::isfinite(v) && std::fabs(v) <= vmax) {
      frame_velocity = true;
    } else {
      reject(std::isfinite(v) ? Cause::VelocityOutOfRange : Cause::VelocityNotFinite);
    }
  }
  // the jump threshold: farther from the prediction than the motion and one period at v_max
  const auto beyond_jump = [&](double xs, double since_a) {
    return std::fabs(xs - (accepted_position_[i] + (predicted ? velocity_[i] * since_a : 0.0))) >
           vmax * period_ + window(i, since_a);
  };

  if (std::isfinite(x) && acquired_.test(i)) {
    // over at least a period: samples stamped on arrival may come closer together than they
    // were taken (a sender that was late sends two at once)
    const double span = std::max(since, period_);
    const bool accept = since > kSameSample &&
                        std::fabs(x - accepted_position_[i]) <= vmax * span &&
                        (!predicted || std::fabs(x - prediction) <= window(i, since));
    if (accept) {
      double v = velocity_[i];
      if (frame_velocity) {
        v = frame.velocity[i];
      } else {
        const double raw = (x - accepted_position_[i]) / span;
        const double fc = params_.velocity_filter_hz[i];
        if (!predicted) {
          v = raw;
        } else {
          const double g = fc > 0.0 ? one_minus_exp_neg(2.0 * std::numbers::pi * fc * since) : 1.0;
          // no faster than the device can accelerate in the time since the last frame (at
          // least a period: frames that come in bursts)
          const double a = params_.acceleration_max[i];
          const double dv = g * (raw - velocity_[i]);
          const double dv_max = a * std::max(m.dt, period_);
          v = velocity_[i] + (a > 0.0 ? clamp(dv, -dv_max, dv_max) : dv);
        }
      }
      velocity_[i] = v;
      have_velocity_.set(i);
      if (frame_velocity) {
        frame_velocity_.set(i);
      } else {
        frame_velocity_.bits &= ~(1u << i);
      }
      take(i, x, ts, t);
      m.accepted.set(i);
      m.measured.set(i);
      m.position[i] = x;
      m.velocity[i] = v;
      return;
    }
    // rejected: counted, and a candidate of a new track (the encoder's offset changed)
    const double run = ts - acquire_time_[i];
    const bool repeat = acquire_count_[i] > 0 && run <= kSameSample && x == acquire_position_[i];
    if (!repeat) {
      m.rejected.set(i);
      reject(Cause::PositionJump);
      if (count_rejection(i, t)) m.encoder_jump.set(i);
      const double vc = predicted ? velocity_[i] : 0.0;
      const bool consistent =
          acquire_count_[i] > 0 && run > kSameSample &&
          std::fabs(x - acquire_position_[i]) <= vmax * std::max(run, period_) &&
          (!predicted || std::fabs(x - (acquire_position_[i] + vc * run)) <= window(i, run));
      acquire_count_[i] = consistent ? acquire_count_[i] + 1 : 1;
      acquire_position_[i] = x;
      acquire_time_[i] = ts;
      if (acquire_count_[i] >= kResyncFrames) {
        // the new track: adopted with its velocity; beyond the jump threshold it is a fault
        if (beyond_jump(x, since)) m.encoder_jump.set(i);
        m.shifted.set(i);
        m.shift[i] = x - prediction;
        if (frame_velocity) velocity_[i] = frame.velocity[i];
        take(i, x, ts, t);
        m.reacquired.set(i);
        m.accepted.set(i);
        m.measured.set(i);
        m.position[i] = x;
        m.velocity[i] = predicted || frame_velocity ? velocity_[i] : nan;
        return;
      }
    }
  } else if (std::isfinite(x)) {
    // (re-)acquisition: the first sample ever, or kResyncFrames consistent samples after a loss
    const double run = ts - acquire_time_[i];
    // the last candidate again (not renewed this period): it neither adds nor restarts
    const bool repeat = acquire_count_[i] > 0 && run <= kSameSample && x == acquire_position_[i];
    const bool consistent = acquire_count_[i] > 0 && run > kSameSample && run <= gap_max_ &&
                            std::fabs(x - acquire_position_[i]) <= vmax * std::max(run, period_);
    if (!repeat) {
      acquire_count_[i] = consistent ? acquire_count_[i] + 1 : 1;
      acquire_position_[i] = x;
      acquire_time_[i] = ts;
    }
    const int needed = ever_acquired_.test(i) ? kResyncFrames : 1;
    if (!repeat && acquire_count_[i] >= needed) {
      if (ever_acquired_.test(i)) {
        m.reacquired.set(i);
        // far from where the last accepted state predicts it: the encoder is not trusted
        if (!unpredicted_.test(i) && beyond_jump(x, since)) m.encoder_jump.set(i);
      }
      acquired_.set(i);
      ever_acquired_.set(i);
      unpredicted_.bits &= ~(1u << i);
      have_velocity_.bits &= ~(1u << i);
      take(i, x, ts, t);
      m.accepted.set(i);
      m.measured.set(i);
      m.position[i] = x;
      m.velocity[i] = nan;
      if (frame_velocity) {
        velocity_[i] = m.velocity[i] = frame.velocity[i];
        have_velocity_.set(i);
        frame_velocity_.set(i);
      }
      return;
    }
  }
  if (acquired_.test(i)) {
    // no sample to take within the allowance: predicted from the last accepted state
    m.measured.set(i);
    m.position[i] = prediction;
    m.velocity[i] = frame_velocity ? frame.velocity[i] : (predicted ? velocity_[i] : nan);
  } else {
    m.position[i] = accepted_position_[i];  // last known
    m.velocity[i] = nan;
  }
}

template <int N>
Measurement<N> InputCheck<N>::step(const SensorFrame<N>& frame) noexcept {
  Measurement<N> m;
  m.estop = frame.estop;
  m.enabling = frame.enabling;
  m.drive_fault = frame.drive_fault;
  const bool was_started = started_;
  m.time = classify(frame.time);
  if (!m.fresh()) {
    m.t = last_time_;
    m.position = accepted_position_;
    m.velocity.setConstant(std::numeric_limits<double>::quiet_NaN());
    m.force.setConstant(std::numeric_limits<double>::quiet_NaN());
    const Cause c = m.time == FrameTime::NotFinite  ? Cause::TimeNotFinite
                    : m.time == FrameTime::Frozen   ? Cause::TimeNotAdvancing
                    : m.time == FrameTime::Backward ? Cause::TimeBackward
                                                    : Cause::TimeJump;
    m.cause.fill(c);
    return m;
  }
  const double t = frame.time;
  if (!started_) {
    // the first frame, or the first of a re-based clock: no elapsed time, no velocity
    m.rebased = was_started;
    started_ = true;
    have_velocity_ = AxisMask{};
    if (m.rebased) {
      // the old samples' times mean nothing on the new clock: every axis is re-acquired
      acquired_ = AxisMask{};
      unpredicted_.bits = (1u << N) - 1u;
      acquire_count_.fill(0);
      for (auto& r : rejections_)
        r.fill(-std::numeric_limits<double>::infinity());
    }
  } else {
    m.dt = elapsed(t - last_time_);
    const double gap = m.dt / period_;
    if (gap > 1.5) m.missed_periods = static_cast<int>(gap + 0.5) - 1;
  }
  last_time_ = t;
  m.t = t;
  for (int i = 0; i < N; ++i)
    measure_axis(i, frame, t, m);
  return m;
}

#define IAD_INSTANTIATE(N)              \
  template struct InputLimitsParams<N>; \
  template class InputCheck<N>;
IAD_FOR_EACH_AXES(IAD_INSTANTIATE)
#undef IAD_INSTANTIATE

}  // namespace iad
