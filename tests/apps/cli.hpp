#pragma once
/// Runs the real iadctl binary for CLI tests: exit code and combined output.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>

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
