// `iadctl run --device hw` against the two emulators, all three separate processes talking over
// loopback UDP: the device moves the way the in-process simulation does, the logged force is
// what the sensor sent, and a killed sensor or a killed controller ends in a device at rest,
// measured by the drive emulator, with the log complete. Bounded waits only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "hardware_rig.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/io/csv_log.hpp"

namespace {

// 40 N on x for 3 s: as the in-process simulation of the same push, within 5 % of the travel
// (the drive emulator's plant does not feel the push, the simulated one does: the computed
// torque makes up the difference, and both track the same admittance); the logged force is the
// sensor's counts / counts per force
TEST(HardwareRun, MovesLikeTheSimulationAndLogsTheSensorsForce) {
  Rig rig({"--force", "40,0,0,0,0,0", "--counts-per-force", "1000000"});
  ASSERT_GT(rig.sensor.port, 0);
  ASSERT_GT(rig.drives.port, 0);
  const std::string out = out_path("move");
  Process run(rig.run_args(out, 3.0));
  ASSERT_EQ(run.wait_exit(20.0), 0) << run.output();
  EXPECT_NE(run.output().find("safety: normal"), std::string::npos) << run.output();
  const auto log = iad::io::read_log(out);
  ASSERT_TRUE(log) << log.error().message;
  const auto& x = log->column("x_position");
  const auto& f = log->column("x_force");
  ASSERT_GT(log->rows(), 1000u);
  for (double st : log->column("status"))
    ASSERT_GE(st, 0.0) << "no period without a valid input (a stale sample is no invalid one)";
  const double travel = x.back() - x.front();
  double sum = 0.0, worst_quantum = 0.0;
  for (double v : f) {
    sum += v;
    worst_quantum = std::max(worst_quantum, std::fabs(v * 1e6 - std::round(v * 1e6)));
  }
  EXPECT_NEAR(sum / static_cast<double>(f.size()), 40.0, 0.05);  // σ 0.3 N over 1500 samples
  EXPECT_LT(worst_quantum, 1e-3) << "every logged force is counts / 1e6";
  for (double v : log->column("z_position"))
    ASSERT_NEAR(v, 0.26, 0.01) << "z holds";
  // the in-process simulation of the same push
  const double sim_travel = simulated_travel(std::vector<double>(1500, 40.0), "sim");
  ASSERT_TRUE(std::isfinite(sim_travel)) << "the simulation failed";
  std::printf("travel in 3 s: hw %.3f m, in-process simulation %.3f m\n", travel, sim_travel);
  EXPECT_GT(travel, 1.0);
  EXPECT_NEAR(travel, sim_travel, 0.05 * sim_travel) << "hw " << travel << " sim " << sim_travel;
}

// the sensor dies 1 s into the run: its newest sample ages past input.force_age_max, so the
// safety functions stop the device (force-silent: SS2) on the drives' measured state; the run ends
// with the fault, and its log is complete
TEST(HardwareRun, AKilledSensorEndsInADeviceAtRestAndACompleteLog) {
  Rig rig({"--force", "40,0,0,0,0,0"});
  ASSERT_GT(rig.sensor.port, 0);
  const std::string out = out_path("sensor_killed");
  Process run(rig.run_args(out, 3.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(1300));  // bring-up, then 1 s
  rig.sensor.kill_now();
  EXPECT_EQ(run.wait_exit(20.0), 1) << run.output();  // a fault latched
  const auto log = iad::io::read_log(out);
  ASSERT_TRUE(log) << log.error().message;
  // force-silent among the latched faults, its own fault: not force-invalid (the sensor said
  // nothing wrong, it said nothing); on a loaded machine an overrun may latch too
  const auto latched = static_cast<std::uint32_t>(log->column("faults_latched").back());
  EXPECT_TRUE(latched & (1u << static_cast<int>(iad::Fault::ForceSilent))) << run.output();
  EXPECT_FALSE(latched & (1u << static_cast<int>(iad::Fault::ForceInvalid))) << run.output();
  EXPECT_GE(log->rows(), 1400u);  // every period of the 3 s
  const auto& v = log->column("x_velocity");
  EXPECT_GT(early_peak(v), 0.1) << "it moved before the sensor died";
  EXPECT_LT(final_peak(v), 0.01) << "at rest at the end, measured by the drives";
}

// the controller dies mid-run: the drives' watchdog (abort connection: quick stop, option code
// 2) stops them within its timeout and removes torque, as the drive emulator reports
TEST(HardwareRun, AKilledControllerIsQuickStoppedByTheDrivesWatchdog) {
  Rig rig({"--force", "40,0,0,0,0,0"}, rig_config(), {"--quick-stop-option", "2"});
  ASSERT_GT(rig.drives.port, 0);
  const std::string out = out_path("controller_killed");
  Process run(rig.run_args(out, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_NE(rig.drives.process.output().find("operation-enabled"), std::string::npos)
      << rig.drives.process.output();
  run.kill_now();
  ASSERT_TRUE(rig.drives.process.wait_for("node 1 quick-stop-active", 1.0))
      << rig.drives.process.output();
  // then Switch on disabled (the drives print it at power-up too: look after the quick stop)
  const auto t_kill = Clock::now();
  std::size_t qs = std::string::npos, sod = std::string::npos;
  while (seconds_since(t_kill) < 3.0) {
    const std::string& o = rig.drives.process.output();
    qs = o.find("node 1 quick-stop-active");
    sod = qs == std::string::npos ? qs : o.find("node 1 switch-on-disabled", qs);
    if (sod != std::string::npos && o.find('\n', sod) != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const std::string& o = rig.drives.process.output();
  ASSERT_NE(qs, std::string::npos) << o;
  ASSERT_NE(sod, std::string::npos) << o;
  EXPECT_NE(o.find("(abort connection)"), std::string::npos) << o;
  // the quick stop came after the run had gone on for a while (the watchdog: 25 periods)
  const auto line = o.rfind("t ", qs);
  ASSERT_NE(line, std::string::npos) << o;
  EXPECT_GT(std::atof(o.c_str() + line + 2), 0.5);
  // and x was at rest when it left the quick stop
  const auto v_at = o.find(" v ", sod);
  ASSERT_NE(v_at, std::string::npos) << o;
  EXPECT_LT(std::fabs(std::atof(o.c_str() + v_at + 3)), 0.002) << o.substr(sod, 60);
}

// x's drive faults 1 s after it is enabled, while the operator pushes: its fault reaction
// brings x to rest, the controller latches drive-fault and stops and holds the other axes on
// their measured state; the drive stays in Fault (nobody asked for a reset), and the log has
// every period
TEST(HardwareRun, ADriveThatFaultsStopsTheDeviceAndStaysInFault) {
  Rig rig({"--force", "40,0,0,0,0,0"}, rig_config(), {"--fault-after", "1.0"});
  ASSERT_GT(rig.drives.port, 0);
  const std::string out = out_path("drive_fault");
  Process run(rig.run_args(out, 3.0));
  EXPECT_EQ(run.wait_exit(20.0), 1) << run.output();  // a fault latched
  SCOPED_TRACE(run.output());
  EXPECT_NE(run.output().find("first fault drive-fault"), std::string::npos);
  const auto log = iad::io::read_log(out);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_GE(log->rows(), 1400u) << "every period of the 3 s";
  const auto latched = static_cast<std::uint32_t>(log->column("faults_latched").back());
  EXPECT_TRUE(latched & (1u << static_cast<int>(iad::Fault::DriveFault))) << run.output();
  const auto& v = log->column("x_velocity");
  EXPECT_GT(early_peak(v), 0.1) << "it moved before the drive faulted";
  for (const char* axis : {"x", "y", "theta"}) {
    EXPECT_LT(final_peak(log->column(std::string(axis) + "_velocity")), 0.01)
        << axis << " at rest at the end, measured by the drives";
  }
  for (double z : log->column("z_position"))
    ASSERT_NEAR(z, 0.26, 0.01) << "z held";
  // the drive's own view: the fault reaction, then Fault, and nothing after (no reset)
  ASSERT_TRUE(rig.drives.process.wait_for("node 1 fault v", 1.0)) << rig.drives.process.output();
  const std::string& o = rig.drives.process.output();
  const auto reaction = o.find("node 1 fault-reaction-active");
  const auto fault = o.find("node 1 fault v");
  ASSERT_NE(reaction, std::string::npos) << o;
  ASSERT_NE(fault, std::string::npos) << o;
  EXPECT_LT(reaction, fault);
  EXPECT_EQ(o.find("node 1 ", fault + 10), std::string::npos)
      << "x's drive left Fault by itself: " << o.substr(fault);
}

// the CSV fallback (hardware.drive_mode: csv): the drives' velocity loop follows v_d, the
// current is their torque offset; the device moves as with CST (within 10 % in 2 s; CSV
// sends no target torque, so a master that sent CST's fields would not move it at all)
TEST(HardwareRun, TheCsvFallbackMovesTheDeviceAsCstDoes) {
  const auto travel = [&](const std::string& mode) {
    Rig rig({"--force", "40,0,0,0,0,0"});  // each mode from the same start: fresh emulators
    EXPECT_GT(rig.drives.port, 0);
    const std::string cfg = out_path("csv_" + mode) + ".yaml";
    std::ofstream(cfg) << with_line(iad::test::read_file(rig_config()), "drive_mode", mode);
    const std::string out = out_path("mode_" + mode);
    std::vector<std::string> args = rig.run_args(out, 2.0);
    args[2] = cfg;  // --config
    Process run(args);
    EXPECT_EQ(run.wait_exit(20.0), 0) << run.output();
    EXPECT_NE(run.output().find("safety: normal"), std::string::npos) << run.output();
    const auto log = iad::io::read_log(out);
    EXPECT_TRUE(log) << log.error().message;
    if (!log) return 0.0;
    for (double z : log->column("z_position"))
      EXPECT_NEAR(z, 0.26, 0.01) << mode << ": z holds";
    return log->column("x_position").back() - log->column("x_position").front();
  };
  const double cst = travel("cst");
  const double csv = travel("csv");
  std::printf("travel in 2 s: cst %.3f m, csv %.3f m\n", cst, csv);
  EXPECT_GT(cst, 0.5);
  EXPECT_NEAR(csv, cst, 0.1 * cst);
}

// the config's hardware section names the links (no flags), the drive emulator and the run both
// take its node ids (11 to 14) and encoder scale from it, and a flag overrides an address
TEST(HardwareRun, TheHardwareSectionNamesTheLinksAndAFlagOverridesIt) {
  const std::string base = iad::test::read_file(rig_config());
  std::string text = with_line(base, "nodes", "[11, 12, 13, 14]");
  text = with_line(text, "counts_per_unit", "[200000, 200000, 100000, 100000]");
  const std::string cfg = out_path("hw_config") + ".yaml";
  std::ofstream(cfg) << text;
  Rig rig({"--force", "40,0,0,0,0,0"}, cfg);
  ASSERT_GT(rig.sensor.port, 0);
  ASSERT_GT(rig.drives.port, 0);
  const std::string sensor = "\"netft://127.0.0.1:" + std::to_string(rig.sensor.port) + "\"";
  const std::string drives = "\"cia402+udp://127.0.0.1:" + std::to_string(rig.drives.port) + "\"";
  {
    std::ofstream(cfg) << with_line(with_line(text, "sensor", sensor), "drives", drives);
    const std::string out = out_path("from_section");
    Process run({"run", "--config", cfg, "--device", "hw", "--seconds", "1", "--out", out});
    ASSERT_EQ(run.wait_exit(20.0), 0) << run.output();
    const auto log = iad::io::read_log(out);
    ASSERT_TRUE(log) << log.error().message;
    const auto& x = log->column("x_position");
    EXPECT_GT(x.back() - x.front(), 0.2) << "it moved: the nodes and scale agree on both sides";
    for (double v : log->column("z_position"))
      ASSERT_NEAR(v, 0.26, 0.01) << "z's encoder at 1e5 counts/m on both sides";
  }
  {
    // a wrong drives address in the file, the right one on the command line
    std::ofstream(cfg) << with_line(with_line(text, "sensor", sensor), "drives",
                                    "\"cia402+udp://127.0.0.1:9\"");
    const std::string out = out_path("flag_over_section");
    Process run({"run", "--config", cfg, "--device", "hw", "--drives",
                 "cia402+udp://127.0.0.1:" + std::to_string(rig.drives.port), "--seconds", "1",
                 "--out", out});
    EXPECT_EQ(run.wait_exit(20.0), 0) << run.output();
  }
  {
    // no section, no flags: said, exit 2
    std::ofstream(cfg) << base.substr(0, base.find("\nhardware:"));
    Process run({"run", "--config", cfg, "--device", "hw", "--seconds", "1", "--out",
                 out_path("no_links")});
    EXPECT_EQ(run.wait_exit(20.0), 2) << run.output();
    EXPECT_NE(run.output().find("needs --sensor and --drives, or a 'hardware' section"),
              std::string::npos)
        << run.output();
  }
}

}  // namespace
