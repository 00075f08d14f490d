#include "iad/core/power_stage.hpp"

#include <cmath>
#include <cstdint>

#include "iad/core/validation.hpp"

namespace iad {

template <int N>
PowerStage<N>::PowerStage(const Params& p, BrakeControl<N> brakes, ReleaseHold<N> hold)
    : params_(p), brakes_(std::move(brakes)), hold_(std::move(hold)) {
  released_.bits = ((1u << N) - 1u) & ~p.brake.bits;
}

template <int N>
Expected<PowerStage<N>> PowerStage<N>::create(const Params& params) {
  Validator v;
  v.positive("safe_step", params.safe_step);
  for (int i = 0; i < N; ++i) {
    if (!(params.resume_step[i] >= params.safe_step[i])) {
      v.fail(Validator::indexed("resume_step", i),
             "must be >= safe_step " + format_number(params.safe_step[i]) + " (got " +
                 format_number(params.resume_step[i]) + ")");
    }
  }
  v.non_negative("quick_stop_time", params.quick_stop_time);
  v.non_negative("standstill_velocity", params.standstill_velocity);
  if (!v.ok()) return unexpected(v.to_error("power stage"));
  auto brakes = BrakeControl<N>::create(params.brake, params.brake_engage_time);
  if (!brakes) return unexpected(brakes.error());
  auto hold = ReleaseHold<N>::create(params.hold, params.brake);
  if (!hold) return unexpected(hold.error());
  return PowerStage(params, std::move(*brakes), std::move(*hold));
}

template <int N>
AxisMask PowerStage<N>::hand_over(const Input& in) noexcept {
  // the drive's quick stop: on once unmeasured for t_qs (never over STO); handed back once
  // measured, the controller's own stop over (normal: never stopped, or reset), at rest and
  // the command at the drive's current (at once when the drive does not report its current:
  // there is nothing to meet). The axes whose command meets the drive's current
  AxisMask meet;
  counting_ = false;
  for (int i = 0; i < N; ++i) {
    const AxisStop st = in.stop[static_cast<std::size_t>(i)];
    const std::uint32_t bit = 1u << i;
    if (!in.measured.test(i)) {
      unmeasured_[i] += in.dt;
      counting_ = true;
      const double t_qs = params_.quick_stop_time[i];
      if (st != AxisStop::TorqueOff && in.enabled && t_qs > 0.0 &&
          unmeasured_[i] >= t_qs * (1.0 - 1e-9)) {
        quick_stop_.bits |= bit;
      }
    } else {
      unmeasured_[i] = 0.0;
    }
    if (st == AxisStop::TorqueOff) {
      quick_stop_.bits &= ~bit;
    } else if ((quick_stop_.bits & bit) && in.measured.test(i)) {
      const double drive = in.drive_current[i];
      const double last = in.last_current[i];
      if (!std::isfinite(drive) ||
          (st == AxisStop::Normal && std::fabs(in.velocity[i]) <= params_.standstill_velocity[i] &&
           std::fabs(last - drive) <= params_.resume_step[i])) {
        quick_stop_.bits &= ~bit;  // the hand-back: the power-up ramp goes on from here
      } else {
        meet.bits |= bit;
      }
    }
  }
  return meet;
}

template <int N>
typename PowerStage<N>::Output PowerStage<N>::step(const Input& in) noexcept {
  Output out;
  out.current = in.current;
  const AxisMask powered{~ramping_.bits};  // the current held each of these last period
  const AxisMask commanded = brakes_.commanded();
  AxisMask wanted;
  constexpr std::uint32_t kAll = (1u << N) - 1u;
  const AxisMask meet = (in.measured.bits & kAll) != kAll || quick_stop_.any() || counting_
                            ? hand_over(in)
                            : AxisMask{};
  for (int i = 0; i < N; ++i) {
    const AxisStop st = in.stop[static_cast<std::size_t>(i)];
    double& u = out.current[i];
    const double last = in.last_current[i];
    const double step = params_.safe_step[i];
    if (st == AxisStop::TorqueOff) {
      u = 0.0;  // STO: no current that can produce motion
      ramping_.set(i);
      resuming_.bits &= ~(1u << i);
      wanted.set(i);
    } else if (meet.test(i)) {
      const double up = params_.resume_step[i];
      u = last + clamp(in.drive_current[i] - last, -up, up);  // meets what the drive gives
      ramping_.set(i);
      wanted.set(i);
    } else if (!in.measured.test(i)) {
      u = last + clamp(in.safe_current[i] - last, -step, step);  // to the safe state
      ramping_.set(i);
      wanted.set(i);
    } else if (ramping_.test(i) || resuming_.test(i)) {
      // from unpowered (or from the last current) to the computed current (the release hold's
      // start behind a brake), at a bounded rate (and not before the feedback has a velocity to
      // act on)
      const double up = params_.resume_step[i];
      const double target = ramping_.test(i) && hold_.axes().test(i) && commanded.test(i)
                                ? hold_.start_current(i, in.safe_current[i])
                                : u;
      if (std::fabs(target - last) > up || !std::isfinite(in.velocity[i])) {
        u = last + clamp(target - last, -up, up);
        if (ramping_.test(i)) wanted.set(i);  // a brake opens only once the drive holds
      } else {
        u = target;
        ramping_.bits &= ~(1u << i);
        resuming_.bits &= ~(1u << i);
      }
    }
    if (in.stop_brake.test(i)) wanted.set(i);
  }
  out.quick_stop = quick_stop_;
  const auto b = brakes_.step(wanted, in.fresh, in.dt);

  // a brake that opens: the axis is held where it is, its current from the one stored
  typename ReleaseHold<N>::Input hi;
  hi.engaged.bits = b.brake.bits & ~commanded.bits;
  hi.powered = powered;
  hi.released.bits = commanded.bits & ~b.brake.bits;
  hi.braked = b.brake;
  hi.open = b.released;
  hi.measured = in.measured;
  hi.position = in.position;
  hi.velocity = in.velocity;
  hi.current = out.current;
  hi.last_current = in.last_current;
  hi.safe_current = in.safe_current;
  hi.dt = in.dt;
  const auto h = hold_.step(hi);
  for (int i = 0; i < N; ++i) {
    if (h.active.test(i)) out.current[i] = h.current[i];
  }
  holds_ = b.holds;
  released_.bits = b.released.bits & ~h.active.bits;
  seed_ = h.seed;
  out.brake = b.brake;
  out.holds = b.holds;
  out.released = released_;
  out.seed = h.seed;
  return out;
}

template class PowerStage<1>;
template class PowerStage<2>;
template class PowerStage<3>;
template class PowerStage<4>;
template class PowerStage<6>;

}  // namespace iad
