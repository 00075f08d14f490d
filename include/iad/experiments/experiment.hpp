#pragma once
/// The paper's experiments, one definition each, run on the simulated IAD by `iadctl reproduce`.
///
/// An experiment reads the configuration (never retunes the plant), runs, and returns its
/// metrics (computed from the run), the time series behind its figure, and its comparisons with
/// the paper's figures. Not RT code.

#include <string>
#include <vector>

#include "iad/core/expected.hpp"
#include "iad/io/config.hpp"
#include "iad/io/csv_log.hpp"
#include "iad/io/json.hpp"
#include "iad/sim/plant_engine.hpp"

namespace iad::experiments {

/// The paper's figure beside this run's, for the report.
struct Comparison {
  std::string metric;     ///< key in this experiment's metrics, e.g. "jerk_basic"
  std::string what;       ///< e.g. "jerk, basic saturation"
  std::string unit;       ///< e.g. "m/s³"
  double paper{0.0};      ///< the paper's figure
  double tolerance{0.1};  ///< relative difference within which the two agree
  /// Why this run differs from the paper, said in one sentence; the report prints it when the
  /// figures differ by more than the tolerance.
  std::string why_differs;
};

struct Result {
  io::JsonTree metrics;  ///< keys relative to the experiment ("x.error_reduction")
  std::vector<Comparison> comparisons;
  /// Time series, one CSV each: file stem (e.g. "fig5") and table.
  std::vector<std::pair<std::string, io::LogTable>> series;
  std::vector<std::string> notes;  ///< free remarks for the report
};

struct Context {
  io::Config config;
  bool quick{false};  ///< shorter runs and fewer subjects, for tests
  unsigned seed{1};
  sim::EngineFactory engine;  ///< the simulated device's mechanics: empty, the project's plant
};

struct Experiment {
  std::string name;         ///< "fig5"
  std::string description;  ///< one line
  Expected<Result> (*run)(const Context&);
};

/// Every experiment, in the paper's order.
const std::vector<Experiment>& all_experiments();

}  // namespace iad::experiments
