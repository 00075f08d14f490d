#include "iad/core/safety_detectors.hpp"

#include <cmath>

namespace iad {

template <int N>
Expected<SafetyDetectors<N>> SafetyDetectors<N>::create(const SafetyParams<N>& params,
                                                        const Vec<N>& current_max) {
  Validator v;
  params.validate(v);
  v.positive("drive.current_max", current_max);
  if (!v.ok()) return unexpected(v.to_error("safety detectors"));
  return SafetyDetectors(params, current_max);
}

template <int N>
void SafetyDetectors<N>::reset() noexcept {
  travel_.setZero();
  moved_ = AxisMask{};
  last_force_.setConstant(std::numeric_limits<double>::quiet_NaN());
}

template <int N>
void SafetyDetectors<N>::observe(const Measurement<N>& m, const CommandFrame<N>& last, double dt,
                                 SafetyObservation<N>& obs) noexcept {
  const SafetyParams<N>& p = params_;
  // the force: beyond its range (clamped), saturation, hands-off, a reading that does not
  // change
  obs.force_clamped = m.force_clamped;
  bool hands_off = true;
  for (int i = 0; i < N; ++i) {
    const double f = m.force[i];
    if (m.force_invalid.test(i) || m.force_silent.test(i)) continue;
    if (std::fabs(f) >= p.force_saturation[i]) obs.force_saturated.set(i);
    if (std::fabs(f) >= p.hands_off_force[i]) hands_off = false;
  }
  obs.hands_off_now = hands_off;
  // the readings, not the force: a tracked bias moves the force of a stuck sensor
  obs.force_unchanged = !hands_off && (m.reading.array() == last_force_.array()).all();
  last_force_ = m.reading;

  // the device against the last command
  const AxisMask moved_before = moved_;
  moved_ = AxisMask{};
  for (int i = 0; i < N; ++i) {
    if (std::fabs(last.current[i]) >= current_max_[i]) obs.command_saturated.set(i);
    const double v = m.velocity[i];
    if (!m.measured.test(i) || !std::isfinite(v)) continue;
    const double vd = last.velocity_desired[i];
    const double dv = v - vd;
    if (std::fabs(dv) > p.following_error_max[i]) obs.following_error.set(i);
    // standstill: the travel relative to the reference since |v_d| fell to the standstill
    // velocity; beyond the window the alarm stays on while the axis still moves by itself
    if (window_[i] > 0.0 && std::fabs(vd) <= p.standstill_velocity[i]) {
      if (moved_before.test(i)) {
        if (std::fabs(dv) > p.standstill_velocity[i]) moved_.set(i);
      } else {
        travel_[i] += dt * dv;
        if (std::fabs(travel_[i]) > window_[i]) {
          moved_.set(i);
          travel_[i] = 0.0;  // re-armed where the axis comes to rest
        }
      }
    } else {
      travel_[i] = 0.0;
    }
  }
  obs.standstill_moved = moved_;

  // the stop ramps: an axis in a ramp whose measured speed exceeds the ramp's by more than the
  // following-error bound
  for (int i = 0; i < N; ++i) {
    const double v = m.velocity[i];
    if (last.safety.ramping.test(i) && std::isfinite(v) &&
        std::fabs(v) > std::fabs(last.velocity_desired[i]) + p.following_error_max[i]) {
      obs.stop_ramp.set(i);
    }
  }
}

template class SafetyDetectors<1>;
template class SafetyDetectors<2>;
template class SafetyDetectors<3>;
template class SafetyDetectors<4>;
template class SafetyDetectors<6>;

}  // namespace iad
