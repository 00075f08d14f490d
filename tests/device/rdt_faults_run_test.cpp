// `iadctl run --device hw` with the sensor behind the fault proxy (rdt_proxy.hpp): through drops,
// corruptions, duplicates and swaps the run keeps every period, logs only forces the sensor
// sent, and moves as without them; a link that stalls ends in force-silent and a device at
// rest. Three processes and the proxy's thread: in the optimised build only, like
// hardware_run_test.cpp. With the shipped config: where a loaded machine's overruns latch
// `overrun`, a test asserts the link's counts and the stop instead of the motion
// (loaded_machine.hpp). Bounded waits only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <set>

#include "hardware_rig.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/io/csv_log.hpp"
#include "rdt_proxy.hpp"

namespace {

using iad::test::RdtProxy;
using iad::test::Tally;
using iad::test::tally;

/// The numbers of the run's "sensor link:" line.
struct SensorLine {
  unsigned long long records{0}, lost{0}, stale{0}, malformed{0}, bad_status{0}, implausible{0};
  bool found{false};
};

SensorLine sensor_line(const std::string& out) {
  SensorLine s;
  const auto at = out.find("sensor link: ");
  if (at == std::string::npos) return s;
  s.found =
      std::sscanf(out.c_str() + at,
                  "sensor link: %llu records, %llu lost, %llu stale, %llu malformed, %llu "
                  "bad status, %llu implausible",
                  &s.records, &s.lost, &s.stale, &s.malformed, &s.bad_status, &s.implausible) == 6;
  return s;
}

// the whole loop with the sensor behind the proxy: 5 % dropped, 5 % corrupted in a high bit, 2 %
// duplicated, 2 % reordered. The push is 40 N on x with a 0.5 N, 5 Hz wave (a constant reading
// would be force-stuck); the run ends normally, its log has every period, every logged force is
// one the emulator sent (y, z, theta exactly 0), and the device moves as the in-process
// simulation of the same push does
TEST(RdtFaults, ARunThroughAFaultyLinkLogsOnlyTheSensorsForcesAndMoves) {
  const std::string wave = out_path("wave");
  {
    std::ofstream f(wave);
    f << "time,x_force,y_force,z_force,theta_force\n";
    for (int k = 0; k < 5000; ++k) {  // 10 s, 2 ms apart
      // nobody at the handle for kForceAfter (the run's tare), then the push
      const double x = (k * 0.002 < kForceAfter ? 0.0 : 40.0) +
                       0.5 * std::sin(2.0 * std::numbers::pi * 5.0 * k * 0.002);
      f << k * 0.002 << "," << x << ",0,0,0\n";
    }
  }
  Rig rig({"--noise", "0", "--force-log", wave, "--counts-per-force", "1000000"});
  ASSERT_GT(rig.sensor.port, 0) << rig.sensor.process.output();
  ASSERT_GT(rig.drives.port, 0);
  RdtProxy proxy(rig.sensor.port, 21);
  ASSERT_GT(proxy.port(), 0);
  const std::string out = out_path("faulty_link");
  Process p(rig.run_args(out, 3.0, proxy.port()));
  // the faults once the run has its first records (its first sample has no previous one)
  const auto t0 = Clock::now();
  while (proxy.records() < 100 && seconds_since(t0) < 15.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  proxy.set_faults(
      {.drop = 0.05, .corrupt = 0.05, .duplicate = 0.02, .reorder = 0.02, .corrupt_low_bit = 25});
  const RunOutcome run = finish(p, out);
  ASSERT_TRUE(run.log) << run.log_error << "\n" << run.output;
  const auto& log = *run.log;
  if (run.stop.latched) {
    EXPECT_EQ(run.exit_code, 1) << run.output;
    iad::test::expect_overrun_stop(log, run.stop, run.report);
  } else {
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("safety: normal"), std::string::npos) << run.output;
    iad::test::expect_complete_log(log, run.report);
  }
  const Tally t = tally(proxy.events());
  const SensorLine s = sensor_line(run.output);
  ASSERT_TRUE(s.found) << run.output;
  std::printf(
      "run through the proxy: proxy %llu records, %llu dropped, %llu corrupted (%llu in "
      "rdt_sequence), %llu duplicated, %llu reordered; run: %llu records, %llu lost, "
      "%llu stale, %llu bad status, %llu implausible\n",
      (unsigned long long)t.records, (unsigned long long)t.dropped, (unsigned long long)t.corrupted,
      (unsigned long long)t.words(0, 0), (unsigned long long)t.duplicated,
      (unsigned long long)t.reordered, s.records, s.lost, s.stale, s.bad_status, s.implausible);
  EXPECT_GT(s.lost, 0u);
  EXPECT_GT(s.stale, 0u);
  EXPECT_GT(s.bad_status, 0u);
  EXPECT_GT(s.implausible, 0u);
  EXPECT_EQ(s.malformed, 0u);
  // lost: the drops and the sequence corruptions (the run stops reading before the proxy stops
  // sending: a few at the end are the proxy's only)
  const double expected_lost = static_cast<double>(t.dropped + t.words(0, 0));
  EXPECT_NEAR(static_cast<double>(s.lost), expected_lost, 0.05 * expected_lost + 5.0);
  const auto& status = log.column("status");
  for (std::size_t k = 0; k < run.rows_before_overrun(); ++k)
    ASSERT_GE(status[k], 0.0) << "no period without a valid input";
  std::set<std::int32_t> sent;  // every Fx the emulator sent, in counts
  for (const auto& e : proxy.events())
    sent.insert(e.counts[0]);
  std::size_t foreign = 0;
  for (double x : log.column("x_force")) {
    const double counts = std::round(x * 1e6);
    if (counts / 1e6 != x || !sent.count(static_cast<std::int32_t>(counts))) ++foreign;
  }
  EXPECT_EQ(foreign, 0u) << "logged x forces the emulator never sent";
  for (const char* axis : {"y_force", "z_force", "theta_force"})
    for (double v : log.column(axis))
      ASSERT_EQ(v, 0.0) << axis;
  if (run.stop.latched) return;  // stopped: no travel to compare
  const auto& x = log.column("x_position");
  const double travel = x.back() - x.front();
  // the push as the run read it
  const double sim_travel = simulated_travel(log.column("x_force"), "faulty_link_sim");
  ASSERT_TRUE(std::isfinite(sim_travel)) << "the simulation failed";
  std::printf(
      "travel in 3 s through the faulty link: %.3f m, in-process simulation %.3f m; %zu "
      "rows logged\n",
      travel, sim_travel, log.rows());
  EXPECT_NEAR(travel, sim_travel, 0.05 * sim_travel);
}

// the link stalls 1 s into the run (its latency steps to 40 ms): the newest force ages past
// input.force_age_max, the safety functions stop the device (force-silent, SS2) on the drives'
// measured state; the run ends with that fault and a complete log, x at rest
TEST(RdtFaults, AStalledLinkEndsInForceSilentAndADeviceAtRest) {
  Rig rig({"--force", "40,0,0,0,0,0"});
  ASSERT_GT(rig.sensor.port, 0) << rig.sensor.process.output();
  ASSERT_GT(rig.drives.port, 0);
  RdtProxy proxy(rig.sensor.port, 22);
  ASSERT_GT(proxy.port(), 0);
  const std::string out = out_path("stalled_link");
  Process p(rig.run_args(out, 3.0, proxy.port()));
  ASSERT_TRUE(await_enabled(rig)) << rig.drives.process.output();
  // the tare, then 1 s of the push
  std::this_thread::sleep_for(std::chrono::duration<double>(kForceAfter + 1.0));
  proxy.set_faults({.delay = 0.04});
  const RunOutcome run = finish(p, out);
  EXPECT_EQ(run.exit_code, 1) << run.output;  // a fault latched
  if (const auto at = run.output.find("sensor link"); at != std::string::npos)
    std::printf("%s", run.output.substr(at).c_str());
  ASSERT_TRUE(run.log) << run.log_error;
  const auto& log = *run.log;
  const auto latched = static_cast<std::uint32_t>(log.column("faults_latched").back());
  const auto silent = iad::test::bit(iad::Fault::ForceSilent);
  EXPECT_TRUE(latched & silent) << run.output;
  const auto& v = log.column("x_velocity");
  EXPECT_LT(final_peak(v), 0.01) << "at rest at the end, measured by the drives";
  if (run.stop.latched) return iad::test::expect_overrun_stop(log, run.stop, run.report, silent);
  EXPECT_EQ(latched, silent) << iad::test::fault_names(latched);  // not force-invalid
  iad::test::expect_complete_log(log, run.report);
  EXPECT_GT(early_peak(v), 0.1) << "it moved before the stall";
}

}  // namespace
