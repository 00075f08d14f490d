#pragma once
/// TelemetryRecord<N>: what the real-time loop logs of one period, as a fixed-size POD.
///
/// The loop fills one record per executed period from the SensorFrame it read and the
/// CommandFrame the controller returned, and pushes it into a preallocated SpscRing; a writer
/// thread hands it to the consumer (CSV, vector, ...). Axes in device order, SI units.
/// RT-safe: make_record() is noexcept and never allocates.

#include <array>
#include <cstdint>
#include <type_traits>

#include "iad/core/frames.hpp"
#include "iad/core/safe_stop.hpp"
#include "iad/core/status.hpp"

namespace iad::rt {

template <int N>
struct TelemetryRecord {
  std::int64_t period{0};         ///< index k of the period since the start (skipped periods count)
  double loop_time{0.0};          ///< deadline of the period since the start [s] (k·T)
  double wake_latency{0.0};       ///< wake-up time minus deadline [s]; 0 in simulated time
  double time{0.0};               ///< SensorFrame::time, the device's timestamp [s]
  std::array<double, N> force{};  ///< handle force [N or N·m]
  std::array<double, N> position{};              ///< encoder position [m or rad]
  std::array<double, N> velocity_measured{};     ///< the estimate used by feedback [m/s, rad/s]
  std::array<double, N> velocity_desired{};      ///< v_d [m/s or rad/s]
  std::array<double, N> acceleration_desired{};  ///< a_d [m/s² or rad/s²]
  std::array<double, N> position_reference{};    ///< x_ref [m or rad]
  std::array<double, N> current{};               ///< motor current command [A]
  Status status{Status::Ok};                     ///< CommandFrame::status
  Cause frame_cause{Cause::None};                ///< CommandFrame::frame_cause
  SafetyMode safety_mode{SafetyMode::Normal};    ///< CommandFrame::safety.mode
  std::uint32_t faults_active{0};                ///< CommandFrame::safety.active (bit i: Fault i)
  std::uint32_t faults_latched{0};               ///< CommandFrame::safety.latched (bit i: Fault i)
  std::uint32_t brake{0};                        ///< CommandFrame::brake (bit i: axis i)
  double payload_estimate{0.0};                  ///< CommandFrame::payload_estimate [kg]
  std::array<AxisStop, N> stop{};                ///< each axis's stop (axis_stop())
  std::uint32_t quick_stop{0};                   ///< CommandFrame::quick_stop (bit i: axis i)
};

static_assert(std::is_trivially_copyable_v<TelemetryRecord<4>>);
static_assert(std::is_standard_layout_v<TelemetryRecord<4>>);

/// One record from a period's input and output. RT-safe.
template <int N>
TelemetryRecord<N> make_record(std::int64_t period, double loop_time, double wake_latency,
                               const SensorFrame<N>& in, const CommandFrame<N>& out) noexcept {
  TelemetryRecord<N> r;
  r.period = period;
  r.loop_time = loop_time;
  r.wake_latency = wake_latency;
  r.time = in.time;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    r.force[k] = in.force[i];
    r.position[k] = in.position[i];
    r.velocity_measured[k] = out.velocity_measured[i];
    r.velocity_desired[k] = out.velocity_desired[i];
    r.acceleration_desired[k] = out.acceleration_desired[i];
    r.position_reference[k] = out.position_reference[i];
    r.current[k] = out.current[i];
    r.stop[k] = axis_stop(out.safety, i);
  }
  r.status = out.status;
  r.frame_cause = out.frame_cause;
  r.safety_mode = out.safety.mode;
  r.faults_active = out.safety.active.bits;
  r.faults_latched = out.safety.latched.bits;
  r.brake = out.brake.bits;
  r.payload_estimate = out.payload_estimate;
  r.quick_stop = out.quick_stop.bits;
  return r;
}

/// The record as a row of the log's sensor and controller columns (log_schema::log_columns(
/// {Source::Sensor, Source::Controller}), in that order: time; per axis force, position,
/// velocity, velocity_desired, acceleration_desired, position_reference, current, brake, stop;
/// status, safety_mode, faults_active, faults_latched, payload_estimate, quick_stop). `row`
/// holds at least 1 + 9 N + 6 values.
template <int N>
void fill_log_row(const TelemetryRecord<N>& r, double* row) noexcept {
  std::size_t j = 0;
  row[j++] = r.time;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    row[j++] = r.force[i];
    row[j++] = r.position[i];
    row[j++] = r.velocity_measured[i];
    row[j++] = r.velocity_desired[i];
    row[j++] = r.acceleration_desired[i];
    row[j++] = r.position_reference[i];
    row[j++] = r.current[i];
    row[j++] = (r.brake >> i) & 1u;
    row[j++] = static_cast<double>(r.stop[i]);
  }
  row[j++] = static_cast<double>(static_cast<int>(r.status));
  row[j++] = static_cast<double>(static_cast<int>(r.safety_mode));
  row[j++] = r.faults_active;
  row[j++] = r.faults_latched;
  row[j++] = r.payload_estimate;
  row[j] = r.quick_stop;
}

}  // namespace iad::rt
