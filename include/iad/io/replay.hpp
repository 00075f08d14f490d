#pragma once
/// Offline replay: the controller run over a recorded sensor log, for tuning and regression.
///
/// Not RT code: it allocates its tables; the controller inside runs exactly as online.

#include <span>
#include <string>
#include <vector>

#include "iad/core/controller.hpp"
#include "iad/core/safety_outcome.hpp"
#include "iad/io/csv_log.hpp"

namespace iad::io {

/// The columns a replay needs: time, and per axis A_force and A_position (A_velocity optional,
/// used as the measured velocity when every axis has it).
std::vector<std::string> replay_required_columns();

/// The controller over a log, row by row. Its output has the input's columns and the log
/// schema's controller columns (docs/log_format.md): those it recomputes (per axis velocity,
/// velocity_desired, acceleration_desired, position_reference, command, brake_command, stop;
/// status, safety_mode, faults_active, faults_latched, payload_estimate, quick_stop) replace the
/// input's, the others (sensor, plant, unknown) pass through; canonical order, unknown columns
/// last, never a name twice. The safety functions run on the logged encoder columns.
class Replayer {
 public:
  /// Errors: a required column missing, invalid controller params.
  static Expected<Replayer> create(std::span<const std::string> input_names,
                                   const ControllerParams<4>& params);
  const std::vector<std::string>& names() const { return names_; }
  /// One period: `in` in the input's columns, `out` in names(); `safety`, when given, receives
  /// what the safety functions would have done.
  void step(std::span<const double> in, std::span<double> out, SafetyOutcome* safety = nullptr);

 private:
  Replayer(Controller<4> controller) : controller_(std::move(controller)) {}
  Controller<4> controller_;
  std::vector<std::string> names_;
  std::vector<int> from_input_;    // per output column: the input column, or -1
  std::vector<int> from_command_;  // per output column: the recomputed value, or -1
  std::vector<double> computed_;
  int time_{-1};
  std::array<int, 4> force_{}, position_{}, velocity_{};
  bool has_velocity_{false};
};

/// The whole of a log in memory (Replayer over every row).
Expected<LogTable> replay(const LogTable& log, const ControllerParams<4>& params,
                          SafetyOutcome* safety = nullptr);

}  // namespace iad::io
