#pragma once
/// Runs the real iadctl binary for CLI tests: exit code and combined output.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "iad/io/csv_log.hpp"
#include "loaded_machine.hpp"

namespace cli {

struct Result {
  int exit_code{-1};
  std::string output;  ///< stdout and stderr together
};

inline std::string iadctl() {
  return std::string(IAD_BINARY_DIR) + "/apps/iadctl/iadctl";
}
inline std::string source(const std::string& rel) {
  return std::string(IAD_SOURCE_DIR) + "/" + rel;
}
inline std::string binary(const std::string& rel) {
  return std::string(IAD_BINARY_DIR) + "/" + rel;
}

/// Runs `iadctl <args>` through the shell, from the source directory.
inline Result run(const std::string& args) {
  const std::string cmd =
      "cd '" + std::string(IAD_SOURCE_DIR) + "' && '" + iadctl() + "' " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0)
    r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// `iadctl run` in real time on a machine that may be loaded (tests/support/loaded_machine.hpp):
/// exit 0 with no fault latched in its log, or exit 1 where its overruns latched `overrun` and
/// nothing else latched (which it prints). Bad usage (2) or another fault fails the test.
inline void expect_run_ok(const Result& r, const std::string& log) {
  const auto t = iad::io::read_log(log);
  ASSERT_TRUE(t) << t.error().message << "\n" << r.output;
  const auto stop = iad::test::overrun_stop(*t);
  if (!stop.latched) {
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(stop.at_end, 0u) << iad::test::fault_names(stop.at_end) << "\n" << r.output;
    return;
  }
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(stop.before, 0u) << iad::test::fault_names(stop.before) << "\n" << r.output;
  EXPECT_EQ(stop.at_end & ~iad::test::kStallFaults, 0u)
      << "latched besides the stall's: " << iad::test::fault_names(stop.at_end) << "\n"
      << r.output;
  const auto report = iad::test::loop_report(r.output);
  std::printf("loaded machine: %lld overruns (%lld periods missed) latched overrun at %.3f s\n",
              report.overruns, report.periods_missed, stop.time);
}

/// Waits until process `pid` runs `threads` threads (bounded by `seconds`): `iadctl run` has
/// three once its loop runs (it, the loop's and the writer's), its signal handling in place.
inline bool await_threads(pid_t pid, std::size_t threads, double seconds) {
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  for (int i = 0; i < static_cast<int>(seconds * 200.0); ++i) {  // every 5 ms
    std::size_t n = 0;
    std::error_code ec;
    for (auto it = std::filesystem::directory_iterator(dir, ec);
         !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
      ++n;
    if (n >= threads) return true;
    usleep(5 * 1000);
  }
  return false;
}

/// Waits at most `seconds` for child `pid` to end; false (and the child killed) if it did not.
inline bool wait_bounded(pid_t pid, double seconds, int& status) {
  for (int i = 0; i < static_cast<int>(seconds * 20.0); ++i) {  // every 50 ms
    if (waitpid(pid, &status, WNOHANG) != 0) return true;
    usleep(50 * 1000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return false;
}

}  // namespace cli
