#pragma once
/// The values that cross the controller boundary once per control period.

#include <array>
#include <cstdint>

#include "iad/core/safety_monitor.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"

namespace iad {

/// What the device reports at the start of a period. Frame: device axes (joint space).
template <int N>
struct SensorFrame {
  double time{0.0};                 ///< timestamp of the sample [s], strictly increasing
  Vec<N> force{Vec<N>::Zero()};     ///< operator force on the handle per axis [N or N·m]
  Vec<N> position{Vec<N>::Zero()};  ///< encoder position per axis [m or rad]
  Vec<N> velocity{Vec<N>::Zero()};  ///< measured velocity [m/s or rad/s], if has_velocity
  bool has_velocity{false};         ///< false: the controller differentiates the position
  /// How old each axis's position (and velocity) sample is at `time` [s]: a device whose
  /// samples come over a link stamps their age (0: sampled at `time`, as in-process devices).
  Vec<N> position_age{Vec<N>::Zero()};
  double force_age{0.0};  ///< how old the force sample is at `time` [s] (0: sampled at `time`)
  AxisMask drive_fault;   ///< the axis's drive has left Operation enabled by itself (its Fault)
  /// The drives' actual motor current [A] (a CiA 402 drive's torque actual over K_f), if
  /// has_current: where the controller takes an axis back from its drive's quick stop
  Vec<N> current{Vec<N>::Zero()};
  bool has_current{false};  ///< false: the device does not report it
  bool estop{false};        ///< the emergency-stop input is pressed
  bool enabling{true};      ///< the enabling (dead-man) input is held
};

/// What the controller sends to the drives, with what it computed on the way.
template <int N>
struct CommandFrame {
  std::uint32_t sequence{0};                    ///< counts every step(): a drive's watchdog
  Vec<N> current{Vec<N>::Zero()};               ///< motor current command per axis [A]
  Vec<N> velocity_desired{Vec<N>::Zero()};      ///< v_d[k] [m/s or rad/s]
  Vec<N> acceleration_desired{Vec<N>::Zero()};  ///< a_d[k] = (v_d[k+1] - v_d[k]) / T
  Vec<N> position_reference{Vec<N>::Zero()};    ///< x_ref, the integral of v_d [m or rad]
  Vec<N> velocity_measured{Vec<N>::Zero()};     ///< the velocity estimate used by feedback
  Status status{Status::Ok};                    ///< worst axis status
  Cause frame_cause{Cause::None};               ///< a cause that concerns the whole frame (time)
  AxisMask brake;                               ///< engage the axis's holding brake
  /// the axis is handed to its drive's quick stop: its ramp, then it holds (CiA 402 Quick stop
  /// active, option code 6; docs/safety.md#the-drives-quick-stop); the current is not followed
  AxisMask quick_stop;
  double payload_estimate{0.0};  ///< the model's payload [kg]: the online estimate when it is on
  std::array<AxisReport, N> axes{};  ///< per-axis trace of limits and faults
  SafetyReport safety{};             ///< the safety monitor's mode and faults
};

}  // namespace iad
