#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../ident/synthetic.hpp"
#include "cli.hpp"
#include "iad/io/csv_log.hpp"

namespace {

using iad::ident::test::Record;

// a log with x (and optionally y) identification records; `edit` may corrupt a cell
Record x_record() {
  return iad::ident::test::plant_record({});
}

std::string write_log(const std::string& name, const Record& x, const Record* y = nullptr,
                      bool with_x_command = true) {
  const std::string path = cli::binary(name);
  std::ofstream out(path);
  out.precision(17);
  out << "time,x_position" << (with_x_command ? ",x_command" : "")
      << (y ? ",y_position,y_command" : "") << "\n";
  for (std::size_t k = 0; k < x.time.size(); ++k) {
    out << x.time[k] << "," << x.position[k];
    if (with_x_command) out << "," << x.command[k];
    if (y) out << "," << y->position[k] << "," << y->command[k];
    out << "\n";
  }
  return path;
}

TEST(IdentifyCli, PrintsTableWithSiValues) {
  const auto log = write_log("identify_x.csv", x_record());
  const auto r = cli::run("identify '" + log + "' --force-constant 50");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("M [kg]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("x "), std::string::npos);
  EXPECT_NE(r.output.find(" 50"), std::string::npos);  // M ~ 507 kg
}

TEST(IdentifyCli, JsonKeyedByAxisAndFitFile) {
  const iad::ident::test::Truth ty{7.12, 0.64, 1.42};  // paper Table 1, Y axis
  const Record x = x_record();
  const Record y = iad::ident::test::plant_record(ty);
  const auto log = write_log("identify_xy.csv", x, &y);
  const auto out = cli::binary("identify_fit.csv");
  const auto r = cli::run("identify '" + log + "' --axis all --method ls --json --out '" + out +
                          "' --force-constant 50");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key :
       {"\"x\": {", "\"y\": {", "\"method\": \"ls\"", "\"inertia_A\": 10.1", "\"inertia_A\": 7.1",
        "\"mass\": 50", "\"viscous\":", "\"coulomb\":", "\"condition_number\": 3.",
        "\"condition_number_raw\":", "\"fit_percent\": 9", "\"samples_used\":"}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  }
  const auto t = iad::io::read_log(out);
  ASSERT_TRUE(t) << t.error().message;
  for (const char* c :
       {"time", "x_command_filtered", "x_command_model", "y_command_filtered", "y_command_model"}) {
    EXPECT_TRUE(t->has(c)) << c;
  }
  EXPECT_GT(t->rows(), 19000u);
}

TEST(IdentifyCli, NoSiKeysWithoutForceConstant) {
  const auto log = write_log("identify_x2.csv", x_record());
  const auto r = cli::run("identify '" + log + "' --axis x --method rls --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("\"mass\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"method\": \"rls\""), std::string::npos);
}

TEST(IdentifyCli, BadInputExitsTwoWithTheCause) {
  const Record good = x_record();
  // missing column
  auto r =
      cli::run("identify '" + write_log("identify_nocmd.csv", good, nullptr, false) + "' --axis x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("x_command"), std::string::npos) << r.output;
  r = cli::run("identify '" + write_log("identify_nocmd2.csv", good, nullptr, false) + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no axis"), std::string::npos) << r.output;
  // NaN
  Record bad = good;
  bad.command[4000] = NAN;
  r = cli::run("identify '" + write_log("identify_nan.csv", bad) + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("non-finite command at sample 4000"), std::string::npos) << r.output;
  // irregular time
  bad = good;
  bad.time[1000] += 0.0007;
  r = cli::run("identify '" + write_log("identify_time.csv", bad) + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("irregular time step"), std::string::npos) << r.output;
  // too few samples
  bad = good;
  bad.time.resize(300);
  r = cli::run("identify '" + write_log("identify_short.csv", bad) + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("too few samples"), std::string::npos) << r.output;
  // never moves
  bad = good;
  for (double& p : bad.position)
    p = 0.1;
  r = cli::run("identify '" + write_log("identify_still.csv", bad) + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("never moves"), std::string::npos) << r.output;
  // a file that does not exist
  r = cli::run("identify /nonexistent/log.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
