// The README against the real binary: its command table names every option of every command's
// --help and no other; the status and safety-mode codes it documents are the library's; and
// the default config is found from any working folder.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "cli.hpp"
#include "fixtures.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/core/status.hpp"

namespace {

using iad::test::read_file;

const std::string& readme() {
  static const std::string text = read_file(cli::source("README.md"));
  return text;
}

// the options of a text: "--name" words
std::set<std::string> options_in(const std::string& text) {
  std::set<std::string> out;
  const std::regex word(R"((^|[^-\w])(--[a-z][a-z0-9-]*))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), word); it != std::sregex_iterator();
       ++it) {
    out.insert((*it)[2]);
  }
  return out;
}

// the options --help lists: the lines that start with an option ("  --config TEXT ...",
// "  -h,--help ...")
std::set<std::string> help_options(const std::string& help) {
  std::set<std::string> out;
  std::istringstream in(help);
  std::string line;
  const std::regex opt(R"(^\s+(-\w,)?(--[a-z][a-z0-9-]*))");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, opt)) out.insert(m[2]);
  }
  out.erase("--help");  // every command has it; the README says so once
  return out;
}

// the README's row of a command: the table line that starts "| `iadctl COMMAND"
std::string readme_row(const std::string& command) {
  std::istringstream in(readme());
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `iadctl " + command + " ", 0) == 0 ||
        line.rfind("| `iadctl " + command + "`", 0) == 0) {
      return line;
    }
  }
  return {};
}

std::string join(const std::set<std::string>& s) {
  std::string out;
  for (const auto& x : s)
    out += (out.empty() ? "" : " ") + x;
  return out;
}

TEST(Readme, TheCommandTableNamesEveryOptionOfEveryCommand) {
  const std::string commands[] = {"check-config", "demo",     "emulate", "identify", "replay",
                                  "reproduce",    "simulate", "run",     "serve"};
  for (const auto& c : commands) {
    const auto help = cli::run(c + " --help");
    ASSERT_EQ(help.exit_code, 0) << c << "\n" << help.output;
    const auto row = readme_row(c);
    ASSERT_FALSE(row.empty()) << "README.md has no row for iadctl " << c;
    const auto listed = help_options(help.output);
    const auto documented = options_in(row);
    EXPECT_FALSE(listed.empty()) << c;
    std::set<std::string> missing, extra;
    for (const auto& o : listed)
      if (!documented.count(o)) missing.insert(o);
    for (const auto& o : documented)
      if (!listed.count(o)) extra.insert(o);
    EXPECT_TRUE(missing.empty()) << "iadctl " << c
                                 << ": in --help, not in README.md: " << join(missing);
    EXPECT_TRUE(extra.empty()) << "iadctl " << c
                               << ": in README.md, not in --help: " << join(extra);
  }
  // and every command the binary has is in the table (its --help's Subcommands section)
  const auto top = cli::run("--help");
  for (const auto& c : commands)
    EXPECT_NE(top.output.find("  " + c), std::string::npos) << c;
  const auto at = top.output.find("Subcommands:\n");
  ASSERT_NE(at, std::string::npos);
  std::istringstream sub(top.output.substr(at + 13));
  std::string line;
  int seen = 0;
  while (std::getline(sub, line)) {
    if (line.size() < 3 || line[0] != ' ' || line[2] == ' ') continue;
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    EXPECT_NE(std::find(std::begin(commands), std::end(commands), name), std::end(commands))
        << "iadctl " << name << " is not in the README test's (and table's) list";
    ++seen;
  }
  EXPECT_EQ(seen, static_cast<int>(std::size(commands)));
}

TEST(Readme, DocumentsEveryStatusAndSafetyModeCode) {
  using iad::SafetyMode;
  using iad::Status;
  for (const Status s : {Status::Ok, Status::Saturated, Status::InvalidInput, Status::Fault}) {
    const std::string row =
        "| `" + std::to_string(static_cast<int>(s)) + "` | `" + iad::to_string(s) + "` |";
    EXPECT_NE(readme().find(row), std::string::npos) << row;
  }
  for (const SafetyMode m : {SafetyMode::Normal, SafetyMode::HandsOff, SafetyMode::Holding,
                             SafetyMode::Stopping, SafetyMode::Stopped}) {
    const std::string row =
        "| `" + std::to_string(static_cast<int>(m)) + "` | `" + iad::to_string(m) + "` |";
    EXPECT_NE(readme().find(row), std::string::npos) << row;
  }
  EXPECT_NE(readme().find("](#status-and-safety-mode-codes)"), std::string::npos);
  EXPECT_NE(readme().find("### Status and safety-mode codes"), std::string::npos);
}

// `iadctl CMD` from a folder that has no configs/: the default config is found, and said so
cli::Result run_in(const std::string& dir, const std::string& binary, const std::string& args) {
  const std::string cmd = "cd '" + dir + "' && '" + binary + "' " + args + " 2>&1";
  cli::Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0)
    r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(DefaultConfig, IsFoundFromAnyWorkingFolder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("iadctl_cwd_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string source_config = cli::source("configs/iad4.yaml");
  // the build tree's BUILD/share/iadctl, as an install's PREFIX/share/iadctl: the binary has no
  // path of the source tree in it
  const std::string found_config = cli::binary("share/iadctl/configs/iad4.yaml");
  auto r = run_in(dir, cli::iadctl(), "demo --seconds 0.2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("iadctl demo: no --config and no configs/iad4.yaml here: using " +
                          found_config),
            std::string::npos)
      << r.output;
  r = run_in(dir, cli::iadctl(), "simulate --seconds 0.1 --quiet --out log.csv");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "log.csv"));
  r = run_in(dir, cli::iadctl(), "run --seconds 0.05 --out run.csv");
  cli::expect_run_ok(r, (dir / "run.csv").string());
  EXPECT_NE(r.output.find("using " + found_config), std::string::npos) << r.output;
  // a configs/iad4.yaml of the working folder comes first, silently
  fs::create_directories(dir / "configs");
  fs::copy_file(source_config, dir / "configs" / "iad4.yaml");
  r = run_in(dir, cli::iadctl(), "demo --seconds 0.2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("no --config"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("config configs/iad4.yaml)"), std::string::npos) << r.output;
  fs::remove_all(dir / "configs");
  // an installed binary: BIN/../share/iadctl/configs/iad4.yaml comes before the source tree
  fs::create_directories(dir / "bin");
  fs::create_directories(dir / "share" / "iadctl" / "configs");
  fs::copy_file(cli::iadctl(), dir / "bin" / "iadctl");
  fs::copy_file(source_config, dir / "share" / "iadctl" / "configs" / "iad4.yaml");
  r = run_in(dir.string(), (dir / "bin" / "iadctl").string(), "demo --seconds 0.2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("using " + (dir / "share" / "iadctl" / "configs" / "iad4.yaml").string()),
            std::string::npos)
      << r.output;
  // --config given: used as given, no search
  r = run_in(dir, cli::iadctl(), "demo --seconds 0.2 --config nowhere.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nowhere.yaml"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
