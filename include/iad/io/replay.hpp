#pragma once
/// Offline replay: the controller run over a recorded sensor log, for tuning and regression.
///
/// Not RT code: it allocates the output table; the controller inside runs exactly as online.

#include "iad/core/controller.hpp"
#include "iad/core/safety_outcome.hpp"
#include "iad/io/csv_log.hpp"

namespace iad::io {

/// The columns a replay needs: time, and per axis A_force and A_position (A_velocity optional,
/// used as the measured velocity when every axis has it).
std::vector<std::string> replay_required_columns();

/// Runs the controller over `log` (which must have replay_required_columns() and the config's
/// period) and returns every input column plus, per axis, A_velocity_desired,
/// A_acceleration_desired, A_command, and `status` (the frame's worst Status as an integer:
/// 0 ok, 1 saturated, -1 invalid input, -2 fault) and `safety_mode` (0 normal, 1 hands-off,
/// 2 holding, 3 stopping, 4 stopped).
/// The safety functions run on the logged encoder columns: `safety`, when given, receives what
/// they would have done.
Expected<LogTable> replay(const LogTable& log, const ControllerParams<4>& params,
                          SafetyOutcome* safety = nullptr);

}  // namespace iad::io
