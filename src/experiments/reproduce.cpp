#include "iad/experiments/reproduce.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <thread>

#include "iad/io/files.hpp"

namespace iad::experiments {
namespace {

std::string fmt(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  const double a = std::fabs(v);
  std::snprintf(buf, sizeof buf,
                a >= 100 ? "%.0f" : (a >= 10 ? "%.1f" : (a >= 1 ? "%.2f" : "%.3f")), v);
  return buf;
}

double number(const io::JsonTree& t, const std::string& key) {
  const io::JsonScalar* v = t.find(key);
  if (v == nullptr) return std::nan("");
  if (const double* d = std::get_if<double>(v)) return *d;
  return std::nan("");
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

/// The outputs of the last run in a folder, one file name per line (outputs.txt): a rerun
/// removes those it does not write again, so the folder holds one run, and nothing else of
/// the user's is ever touched.
constexpr const char* kManifest = "outputs.txt";

std::vector<std::string> read_manifest(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  auto text = io::read_bounded(dir / kManifest, io::kConfigMaxBytes, "list of outputs");
  if (!text) return names;
  std::istringstream in(*text);
  std::string line;
  while (std::getline(in, line)) {
    // a plain file name of this folder, nothing else
    if (!line.empty() && line.find('/') == std::string::npos && line != "." && line != "..")
      names.push_back(line);
  }
  return names;
}

}  // namespace

Expected<ReproduceSummary> reproduce(const io::Config& config, const ReproduceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!config.simulation) {
    return unexpected(ErrorCode::InvalidArgument,
                      config.source +
                          ": no 'simulation' section: the experiments run on the "
                          "simulated device");
  }
  // which experiments
  std::vector<const Experiment*> chosen;
  for (const auto& name : options.only) {
    bool found = false;
    for (const auto& e : all_experiments())
      found = found || e.name == name;
    if (!found) {
      std::string names;
      for (const auto& e : all_experiments())
        names += (names.empty() ? "" : ", ") + e.name;
      return unexpected(ErrorCode::InvalidArgument,
                        "unknown experiment '" + name + "' (experiments: " + names + ")");
    }
  }
  for (const auto& e : all_experiments()) {
    bool take = options.only.empty();
    for (const auto& n : options.only)
      take = take || n == e.name;
    if (take) chosen.push_back(&e);
  }

  std::error_code ec;
  std::filesystem::create_directories(options.out, ec);
  if (ec) {
    return unexpected(ErrorCode::IoError,
                      options.out.string() + ": cannot create the folder: " + ec.message());
  }

  // run, in parallel: the experiments are independent
  Context ctx{config, options.quick, options.seed, options.engine};
  std::vector<Expected<Result>> results(
      chosen.size(), Expected<Result>(unexpected(ErrorCode::RunFailed, "not run")));
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= chosen.size()) return;
      const auto t0 = std::chrono::steady_clock::now();
      results[i] = chosen[i]->run(ctx);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(chosen[i]->name + (results[i] ? " done" : " FAILED") + " (" + fmt(s) +
                         " s)");
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(chosen.size())));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j)
    threads.emplace_back(worker);
  worker();
  for (auto& t : threads)
    t.join();

  ReproduceSummary summary;
  std::string failures;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (!results[i]) {
      failures += chosen[i]->name + ": " + results[i].error().message + "\n";
      continue;
    }
    summary.metrics.merge(chosen[i]->name, results[i]->metrics);
    for (const auto& [stem, table] : results[i]->series) {
      if (auto w = io::write_log(options.out / (stem + ".csv"), table); !w) {
        return unexpected(w.error());
      }
    }
  }
  if (!failures.empty())
    return unexpected(ErrorCode::RunFailed, "experiments failed:\n" + failures);
  // the last run's data and figures that this one does not write again go, before the plots
  std::vector<std::string> written{kManifest, "metrics.json", "report.md"};
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    for (const auto& [stem, table] : results[i]->series) {
      written.push_back(stem + ".csv");
      written.push_back(stem + ".png");
    }
  }
  for (const auto& old : read_manifest(options.out)) {
    if (std::find(written.begin(), written.end(), old) == written.end()) {
      std::filesystem::remove(options.out / old, ec);
    }
  }
  if (auto w = io::write_text(options.out / "metrics.json", summary.metrics.dump()); !w) {
    return unexpected(w.error());
  }

  // figures
  if (options.plots) {
    const std::filesystem::path script =
        options.plot_script.empty()
            ? std::filesystem::path(IAD_SOURCE_DIR) / "scripts/plot_figures.py"
            : options.plot_script;
    const std::string cmd = "/usr/bin/python3 " + shell_quote(script.string()) + " " +
                            shell_quote(options.out.string());
    if (std::system(cmd.c_str()) != 0) {
      return unexpected(ErrorCode::RunFailed, "the plotting script failed: " + cmd);
    }
    for (const auto& entry : std::filesystem::directory_iterator(options.out)) {
      if (entry.path().extension() == ".png") summary.figures.push_back(entry.path().filename());
    }
    std::sort(summary.figures.begin(), summary.figures.end());
  }

  // the table: the paper's figure, this run's, their ratio, why they differ
  std::ostringstream table;
  table << "| experiment | quantity | paper | this run | ratio | why they differ |\n"
        << "| --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    for (const auto& c : results[i]->comparisons) {
      const double ours = number(results[i]->metrics, c.metric);
      const double ratio = ours / c.paper;
      const bool differs = !(std::fabs(ratio - 1.0) <= c.tolerance);
      table << "| " << chosen[i]->name << " | " << c.what << " [" << c.unit << "] | "
            << fmt(c.paper) << " | " << fmt(ours) << " | " << fmt(ratio) << " | "
            << (differs ? (c.why_differs.empty() ? "(no reason recorded)" : c.why_differs) : "")
            << " |\n";
    }
  }
  summary.table = table.str();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::ostringstream report;
  report << "# The paper beside this run\n\n"
         << "`iadctl reproduce" << (options.quick ? " --quick" : "")
         << (options.device != "sim" ? " --device " + options.device : std::string()) << "` on `"
         << config.source << "`, seed " << options.seed << ", " << chosen.size()
         << " experiments in " << fmt(summary.seconds)
         << " s. Every figure below is computed by this run; the paper's "
         << "are from Lecours & Gosselin (ISER 2012). The metric keys are documented in "
         << "docs/reproduce.md.\n\n"
         << summary.table << "\n";
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    report << "## " << chosen[i]->name << "\n\n" << chosen[i]->description << ".\n\n";
    for (const auto& n : results[i]->notes)
      report << "- " << n << "\n";
    for (const auto& [stem, t] : results[i]->series) {
      report << "- data: `" << stem << ".csv`";
      if (std::filesystem::exists(options.out / (stem + ".png"))) {
        report << ", figure: ![" << stem << "](" << stem << ".png)";
      }
      report << "\n";
    }
    report << "\n";
  }
  summary.report = report.str();
  if (auto w = io::write_text(options.out / "report.md", summary.report); !w) {
    return unexpected(w.error());
  }
  std::string manifest;
  for (const auto& n : written) {
    if (std::filesystem::exists(options.out / n)) manifest += n + "\n";
  }
  if (auto w = io::write_text(options.out / kManifest, manifest); !w) return unexpected(w.error());
  return summary;
}

}  // namespace iad::experiments
