#pragma once
// The end-to-end rig of the device tests: the two emulators as processes (`iadctl emulate netft`
// and `iadctl emulate drives`, under SCHED_FIFO where granted: they stand for hardware), the
// arguments of `iadctl run --device hw --realtime` against them (or against another sensor port:
// a proxy in between) with the shipped config, the logs' paths, and the in-process simulation of
// the same push for comparison. On a loaded machine the run's overruns may latch `overrun`: the
// tests then assert the stop (loaded_machine.hpp). Bounded waits only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "emulator_process.hpp"
#include "iad/io/csv_log.hpp"
#include "loaded_machine.hpp"
#include "test_config.hpp"

namespace {

inline std::string out_path(const std::string& name) {
  return std::string(IAD_BINARY_DIR) + "/hw_" + name + "_" + std::to_string(getpid()) + ".csv";
}

inline std::vector<std::string> drive_args(const std::string& config,
                                           std::vector<std::string> more) {
  std::vector<std::string> a{"--config", config, "--watchdog-periods", "25"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

/// The sensor emulator's --force-after (its default): the wrench starts this long after the
/// streaming, nobody at the handle before, so that the run's tare at enable
/// (controller.force.tare_samples, 0.5 s) ends first. A run's seconds are the push's plus this.
constexpr double kForceAfter = 1.0;

struct Rig {
  Emulator sensor;
  Emulator drives;
  Rig(std::vector<std::string> sensor_args,
      const std::string& drives_config = shipped_config_path(),
      std::vector<std::string> more_drive_args = {})
      : sensor("netft", std::move(sensor_args)),
        drives("drives", drive_args(drives_config, std::move(more_drive_args))) {}
  /// The run's arguments; the sensor at sensor_port (0: the sensor emulator's). With
  /// `--realtime`, as a run of a real device is meant to be (docs/realtime.md): on a loaded
  /// machine without it most periods overrun.
  std::vector<std::string> run_args(const std::string& out, double seconds,
                                    int sensor_port = 0) const {
    return {"run",
            "--config",
            shipped_config_path(),
            "--realtime",
            "--device",
            "hw",
            "--sensor",
            "netft://127.0.0.1:" + std::to_string(sensor_port > 0 ? sensor_port : sensor.port),
            "--drives",
            "cia402+udp://127.0.0.1:" + std::to_string(drives.port),
            "--seconds",
            std::to_string(seconds + kForceAfter),
            "--out",
            out};
  }
};

/// Waits (bounded) until the run has brought the drives up: node `node` in Operation enabled,
/// as the drive emulator prints it.
inline bool await_enabled(Rig& rig, int node = 4) {
  return rig.drives.process.wait_for("node " + std::to_string(node) + " operation-enabled", 15.0);
}

/// A finished run: its exit code and output, its log, its timing report and where its overruns
/// latched `overrun` (loaded_machine.hpp).
struct RunOutcome {
  int exit_code{-1};
  std::string output;
  std::optional<iad::io::LogTable> log;
  std::string log_error;
  iad::test::LoopReport report;
  iad::test::OverrunStop stop;
  /// The rows before the overrun latched: all of them when it did not.
  std::size_t rows_before_overrun() const {
    // the stall is the overrun's row and the one before (loaded_machine.hpp)
    return !log ? 0 : stop.latched ? (stop.row > 0 ? stop.row - 1 : 0) : log->rows();
  }
};

/// Waits for the run to end (bounded) and reads what it left.
inline RunOutcome finish(Process& run, const std::string& out, double limit = 30.0) {
  RunOutcome r;
  r.exit_code = run.wait_exit(limit);
  r.output = run.output();
  r.report = iad::test::loop_report(r.output);
  auto log = iad::io::read_log(out);
  if (!log) {
    r.log_error = log.error().message;
    return r;
  }
  r.log.emplace(std::move(*log));
  r.stop = iad::test::overrun_stop(*r.log);
  return r;
}

/// z where the run put it: at 0.26 m (within 10 mm) until a fault latched, then within 10 mm of
/// where its stop began (z's stop is SS1: the drive disabled, its holding brake takes the load).
inline void expect_z_held(const iad::io::LogTable& log, const std::string& what = "") {
  const auto& z = log.column("z_position");
  const auto& latched = log.column("faults_latched");
  std::size_t stop = 0;
  while (stop < latched.size() && latched[stop] == 0.0)
    ++stop;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double held = k < stop ? 0.26 : z[stop];
    ASSERT_NEAR(z[k], held, 0.01) << what << (k < stop ? " z holds" : " z held by its stop")
                                  << ", row " << k << (k < stop ? "" : " (the stop's: ")
                                  << (k < stop ? "" : std::to_string(stop) + ")");
  }
}

/// The largest |v| over samples [begin, end) of a log column (a measured velocity).
inline double peak(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  double m = 0.0;
  for (std::size_t k = begin; k < end && k < v.size(); ++k)
    m = std::max(m, std::fabs(v[k]));
  return m;
}
/// Over the run's first half (the push starts kForceAfter in), and over its last 100 periods.
inline double early_peak(const std::vector<double>& v) {
  return peak(v, 0, v.size() / 2);
}
inline double final_peak(const std::vector<double>& v) {
  return peak(v, v.size() < 100 ? 0 : v.size() - 100, v.size());
}

/// The x travel of `iadctl simulate --scenario replay` of x_force (one sample a 2 ms period,
/// the other axes 0); NaN when the simulation failed.
inline double simulated_travel(const std::vector<double>& x_force, const std::string& name) {
  const std::string force_log = out_path(name + "_force");
  {
    std::ofstream fl(force_log);
    fl << "time,x_force,y_force,z_force,theta_force\n";
    for (std::size_t k = 0; k < x_force.size(); ++k)
      fl << static_cast<double>(k) * 0.002 << "," << x_force[k] << ",0,0,0\n";
  }
  const std::string sim = out_path(name);
  Process s({"simulate", "--config", shipped_config_path(), "--scenario", "replay", "--force-log",
             force_log, "--seconds", std::to_string(static_cast<double>(x_force.size()) * 0.002),
             "--quiet", "--out", sim});
  if (s.wait_exit(30.0) != 0) return std::numeric_limits<double>::quiet_NaN();
  const auto sl = iad::io::read_log(sim);
  if (!sl || sl->rows() == 0) return std::numeric_limits<double>::quiet_NaN();
  return sl->column("x_position").back() - sl->column("x_position").front();
}

}  // namespace
