// reproduce's errors through the one error-to-exit mapping (iadctl::exit_code): a problem of
// the user's input is exit 2, as in every other command.
#include <gtest/gtest.h>

#include <fstream>

#include "cli.hpp"

namespace {

TEST(ReproduceCli, BadInputExitsTwo) {
  const std::string out = cli::binary("reproduce_cli_out");
  auto r = cli::run("reproduce --only bogus --no-plots --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("iadctl reproduce: unknown experiment 'bogus'"), std::string::npos)
      << r.output;
  const std::string bad = cli::binary("reproduce_cli_bad.yaml");
  std::ofstream(bad) << "controller: [unclosed\n";
  r = cli::run("reproduce --config '" + bad + "' --no-plots --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("reproduce_cli_bad.yaml"), std::string::npos) << r.output;
}

}  // namespace
