#include <gtest/gtest.h>

#include <fstream>

#include "cli.hpp"
#include "fixtures.hpp"
#include "iad/io/config.hpp"
#include "iad/io/csv_log.hpp"

namespace {
using iad::test::read_file;
}  // namespace

TEST(SimulateCli, ListNamesTheScenarios) {
  const auto r = cli::run("simulate --list");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"sine", "back-and-forth-x", "maze", "circles", "identify-x", "replay"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
  }
}

TEST(SimulateCli, WritesTheLogAndTheEffectiveConfig) {
  const std::string out = cli::binary("simulate_cli.csv");
  const auto r = cli::run(
      "simulate --config configs/iad4.yaml --scenario sine --controller pid "
      "--payload 50 --seconds 1 --seed 3 --out '" +
      out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = iad::io::read_log(out, {{}, 0.002});
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->rows(), 250u + 500u);  // the tare at enable (0.5 s, t < 0), then 1 s at 2 ms
  EXPECT_DOUBLE_EQ(t->column("time").front(), -0.5);
  EXPECT_DOUBLE_EQ(t->column("time")[250], 0.0);  // the operator's start
  for (const char* a : {"x", "y", "z", "theta"}) {
    for (const char* f :
         {"force", "position", "velocity", "velocity_desired", "acceleration_desired", "command"}) {
      EXPECT_TRUE(t->has(std::string(a) + "_" + f)) << a << "_" << f;
    }
  }
  const auto cfg = iad::io::load_config(cli::binary("simulate_cli.config.yaml"));
  ASSERT_TRUE(cfg) << cfg.error().message;
  EXPECT_EQ(cfg->controller.type, iad::ControllerType::Pid);
  EXPECT_EQ(cfg->simulation->device.plant.payload, 50.0);
}

TEST(SimulateCli, TheSameSeedGivesTheSameLog) {
  const std::string a = cli::binary("simulate_seed_a.csv"), b = cli::binary("simulate_seed_b.csv");
  ASSERT_EQ(cli::run("simulate --seconds 0.5 --seed 9 --out '" + a + "'").exit_code, 0);
  ASSERT_EQ(cli::run("simulate --seconds 0.5 --seed 9 --out '" + b + "'").exit_code, 0);
  EXPECT_EQ(read_file(a), read_file(b));
}

TEST(SimulateCli, BadArgumentsExitTwo) {
  const std::string out = cli::binary("simulate_bad.csv");
  EXPECT_EQ(cli::run("simulate --scenario nope --out '" + out + "'").exit_code, 2);
  EXPECT_EQ(cli::run("simulate --controller fuzzy --out '" + out + "'").exit_code, 2);
  EXPECT_EQ(cli::run("simulate --payload 500 --out '" + out + "'").exit_code, 2);
  EXPECT_EQ(cli::run("simulate --scenario replay --out '" + out + "'").exit_code, 2);
  EXPECT_EQ(cli::run("simulate").exit_code, 2);
}

TEST(SimulateCli, ReplaysAForceLog) {
  const std::string in = cli::binary("simulate_force_log.csv");
  {
    std::ofstream f(in);
    f << "time,x_force\n";
    for (int k = 0; k < 250; ++k)
      f << 0.002 * k << "," << (k < 100 ? 30 : 0) << "\n";
  }
  const std::string out = cli::binary("simulate_replay.csv");
  const auto r =
      cli::run("simulate --scenario replay --force-log '" + in + "' --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = iad::io::read_log(out);
  ASSERT_TRUE(t);
  EXPECT_GT(t->rows(), 200u);
}

// a simulate log as the force log of another run: its tare (t < 0) is not replayed, the new run
// takes its own, and the push keeps its time: the new run's operator force at t is the first
// run's reading at t
TEST(SimulateCli, ASimulateLogReplaysWithItsPushAtItsTime) {
  const std::string first = cli::binary("simulate_first.csv");
  const std::string again = cli::binary("simulate_again.csv");
  ASSERT_EQ(
      cli::run("simulate --scenario sine --seconds 1 --quiet --out '" + first + "'").exit_code, 0);
  ASSERT_EQ(cli::run("simulate --scenario replay --force-log '" + first + "' --quiet --out '" +
                     again + "'")
                .exit_code,
            0);
  const auto a = iad::io::read_log(first), b = iad::io::read_log(again);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->rows(), b->rows());
  const auto& ta = a->column("time");
  const auto& tb = b->column("time");
  for (std::size_t k = 0; k < a->rows(); ++k) {
    ASSERT_EQ(ta[k], tb[k]) << k;
    const double expected = ta[k] < 0.0 ? 0.0 : a->column("x_force")[k];
    ASSERT_EQ(b->column("x_operator_force")[k], expected) << "t " << ta[k];
  }
}

TEST(SimulateCli, ListNamesTheFaultKindsWithTheirForms) {
  const auto r = cli::run("simulate --list");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"KIND@S[:D][/AXIS][=VALUE]", "encoder-glitch@S[:D][/AXIS][=VALUE]",
                        "stuck-force@S[:D][/AXIS]", "payload-add@S[=VALUE]", "release@S[:D]",
                        "time-jump@S[:D][=VALUE]", "time-reverse@S[:D]"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
  }
}

TEST(SimulateCli, AcceptsAFaultWithAxisAndValue) {
  const std::string out = cli::binary("simulate_fault.csv");
  const auto r =
      cli::run("simulate --seconds 1.5 --fault encoder-glitch@1/y=0.05 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = iad::io::read_log(out, {{}, 0.002});
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->rows(), 250u + 750u);  // the tare, then 1.5 s
}

TEST(SimulateCli, BadFaultSpecsExitTwoAndNameTheSpec) {
  const std::string out = cli::binary("simulate_bad_fault.csv");
  for (const char* spec : {"spike@1/w", "dropout@1=3", "encoder-glitch@1:-1", "spike@1=nan"}) {
    const auto r =
        cli::run("simulate --seconds 1 --fault '" + std::string(spec) + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << spec << ": " << r.output;
    EXPECT_NE(r.output.find("--fault '" + std::string(spec) + "'"), std::string::npos) << r.output;
  }
}

// simulate and replay say what the safety functions did: each fault, when and on which axis,
// and how the run ended (replay: what they would have done on the logged encoders)
TEST(SimulateCli, PrintsTheSafetyOutcomeAndReplayToo) {
  const std::string out = cli::binary("sim_cli_safety.csv");
  auto r = cli::run(
      "simulate --config configs/iad4.yaml --scenario back-and-forth-x --seconds 5 "
      "--fault encoder-glitch@2/y=0.05 --out '" +
      out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // the offset is taken as a new track on its third sample, 50 mm from the prediction
  EXPECT_NE(r.output.find("2.004 s  encoder-jump      on y, latched"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("at the end: holding"), std::string::npos) << r.output;
  const std::string replayed = cli::binary("sim_cli_safety_replay.csv");
  r = cli::run("replay '" + out + "' --config configs/iad4.yaml --out '" + replayed + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("encoder-jump      on y, latched"), std::string::npos) << r.output;
  r = cli::run("simulate --config configs/iad4.yaml --scenario sine --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("safety: no fault"), std::string::npos) << r.output;
}

// check-config says what holds only for lighter payloads, and what the stops plan with
TEST(SimulateCli, CheckConfigNotesALimitMetOnlyForLighterPayloads) {
  const auto r = cli::run("check-config configs/iad4.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("note: controller.acceleration.decel[0]: holds only for payloads "
                          "lighter than model.payload_max 113 kg"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("stop decel.       [2.567741935, 3, 3, 3.883495146]"), std::string::npos)
      << r.output;
}
