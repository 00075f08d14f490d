#pragma once
// The end-to-end rig of the device tests: the two emulators as processes (`iadctl emulate netft`
// and `iadctl emulate drives`), the arguments of `iadctl run --device hw` against them (or
// against another sensor port: a proxy in between), the logs' paths, and the in-process
// simulation of the same push for comparison. Bounded waits only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "emulator_process.hpp"
#include "iad/io/csv_log.hpp"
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

struct Rig {
  Emulator sensor;
  Emulator drives;
  Rig(std::vector<std::string> sensor_args, const std::string& drives_config = rig_config(),
      std::vector<std::string> more_drive_args = {})
      : sensor("netft", std::move(sensor_args)),
        drives("drives", drive_args(drives_config, std::move(more_drive_args))) {}
  /// The run's arguments; the sensor at sensor_port (0: the sensor emulator's).
  std::vector<std::string> run_args(const std::string& out, double seconds,
                                    int sensor_port = 0) const {
    return {"run",
            "--config",
            rig_config(),
            "--device",
            "hw",
            "--sensor",
            "netft://127.0.0.1:" + std::to_string(sensor_port > 0 ? sensor_port : sensor.port),
            "--drives",
            "cia402+udp://127.0.0.1:" + std::to_string(drives.port),
            "--seconds",
            std::to_string(seconds),
            "--out",
            out};
  }
};

/// The largest |v| over samples [begin, end) of a log column (a measured velocity).
inline double peak(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  double m = 0.0;
  for (std::size_t k = begin; k < end && k < v.size(); ++k)
    m = std::max(m, std::fabs(v[k]));
  return m;
}
/// Over the run's first third, and over its last 100 periods.
inline double early_peak(const std::vector<double>& v) {
  return peak(v, 0, v.size() / 3);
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
  Process s({"simulate", "--config", rig_config(), "--scenario", "replay", "--force-log", force_log,
             "--seconds", std::to_string(static_cast<double>(x_force.size()) * 0.002), "--quiet",
             "--out", sim});
  if (s.wait_exit(30.0) != 0) return std::numeric_limits<double>::quiet_NaN();
  const auto sl = iad::io::read_log(sim);
  if (!sl || sl->rows() == 0) return std::numeric_limits<double>::quiet_NaN();
  return sl->column("x_position").back() - sl->column("x_position").front();
}

}  // namespace
