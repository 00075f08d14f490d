#pragma once
// What a loaded machine does to a run of the real-time loop in a process of its own (`iadctl run`,
// `iadctl serve`) with the config the product ships (configs/iad4.yaml): the loop's timing report
// (format_report, docs/realtime.md) counts its overruns, and more than overruns_per_second_max
// periods missed in a second latch the `overrun` fault, whose stop (SS2) brings the device to
// rest. A test of such a run asserts its feature when the overruns latched nothing. When they
// latched `overrun` it asserts what the product guarantees then, instead of motion a stopped
// device cannot make: no fault but the stall's and those the test expects, none of them before the
// overrun but the expected ones, the device under the stop and at rest once it had the time, the
// log complete; and it prints the overruns, so that a run that proved less says so.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "iad/core/safety_monitor.hpp"
#include "iad/io/csv_log.hpp"

namespace iad::test {

/// The numbers of a run's timing report (-1: not printed).
struct LoopReport {
  long long periods_run{-1}, periods_requested{-1}, overruns{-1}, periods_missed{-1};
  long long telemetry_records{-1}, telemetry_dropped{-1};
  bool fifo_granted{false};  ///< "SCHED_FIFO N granted"
  bool found() const { return periods_run >= 0 && overruns >= 0 && telemetry_records >= 0; }
};

inline LoopReport loop_report(const std::string& output) {
  LoopReport r;
  if (const auto at = output.find("rt loop: "); at != std::string::npos)
    std::sscanf(output.c_str() + at, "rt loop: %lld of %lld", &r.periods_run, &r.periods_requested);
  if (const auto at = output.find("  overruns "); at != std::string::npos)
    std::sscanf(output.c_str() + at, "  overruns %lld (%lld", &r.overruns, &r.periods_missed);
  if (const auto at = output.find("  telemetry: "); at != std::string::npos) {
    std::sscanf(output.c_str() + at, "  telemetry: %lld records, %lld", &r.telemetry_records,
                &r.telemetry_dropped);
  }
  const auto fifo = output.find("SCHED_FIFO ");
  r.fifo_granted = fifo != std::string::npos &&
                   output.find(" granted", fifo) < output.find('\n', fifo) &&
                   output.find("NOT granted", fifo) > output.find('\n', fifo);
  return r;
}

constexpr std::uint32_t bit(Fault f) {
  return 1u << static_cast<unsigned>(f);
}
/// The faults a stall of the loop latches by itself: `overrun`, and `time-jump` where the
/// device's clock is the wall clock (a stalled process sees its next frame more than
/// missed_periods_max periods after the last).
inline constexpr std::uint32_t kStallFaults = bit(Fault::Overrun) | bit(Fault::TimeJump);
/// And those a stall of the whole machine latches with them, in the stall's period: the links'
/// newest samples too old (their senders were held up too), and a drive's fault where the stall
/// outlasted the drives' own communication watchdog (the emulator's: 25 periods; measured: a
/// 50-period stall under `yes > /dev/null` twice).
inline constexpr std::uint32_t kStallAgeFaults =
    bit(Fault::ForceSilent) | bit(Fault::PositionInvalid) | bit(Fault::DriveFault);

/// "overrun, time-jump": the names of the faults in `bits`.
inline std::string fault_names(std::uint32_t bits) {
  std::string s;
  for (int f = 0; f < kFaultCount; ++f) {
    if (!(bits & (1u << f))) continue;
    if (!s.empty()) s += ", ";
    s += to_string(static_cast<Fault>(f));
  }
  return s.empty() ? "none" : s;
}

/// Where a log's faults_latched first has `overrun`, and what had latched before. The stall is
/// that row and the one before: a stall seen at a frame's time (time-jump, the samples' ages)
/// latches in the period it ends, its overrun in the next one.
struct OverrunStop {
  bool latched{false};
  std::size_t row{0};       ///< the first row with `overrun` latched
  double time{0.0};         ///< since the first row [s]
  double left{0.0};         ///< from it to the last row [s]
  std::uint32_t before{0};  ///< the faults latched before the stall (two rows before it)
  std::uint32_t stall{0};   ///< those that latched in the stall's two rows
  std::uint32_t at_end{0};  ///< the faults latched in the last row
};

inline OverrunStop overrun_stop(const io::LogTable& log) {
  OverrunStop s;
  if (log.rows() == 0 || !log.has("faults_latched")) return s;
  const auto& latched = log.column("faults_latched");
  const auto& time = log.column("time");
  s.at_end = static_cast<std::uint32_t>(latched.back());
  for (std::size_t k = 0; k < latched.size(); ++k) {
    if (static_cast<std::uint32_t>(latched[k]) & bit(Fault::Overrun)) {
      s.latched = true;
      s.row = k;
      s.time = time[k] - time.front();
      s.left = time.back() - time[k];
      s.before = k > 1 ? static_cast<std::uint32_t>(latched[k - 2]) : 0u;
      s.stall = static_cast<std::uint32_t>(latched[k]) & ~s.before;
      break;
    }
  }
  return s;
}

/// The log has a row for every period the loop ran, none dropped, and every deadline was run or
/// missed.
inline void expect_complete_log(const io::LogTable& log, const LoopReport& r) {
  ASSERT_TRUE(r.found()) << "no timing report";
  EXPECT_EQ(static_cast<long long>(log.rows()), r.periods_run) << "a row per period run";
  EXPECT_EQ(r.telemetry_records, r.periods_run);
  EXPECT_EQ(r.telemetry_dropped, 0);
  EXPECT_EQ(r.periods_run + r.periods_missed, r.periods_requested);
}

/// A stop from full speed takes 0.7 s (docs/safety.md, `overrun`); a second is time enough.
inline constexpr double kStopTime = 1.0;

/// The assertions of a run whose overruns latched `overrun` (s.latched), beside `expected`, the
/// faults the test itself causes: nothing but those latched before the stall; in it nothing but
/// those, the stall's and the ages a stall of the machine causes; at the end nothing more but a
/// later stall's; after it no row in normal or hands-off (the stop holds), and every axis at rest
/// (|v| < 0.01 over the last 100 rows) when the stop had kStopTime; the log complete.
inline void expect_overrun_stop(const io::LogTable& log, const OverrunStop& s, const LoopReport& r,
                                std::uint32_t expected = 0) {
  ASSERT_TRUE(s.latched);
  std::printf(
      "loaded machine: %lld overruns (%lld periods missed) in %lld of %lld periods latched "
      "overrun at %.3f s (latched at the end: %s); asserting the stop, not the motion\n",
      r.overruns, r.periods_missed, r.periods_run, r.periods_requested, s.time,
      fault_names(s.at_end).c_str());
  EXPECT_GT(r.periods_missed, 0) << "overrun latched without a missed period";
  EXPECT_EQ(s.before & ~expected, 0u) << "latched before the overrun: " << fault_names(s.before);
  const std::uint32_t stall = kStallFaults | kStallAgeFaults;
  EXPECT_EQ(s.stall & ~(expected | stall), 0u)
      << "latched with the overrun: " << fault_names(s.stall & ~(expected | stall));
  const std::uint32_t allowed = expected | kStallFaults | s.stall;
  EXPECT_EQ(s.at_end & ~allowed, 0u)
      << "latched besides the stall's: " << fault_names(s.at_end & ~allowed);
  const auto& mode = log.column("safety_mode");
  for (std::size_t k = s.row; k < mode.size(); ++k) {
    ASSERT_GE(mode[k], static_cast<double>(SafetyMode::Holding)) << "row " << k << ": not stopped";
  }
  if (s.left >= kStopTime) {
    for (const char* axis : {"x", "y", "z", "theta"}) {
      const auto& v = log.column(std::string(axis) + "_velocity");
      double m = 0.0;
      for (std::size_t k = v.size() < 100 ? 0 : v.size() - 100; k < v.size(); ++k)
        m = std::max(m, std::fabs(v[k]));
      EXPECT_LT(m, 0.01) << axis << " at rest " << s.left << " s after the overrun";
    }
  }
  expect_complete_log(log, r);
}

}  // namespace iad::test
