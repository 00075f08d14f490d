// Issue 6 item 6: every reader (config, CSV log, force log) answers a truncated, binary, empty or
// enormous file with a clear error and exit 2, never a crash.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "cli.hpp"

namespace {

std::string make(const std::string& name, const std::string& content) {
  const std::string path = cli::binary("bad_" + name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string binary_noise(std::size_t n) {
  std::mt19937 rng(5);
  std::string s(n, '\0');
  for (auto& c : s)
    c = static_cast<char>(rng() & 0xff);
  return s;
}

/// The four kinds of bad file, from a good one.
std::vector<std::pair<std::string, std::string>> bad_versions(const std::string& good,
                                                              const std::string& ext) {
  std::string enormous = good;
  const std::string last_line = good.substr(good.rfind('\n', good.size() - 2) + 1);
  while (enormous.size() < (std::size_t{60} << 20))
    enormous += last_line;  // 60 MB, rows repeat
  // cut right after a separator in the middle: a row (or a YAML value) left incomplete
  const std::size_t cut = good.find_last_of(",:", good.size() / 2) + 1;
  return {{"truncated" + ext, good.substr(0, cut)},
          {"binary" + ext, binary_noise(4096)},
          {"empty" + ext, ""},
          {"enormous" + ext, enormous}};
}

}  // namespace

TEST(BadFiles, ConfigReaderAnswersEveryBadFileWithExitTwo) {
  for (const auto& [name, content] :
       bad_versions(slurp(cli::source("configs/iad4.yaml")), ".yaml")) {
    const auto r = cli::run("check-config '" + make(name, content) + "'");
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output.substr(0, 300);
    EXPECT_NE(r.output.find("bad_" + name), std::string::npos) << name;
  }
}

TEST(BadFiles, LogReaderAnswersEveryBadFileWithExitTwo) {
  std::string good =
      "time,x_force,x_position,y_force,y_position,z_force,z_position,theta_force,theta_position\n";
  for (int k = 0; k < 200; ++k)
    good += std::to_string(0.002 * k) + ",1.5,0,0,0,0,0,0,0\n";
  for (const auto& [name, content] : bad_versions(good, ".csv")) {
    const auto r =
        cli::run("replay '" + make(name, content) + "' --config configs/iad4.yaml --out '" +
                 cli::binary("bad_out.csv") + "'");
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output.substr(0, 300);
    EXPECT_NE(r.output.find("bad_" + name), std::string::npos) << name;
  }
}

TEST(BadFiles, ForceLogReaderAnswersEveryBadFileWithExitTwo) {
  std::string good = "time,x_force\n";
  for (int k = 0; k < 200; ++k)
    good += std::to_string(0.002 * k) + ",1.5\n";
  for (const auto& [name, content] : bad_versions(good, ".force.csv")) {
    const auto r = cli::run("simulate --scenario replay --force-log '" + make(name, content) +
                            "' --out '" + cli::binary("bad_sim_out.csv") + "'");
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output.substr(0, 300);
  }
}
