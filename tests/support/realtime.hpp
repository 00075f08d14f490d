#pragma once
// SCHED_FIFO for what a test runs in place of hardware: the sensor and drive emulators, the fault
// proxy (the network) and a poller that plays the controller's loop. A real sensor, drive or
// network does not share this machine's cores with a compiler; without the policy a loaded
// machine would starve the emulators, and the device under test would see a sensor or a drive
// fall silent. The product's own processes run with the policy they ship with (`iadctl run`
// without --realtime unless a test asks, `iadctl serve` asks by default), and their overruns are
// the tests' to count (loaded_machine.hpp). Where the policy is not granted (no CAP_SYS_NICE, no
// RLIMIT_RTPRIO) everything runs as it is and the fifo functions return false.
#include <pthread.h>
#include <sched.h>

namespace iad::test {

/// The emulators' and the proxy's priority: below the loop's with `--realtime` (80), so that
/// on a machine with one core that loop still comes first.
inline constexpr int kEmulatorPriority = 70;
/// A test thread that plays the loop.
inline constexpr int kPollerPriority = 60;

/// The calling process (a child before exec: its threads inherit it) under SCHED_FIFO at
/// `priority`; false when not granted.
inline bool fifo_process(int priority) noexcept {
  sched_param p{};
  p.sched_priority = priority;
  return sched_setscheduler(0, SCHED_FIFO, &p) == 0;
}

/// The calling process back under the normal policy (SCHED_OTHER).
inline void normal_process() noexcept {
  sched_param p{};
  (void)sched_setscheduler(0, SCHED_OTHER, &p);
}

/// The calling thread under SCHED_FIFO at `priority`; false when not granted.
inline bool fifo_thread(int priority) noexcept {
  sched_param p{};
  p.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
}

/// The calling thread under SCHED_FIFO while it lives (when granted), its policy restored after.
class FifoScope {
 public:
  explicit FifoScope(int priority) noexcept {
    pthread_getschedparam(pthread_self(), &policy_, &param_);
    granted_ = fifo_thread(priority);
  }
  ~FifoScope() {
    if (granted_) pthread_setschedparam(pthread_self(), policy_, &param_);
  }
  FifoScope(const FifoScope&) = delete;
  FifoScope& operator=(const FifoScope&) = delete;
  bool granted() const noexcept { return granted_; }

 private:
  int policy_{SCHED_OTHER};
  sched_param param_{};
  bool granted_{false};
};

}  // namespace iad::test
