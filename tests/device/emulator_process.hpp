#pragma once
// Child processes for the link tests: `iadctl ARGS...` with its stdout captured (read without
// blocking, the pipe kept open so that the child never gets SIGPIPE), and an emulator
// (`iadctl emulate KIND ... --port 0`, under SCHED_FIFO where granted: it stands for hardware)
// with the port it printed. Killed (SIGTERM) when they go out of scope. Bounded waits only.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "realtime.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

class Process {
 public:
  /// fifo_priority > 0: the child under SCHED_FIFO at that priority where granted (realtime.hpp);
  /// else under the normal policy.
  explicit Process(std::vector<std::string> args, int fifo_priority = 0) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      // (not the test's own policy, which a fork would pass on)
      if (fifo_priority > 0) {
        (void)iad::test::fifo_process(fifo_priority);
      } else {
        iad::test::normal_process();
      }
      dup2(out[1], STDOUT_FILENO);
      dup2(out[1], STDERR_FILENO);
      close(out[0]);
      args.insert(args.begin(), IAD_BINARY_DIR "/apps/iadctl/iadctl");
      std::vector<char*> argv;
      for (auto& a : args)
        argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(out[1]);
    fd_ = out[0];
    fcntl(fd_, F_SETFL, O_NONBLOCK);
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }

  /// Everything the child wrote so far.
  const std::string& output() {
    char c[4096];
    for (;;) {
      const ssize_t n = read(fd_, c, sizeof c);
      if (n <= 0) break;
      out_.append(c, static_cast<std::size_t>(n));
    }
    return out_;
  }
  /// Waits until the output holds `text` or `limit` seconds pass.
  bool wait_for(const std::string& text, double limit) {
    const auto t0 = Clock::now();
    while (seconds_since(t0) < limit) {
      if (output().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return output().find(text) != std::string::npos;
  }
  /// Waits for the child to end (at most `limit` seconds, then SIGKILL): its exit code, or -1.
  int wait_exit(double limit) {
    const auto t0 = Clock::now();
    int status = 0;
    while (pid_ > 0 && seconds_since(t0) < limit) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        output();
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      output();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill_now();
    return -1;
  }
  /// Sends `sig` (SIGTERM: `run` and `serve` stop the device, then the loop, and report).
  void signal(int sig) {
    if (pid_ > 0) kill(pid_, sig);
  }
  void kill_now() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }

 private:
  pid_t pid_{-1};
  int fd_{-1};
  std::string out_;
};

/// `iadctl emulate KIND ARGS... --port 0`, with the port it printed (0 when it printed none).
/// It stands for hardware: under SCHED_FIFO where granted (realtime.hpp).
struct Emulator {
  Process process;
  int port{0};

  Emulator(const std::string& kind, std::vector<std::string> args)
      : process(
            [&] {
              args.insert(args.begin(), {"emulate", kind, "--port", "0"});
              return args;
            }(),
            iad::test::kEmulatorPriority) {
    // that line, not the first: a note may come before it on the same pipe (stderr), such as
    // the default config's "no --config ... here" where the working directory has none
    if (!process.wait_for("listening on ", 5.0)) return;
    const auto line = process.output().find("listening on ");
    const auto t0 = Clock::now();
    while (process.output().find('\n', line) == std::string::npos && seconds_since(t0) < 5.0)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const std::string& out = process.output();
    const auto colon = out.find(':', line + 13);
    if (colon != std::string::npos && colon < out.find('\n', line))
      port = std::atoi(out.c_str() + colon + 1);
  }
  void kill_now() { process.kill_now(); }
};

}  // namespace
