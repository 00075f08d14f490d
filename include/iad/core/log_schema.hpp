#pragma once
/// The log schema: every column that a log of iadctl can have, with its unit and where it comes
/// from, in the order writers put them. One table, read by every writer (simulate, run, replay),
/// by the readers that check what they are given, and by docs/log_format.md (generated from it:
/// `iadctl check-config --log-reference`).
///
/// A column is global (`time`, `status`, ...) or per axis (`x_force`, ..., `theta_force`: the
/// axis name, an underscore, the field). Canonical order: `time`, then for each axis in turn
/// its fields in the table's order, then the other global columns.
///
/// Header-only; only log_columns() allocates (it is not for the real-time path).

#include <algorithm>
#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/types.hpp"

namespace iad::log_schema {

/// Bumped when a column changes meaning or unit (adding a column does not bump it).
inline constexpr int kVersion = 1;

/// Who writes a column.
enum class Source : std::uint8_t {
  Sensor,      ///< the measurement the controller was given (an input of replay)
  Controller,  ///< the controller's output or state (recomputed by replay)
  Plant,       ///< the simulated device's true state (simulate only; passed through by replay)
};

constexpr std::string_view to_string(Source s) noexcept {
  switch (s) {
    case Source::Sensor:
      return "sensor";
    case Source::Controller:
      return "controller";
    case Source::Plant:
      return "plant";
  }
  return "unknown";
}

struct Column {
  std::string_view name;          ///< a global name, or the field of a per-axis column
  bool per_axis;                  ///< true: one column per axis, `A_name`
  std::string_view unit;          ///< the unit on x, y, z (or of the global column)
  std::string_view angular_unit;  ///< the unit on theta
  Source source;
  std::string_view meaning;
};

/// Every column, in canonical order within its kind (global or per axis).
inline constexpr std::array<Column, 26> kColumns{{
    {"time", false, "s", "s", Source::Sensor,
     "the frame's timestamp (SensorFrame::time); in `simulate`'s log t = 0 is the operator's "
     "start and the rows before it (t < 0) are the force sensor's tare at enable, nobody at the "
     "handle (controller.force.tare_samples)"},
    {"force", true, "N", "N·m", Source::Sensor, "handle force (torque on theta), as measured"},
    {"position", true, "m", "rad", Source::Sensor, "encoder position, as measured"},
    {"velocity", true, "m/s", "rad/s", Source::Controller,
     "the velocity the controller used: measured when the frame has one, else its estimate "
     "from the positions (replay takes it as measured when every axis has it)"},
    {"velocity_desired", true, "m/s", "rad/s", Source::Controller,
     "v_d, the shaped admittance velocity"},
    {"acceleration_desired", true, "m/s²", "rad/s²", Source::Controller,
     "a_d, the shaped acceleration"},
    {"position_reference", true, "m", "rad", Source::Controller,
     "x_ref, the integral of v_d (the position loop's reference)"},
    {"command", true, "A", "A", Source::Controller, "the motor current written to the drive"},
    {"brake_command", true, "0/1", "0/1", Source::Controller,
     "1 while the controller asks the axis's holding brake to act"},
    {"stop", true, "code", "code", Source::Controller,
     "the axis's stop: 0 normal, 1 ramping, 2 holding (SOS), 3 torque off (STO), 4 unmeasured "
     "(its current ramps to the safe state: neither ramped nor held)"},
    {"drive_position", true, "m", "rad", Source::Plant, "true position of the drive side"},
    {"drive_velocity", true, "m/s", "rad/s", Source::Plant, "true velocity of the drive side"},
    {"structure_position", true, "m", "rad", Source::Plant,
     "true position of the structure (the handle side of the flexible mode)"},
    {"structure_velocity", true, "m/s", "rad/s", Source::Plant, "true velocity of the structure"},
    {"current", true, "A", "A", Source::Plant, "the motor's actual current (after the drive loop)"},
    {"operator_force", true, "N", "N·m", Source::Plant,
     "the operator's true force f_H (before the sensor)"},
    {"brake", true, "0/1", "0/1", Source::Plant, "1 while the holding brake acts"},
    {"status", false, "code", "code", Source::Controller,
     "the frame's worst status: 0 ok, 1 saturated, -1 invalid input, -2 fault"},
    {"safety_mode", false, "code", "code", Source::Controller,
     "0 normal, 1 hands-off, 2 holding, 3 stopping, 4 stopped, 5 unmeasured (an axis not in "
     "STO is not measured; docs/safety.md)"},
    {"faults_active", false, "bits", "bits", Source::Controller,
     "bit i set while fault i is detected (the fault numbers of docs/safety.md)"},
    {"faults_latched", false, "bits", "bits", Source::Controller,
     "bit i set once fault i latched, until a reset"},
    {"payload_estimate", false, "kg", "kg", Source::Controller,
     "the payload the controller's model carries: its online estimate "
     "(controller.payload_estimation), else model.payload"},
    {"payload", false, "kg", "kg", Source::Plant, "the payload the simulated device carries"},
    {"quick_stop", false, "bits", "bits", Source::Controller,
     "bit i set while axis i is handed to its drive's quick stop (CiA 402 Quick stop active; "
     "docs/safety.md#the-drives-quick-stop)"},
    // the fit of identify --out (one table per identification, not a log of a run)
    {"command_filtered", true, "A", "A", Source::Controller,
     "identify --out: the measured command after the zero-phase filter"},
    {"command_model", true, "A", "A", Source::Controller,
     "identify --out: the command the identified model predicts"},
}};

/// The columns of a run's log (every column but the identification's and the reserved ones).
inline constexpr std::size_t kRunColumns = 24;
static_assert(kColumns[kRunColumns].name == "command_filtered");

/// The names of the run-log columns whose source is one of `sources`, in canonical order:
/// `time`, each axis's fields, the other global columns.
inline std::vector<std::string> log_columns(std::initializer_list<Source> sources) {
  const auto wanted = [&sources](const Column& c) {
    return std::find(sources.begin(), sources.end(), c.source) != sources.end();
  };
  std::vector<std::string> names;
  if (wanted(kColumns[0])) names.emplace_back(kColumns[0].name);  // time
  for (const auto axis : kIadAxisNames) {
    for (std::size_t i = 0; i < kRunColumns; ++i) {
      const Column& c = kColumns[i];
      if (c.per_axis && wanted(c)) names.push_back(std::string(axis) + "_" + std::string(c.name));
    }
  }
  for (std::size_t i = 1; i < kRunColumns; ++i) {
    const Column& c = kColumns[i];
    if (!c.per_axis && wanted(c)) names.emplace_back(c.name);
  }
  return names;
}

}  // namespace iad::log_schema
