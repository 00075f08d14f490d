#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "cli.hpp"
#include "fixtures.hpp"

namespace {
using iad::test::read_file;
void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}
}  // namespace

TEST(CheckConfigCli, GoodConfigPrintsSummaryAndExitsZero) {
  const auto r = cli::run("check-config configs/iad4.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("configs/iad4.yaml: ok"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("admittance mass   [36, 36, 36, 3.6]"), std::string::npos) << r.output;
}

TEST(CheckConfigCli, BadConfigPrintsEveryErrorWithFileLineAndKeyAndExitsTwo) {
  std::string text = read_file(cli::source("configs/iad4.yaml"));
  text.replace(text.find("shape: cubic"), 12, "shape: round");
  text.replace(text.find("damping: [60, 60, 60, 6]"), 24, "damping: [60, -1, 60, 6]");
  const std::string path = cli::binary("bad_config_cli_test.yaml");
  write_file(path, text);
  // the lines of the two edits, counted in the file (it gains keys over time)
  const auto line_of = [&](const std::string& what) {
    const auto at = text.find(what);
    return std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  };
  const std::string shape_line = line_of("shape: round"),
                    damping_line = line_of("damping: [60, -1");
  const auto r = cli::run("check-config '" + path + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(
      r.output.find(path + ":" + shape_line + ":12: controller.saturation.shape: expected one of"),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(path + ":" + damping_line + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("controller.admittance.damping[1]: must be >= 0 (got -1)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("2 errors"), std::string::npos) << r.output;
}

TEST(CheckConfigCli, MissingFileAndMissingArgumentExitTwo) {
  EXPECT_EQ(cli::run("check-config /nonexistent.yaml").exit_code, 2);
  EXPECT_EQ(cli::run("check-config").exit_code, 2);
  EXPECT_EQ(cli::run("no-such-command").exit_code, 2);
}

TEST(CheckConfigCli, ReferenceEqualsTheCommittedDoc) {
  const auto r = cli::run("check-config --reference");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, read_file(cli::source("docs/config_reference.md")));
}
