#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cli.hpp"
#include "iad/io/csv_log.hpp"

namespace {

std::string write_log(const std::string& name, int rows, double period,
                      const std::string& bad_cell = "") {
  const std::string path = cli::binary(name);
  std::ofstream out(path);
  out << "time,x_force,x_position,y_force,y_position,z_force,z_position,theta_force,theta_"
         "position\n";
  for (int k = 0; k < rows; ++k) {
    // nobody at the handle for the tare at enable (250 rows), then 20 N; a live sensor's noise
    const std::string force = std::to_string((k < 250 ? 0.0 : 20.0) + 0.01 * (k % 7));
    out << period * k << "," << (k == 7 && !bad_cell.empty() ? bad_cell : force)
        << ",0,0,0,0,0,0,0\n";
  }
  return path;
}

}  // namespace

TEST(ReplayCli, WritesInputsAndOutputsPerAxis) {
  const auto in = write_log("replay_in.csv", 550, 0.002);
  const auto out = cli::binary("replay_out.csv");
  const auto r = cli::run("replay '" + in + "' --config configs/iad4.yaml --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = iad::io::read_log(out);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->rows(), 550u);
  for (const char* c : {"time", "x_force", "x_position", "x_velocity_desired",
                        "x_acceleration_desired", "x_command", "theta_command"}) {
    EXPECT_TRUE(t->has(c)) << c;
  }
  EXPECT_GT(t->column("x_velocity_desired").back(), 0.05);
  for (double v : t->column("x_command"))
    ASSERT_TRUE(std::isfinite(v));
}

TEST(ReplayCli, MalformedLogsNameFileLineAndColumnAndExitTwo) {
  const auto out = cli::binary("replay_out_bad.csv");
  const std::string cfg = " --config configs/iad4.yaml --out '" + out + "'";
  {
    const auto in = write_log("replay_bad_cell.csv", 20, 0.002, "abc");
    const auto r = cli::run("replay '" + in + "'" + cfg);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("replay_bad_cell.csv:9:2"), std::string::npos) << r.output;
  }
  {
    const auto in = write_log("replay_bad_period.csv", 20, 0.004);
    const auto r = cli::run("replay '" + in + "'" + cfg);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("period"), std::string::npos) << r.output;
  }
  {
    const std::string path = cli::binary("replay_missing.csv");
    std::ofstream(path) << "time,x_force\n0,1\n";
    const auto r = cli::run("replay '" + path + "'" + cfg);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("missing column 'x_position'"), std::string::npos) << r.output;
  }
  {
    const std::string path = cli::binary("replay_time.csv");
    std::ofstream(path) << "time,x_force,x_position,y_force,y_position,z_force,z_position,theta_"
                           "force,theta_position\n"
                           "0,0,0,0,0,0,0,0,0\n0.002,0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0,0\n";
    const auto r = cli::run("replay '" + path + "'" + cfg);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("replay_time.csv:4:1"), std::string::npos) << r.output;
  }
  EXPECT_EQ(cli::run("replay").exit_code, 2);
}

TEST(DemoCli, PrintsTheShapingTableWithTheFig5Jerks) {
  const auto r = cli::run("demo --config configs/iad4.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("max|j| m/s³"), std::string::npos);
  // the shapes are named as the config names them (controller.saturation.shape)
  for (const char* name : {"v none", "v clamp", "v cubic", "v quintic", "a clamp", "\nclamp "})
    EXPECT_NE(r.output.find(name), std::string::npos) << name << "\n" << r.output;
  EXPECT_EQ(r.output.find("v basic"), std::string::npos) << r.output;
}
