#pragma once
/// `iadctl reproduce`: every experiment, then metrics.json, one CSV per series, the figures
/// (scripts/plot_figures.py, matplotlib) and report.md in the output folder. Not RT code.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "iad/experiments/experiment.hpp"

namespace iad::experiments {

struct ReproduceOptions {
  std::filesystem::path out{"out"};
  bool quick{false};
  std::vector<std::string> only;      ///< experiment names; empty: all
  std::string device{"sim"};          ///< the device's name in the report
  sim::EngineFactory engine;          ///< its mechanics (empty: the project's plant)
  int jobs{2};                        ///< experiments run in parallel (they are independent)
  bool plots{true};                   ///< run the plotting script
  std::filesystem::path plot_script;  ///< default: scripts/plot_figures.py of the source tree
  unsigned seed{1};
  std::function<void(const std::string&)> progress;  ///< called as each experiment ends
};

struct ReproduceSummary {
  io::JsonTree metrics;              ///< every experiment's metrics, under its name
  std::string report;                ///< report.md's text
  std::string table;                 ///< the comparison table (Markdown), for the terminal
  double seconds{0.0};               ///< wall-clock time of the run
  std::vector<std::string> figures;  ///< PNG files written
};

Expected<ReproduceSummary> reproduce(const io::Config& config, const ReproduceOptions& options);

}  // namespace iad::experiments
