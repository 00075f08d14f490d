#include <gtest/gtest.h>

#include "cli.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/io/csv_log.hpp"

TEST(RunCli, DrivesTheSimulatedDeviceAndPrintsTimingStatistics) {
  const std::string out = cli::binary("run_cli.csv");
  const auto r =
      cli::run("run --config configs/iad4.yaml --device sim --seconds 0.3 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* s : {"jitter", "p99", "overruns", "step", "telemetry"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  }
  const auto t = iad::io::read_log(out, {{"time", "x_force", "x_command", "safety_mode",
                                          "faults_active", "faults_latched", "z_brake_command"}});
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_GT(t->rows(), 100u);  // 150 periods, less any missed on a loaded machine
  // z starts on its brake, released once its drive holds the weight (0.1 s here); after that a
  // loaded machine may latch an overrun stop (and then brake z): a brake needs a latched fault
  const auto& time = t->column("time");
  const auto& latched = t->column("faults_latched");
  const auto& brake = t->column("z_brake_command");
  ASSERT_EQ(brake[0], 1.0);
  for (std::size_t k = 0; k < t->rows(); ++k) {
    EXPECT_LT(latched[k], 1u << iad::kFaultCount);
    EXPECT_TRUE(brake[k] == 0.0 || brake[k] == 1.0);
    if (latched[k] == 0.0 && time[k] - time[0] > 0.12) {
      EXPECT_EQ(brake[k], 0.0) << "row " << k;
    }
  }
}

TEST(RunCli, RealtimeSaysWhetherItWasGranted) {
  const std::string out = cli::binary("run_cli_rt.csv");
  const auto r = cli::run("run --realtime --seconds 0.1 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("SCHED_FIFO"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mlockall"), std::string::npos) << r.output;
}

TEST(RunCli, BadArgumentsExitTwo) {
  EXPECT_EQ(cli::run("run --device robot --out /tmp/x.csv").exit_code, 2);
  EXPECT_EQ(cli::run("run").exit_code, 2);
  EXPECT_EQ(cli::run("run --config /nonexistent.yaml --out /tmp/x.csv").exit_code, 2);
}
