#pragma once
/// The closed-loop runner: a named scenario (operator model or excitation) drives the
/// simulated IAD through the controller exactly as hardware would be driven:
///
/// <pre>
///   first, the controller's tare window at rest (RunOptions::pre_roll periods, t < 0)
///   every period k:  f_H = operator.force(state)   apply_operator_force(f_H)
///                    frame = device.read()   command = controller.step(frame)
///                    device.write(command)   record(frame, command, state)   device.advance()
/// </pre>
/// The controller is iad::Controller<4>::create(controller params); the identify-* scenarios
/// replace it by the excitation loop of excitation.hpp. Not RT code: the runner allocates its
/// recording up front and calls the progress callback about every 1 % of the run.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/controller.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/safety_outcome.hpp"
#include "iad/sim/excitation.hpp"
#include "iad/sim/faults.hpp"
#include "iad/sim/operators.hpp"
#include "iad/sim/simulated_device.hpp"

namespace iad::sim {

/// Back-and-forth motion of one axis by a sine force
/// (docs/reproduce.md#figs-7-and-8-error-and-command-noise).
struct BackAndForthParams {
  double amplitude{40.0};     ///< [N], in [0, 1000] (40 N)
  double frequency_hz{0.25};  ///< [Hz], in (0, 50] (0.25 Hz)

  void validate(Validator& v) const;
};

/// The parameters of every operator model (YAML section `operators:`).
struct OperatorParams {
  SineForceParams sine;
  BackAndForthParams back_and_forth;
  RotatingForceParams rotating;
  HumanParams human;
  PickPlaceParams pick_place;

  void validate(Validator& v) const;  // keys sine, back_and_forth, rotating, human, pick_place
};

/// Everything the simulator needs besides the controller.
struct SimParams {
  SimulatedDeviceParams device;  ///< period, substeps, plant, sensors
  OperatorParams operators;
  ExcitationParams excitation;

  void validate(Validator& v) const;  // keys device, operators, excitation
};

struct RunOptions {
  std::string scenario{"sine"};              ///< a name of list_scenarios()
  std::optional<ControllerType> controller;  ///< overrides the controller params' type
  std::optional<double> payload;             ///< overrides plant.payload [kg]
  std::optional<double> seconds;             ///< overrides the scenario's default duration [s]
  std::uint64_t seed{1};                     ///< sensor and operator noise
  int subject{0};                            ///< virtual subject of maze and circles, >= 0
  std::vector<Vec<4>> replay_force;          ///< force samples at the period, for "replay"
  std::vector<FaultEvent> faults;            ///< injected faults (faults.hpp), t as recorded
  /// Periods at rest before the operator starts: by default the controller's tare window
  /// (controller.force.tare_samples; none for the identify-* runs). The operator, the faults
  /// and the figures keep t = 0 as their start.
  std::optional<int> pre_roll;
  /// Records the pre-roll's rows too, with t < 0 (a log that `replay` runs again from the
  /// tare: iadctl simulate); otherwise the recording starts at t = 0.
  bool record_pre_roll{false};
  std::function<void(double fraction_done)> progress;  ///< optional, about every 1 %
  /// When set, each period's row (Recording::names' order) goes here and the Recording keeps
  /// no columns: a run of any length in constant memory.
  std::function<void(std::span<const double> row)> row_sink;
  /// The mechanics: empty for the project's plant, else an engine (MuJoCo: iad/mujoco).
  EngineFactory engine;
};

/// Per-period time series, as named columns of equal length: the log schema's sensor,
/// controller and plant columns (iad/core/log_schema.hpp, docs/log_format.md), in its order.
struct Recording {
  std::string scenario;
  std::string controller;  ///< pid, ct, openloop, or excitation
  std::uint64_t seed{0};
  int subject{0};
  double payload{0.0};
  double period{0.002};
  std::size_t pre_roll{0};  ///< recorded rows with t < 0: the tare at rest, nobody at the handle
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  SafetyOutcome safety;  ///< what the safety functions did (empty for the identify-* runs)

  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.front().size(); }
  /// The column of that name, or nullptr.
  const std::vector<double>* column(std::string_view name) const noexcept;
};

/// The columns of a Recording: time, 16 per axis, 6 global.
inline constexpr std::size_t kRecordingColumns = 1 + 4 * 16 + 7;

struct ScenarioInfo {
  std::string_view name;
  std::string_view description;  ///< one line
  double default_seconds;        ///< 0: from the task (maze, circles, replay, identify)
};

/// The registry: sine, back-and-forth-x, back-and-forth-y, maze, circles, rotating-force,
/// replay, identify-x, identify-y, identify-z, identify-theta.
std::span<const ScenarioInfo> list_scenarios() noexcept;

/// Runs one scenario. Errors: unknown scenario, invalid parameters, replay without samples.
Expected<Recording> run_scenario(const SimParams& sim, const ControllerParams<4>& controller,
                                 const RunOptions& options);

/// The matched variant of the paper's controller, for tests and examples: a controller that
/// knows `device`'s plant exactly. It is paper_controller_params() (configs/iad4.yaml's
/// controller section) with the controller type `type`, the device's period, and the plant's
/// truth at zero payload in place of the identified model: per axis the model's M, f_v, f_c,
/// gravity and payload inertia, the drive's K_f, I_max and τ_i. Nothing else changes: on a
/// plant whose truth is the paper's identified row it is paper_controller_params() itself; on
/// the shipped plant (the measured row) its x and y model are the measured row.
ControllerParams<4> matched_controller_params(const SimulatedDeviceParams& device,
                                              ControllerType type);

}  // namespace iad::sim
