// --device mujoco on simulate and run, through the real binary.
#include <gtest/gtest.h>

#include "../apps/cli.hpp"
#include "iad/io/csv_log.hpp"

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
  ASSERT_NE(r.exit_code, 2) << r.output;  // 1 only for overruns on a loaded machine
  const auto ta = iad::io::read_log(a), tb = iad::io::read_log(b), tc = iad::io::read_log(c);
  ASSERT_TRUE(ta && tb && tc);
  EXPECT_EQ(ta->names(), tb->names());
  EXPECT_EQ(ta->rows(), tb->rows());
  EXPECT_NE(ta->column("x_drive_position"), tb->column("x_drive_position"));
  EXPECT_GT(tc->rows(), 100u);
  EXPECT_NE(cli::run("simulate --device bogus --out /dev/null").output.find("sim or mujoco"),
            std::string::npos);
}

}  // namespace
