// --device mujoco on simulate and run, through the real binary.
#include <gtest/gtest.h>

#include "../apps/cli.hpp"
#include "fixtures.hpp"
#include "iad/io/csv_log.hpp"

#include <cmath>

namespace {

// --device mujoco through the real binary: the same columns as the project's device
TEST(MujocoCli, SimulateAndRunOnMujocoWriteTheSameColumns) {
  const std::string a = cli::binary("mujoco_cli_sim.csv"), b = cli::binary("mujoco_cli_mj.csv"),
                    c = cli::binary("mujoco_cli_run.csv");
  auto r = cli::run("simulate --seconds 1 --quiet --out '" + a + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = cli::run("simulate --device mujoco --seconds 1 --quiet --out '" + b + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = cli::run("run --device mujoco --seconds 0.5 --out '" + c + "'");
  cli::expect_run_ok(r, c);  // 1 only where a loaded machine's overruns latched
  const auto ta = iad::io::read_log(a), tb = iad::io::read_log(b), tc = iad::io::read_log(c);
  ASSERT_TRUE(ta && tb && tc);
  EXPECT_EQ(ta->names(), tb->names());
  EXPECT_EQ(ta->rows(), tb->rows());
  EXPECT_NE(ta->column("x_drive_position"), tb->column("x_drive_position"));
  EXPECT_GT(tc->rows(), 100u);
  EXPECT_NE(cli::run("simulate --device bogus --out /dev/null").output.find("sim or mujoco"),
            std::string::npos);
}

// reproduce on MuJoCo: the identification of Table 1 recovers that plant's masses too
TEST(MujocoCli, ReproduceOnMujocoIdentifiesItsPlant) {
  const std::string out = cli::binary("mujoco_cli_reproduce");
  const auto r =
      cli::run("reproduce --device mujoco --quick --no-plots --only table1 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // metrics.json: "mass_error" of x and y, the identified mass against that plant's truth
  const std::string metrics = iad::test::read_file(out + "/metrics.json");
  std::size_t at = 0;
  int seen = 0;
  while ((at = metrics.find("\"mass_error\": ", at)) != std::string::npos) {
    at += 14;
    EXPECT_LT(std::fabs(std::stod(metrics.substr(at, 24))), 0.02) << metrics.substr(at, 24);
    ++seen;
  }
  EXPECT_GE(seen, 2);
  const std::string report = iad::test::read_file(out + "/report.md");
  EXPECT_NE(report.find("--device mujoco"), std::string::npos);
  EXPECT_EQ(cli::run("reproduce --device bogus --out '" + out + "'").exit_code, 2);
}

}  // namespace

namespace {

// The default report puts the paper, the project plant and MuJoCo side by side, each device
// with the model identified on it; a name twice, an unknown one or an unknown model: exit 2
TEST(MujocoCli, ReproduceByDefaultPutsBothPlantsSideBySide) {
  const std::string out = cli::binary("mujoco_cli_both");
  const auto r =
      cli::run("reproduce --quick --no-plots --only table1 --only fig7_8 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| paper | project plant | MuJoCo |"), std::string::npos) << r.output;
  const std::string metrics = iad::test::read_file(out + "/metrics.json");
  EXPECT_NE(metrics.find("\"devices\": {\n    \"mujoco\": {"), std::string::npos);
  for (const char* bad : {"--device sim,sim", "--device sim,bogus", "--model plant"}) {
    EXPECT_EQ(cli::run(std::string("reproduce ") + bad + " --out '" + out + "'").exit_code, 2)
        << bad;
  }
}

}  // namespace
