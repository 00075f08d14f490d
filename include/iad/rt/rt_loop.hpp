#pragma once
/// RtLoop<N>: runs a Controller<N> against a Device<N> once per period, with absolute-time
/// sleeps, and streams telemetry out through a lock-free ring to a writer thread.
///
/// <pre>
///   deadline d_k = t_0 + k·T,  k = 0 .. periods_requested - 1   (CLOCK_MONOTONIC)
///   each period: sleep until d_k (clock_nanosleep TIMER_ABSTIME) → in = device.read()
///     → out = controller.step(in) → device.write(out) → hooks.advance()
///     → ring.try_push(record(in, out))
///   overrun: the work ended after d_{k+1}: count it, jump to the first deadline in the
///     future (missed = deadlines skipped >= 1), call hooks.on_overrun(missed)
/// </pre>
/// The periodic part runs on a thread of its own (which gets SCHED_FIFO when asked and
/// granted); a second thread pops telemetry and calls hooks.consumer. run() blocks until both
/// are done. In simulated time the loop does not sleep and never overruns: it runs the periods
/// back to back, and waits for the writer when the ring is full, so no record is lost.
/// In real time a full ring drops the record and counts it: the loop never blocks on telemetry.
/// RT-safe: the periodic part never allocates, locks, throws or does I/O, as long as the
/// controller, the device and the hooks advance, on_overrun and allocation_probe do not.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>

#include "iad/core/controller.hpp"
#include "iad/core/device.hpp"
#include "iad/core/expected.hpp"
#include "iad/rt/inplace_function.hpp"
#include "iad/rt/run_report.hpp"
#include "iad/rt/spsc_ring.hpp"
#include "iad/rt/telemetry.hpp"
#include "iad/rt/timing_stats.hpp"

namespace iad::rt {

/// Records the telemetry ring holds (a power of two): 8192 periods = 16 s at 2 ms.
inline constexpr std::size_t kTelemetryCapacity = 8192;

struct LoopOptions {
  double period{0.0};          ///< T [s]; 0: the device's period(); else > 0
  double duration{0.0};        ///< run length [s] (periods_requested = round(duration / T));
                               ///< used when periods == 0
  std::int64_t periods{0};     ///< run length in periods, > 0 overrides duration
  bool simulated_time{false};  ///< do not sleep: run the periods back to back (tests, offline)
  bool realtime{false};        ///< try mlockall and SCHED_FIFO (ignored in simulated time);
                               ///< never fails the run, see RunReport::realtime
  int priority{80};            ///< SCHED_FIFO priority, 1..99
  std::size_t stats_capacity{TimingStats::kDefaultCapacity};  ///< samples kept per series, >= 1
  double writer_poll{0.001};  ///< writer thread's sleep when the ring is empty [s], > 0

  /// Every field in range; the period is checked again against the device in run().
  Expected<void> validate() const;
};

/// Callbacks of a run. advance, on_overrun and allocation_probe run on the loop thread and must
/// follow the real-time rules; consumer runs on the writer thread and may allocate and do I/O.
template <int N>
struct LoopHooks {
  /// After write(): moves a simulated device on by one period (e.g. `[&d] { d.advance(); }`).
  InplaceFunction<void()> advance;
  /// After an overrun, with the number of deadlines skipped (>= 1); e.g. wired to
  /// `controller.notify_overrun(missed)` for the safety monitor.
  InplaceFunction<void(int)> on_overrun;
  /// Returns the loop thread's allocation count (e.g. iad::test::allocations_so_far); called
  /// on the loop thread before the first and after the last period: RunReport::loop_allocations.
  InplaceFunction<std::size_t()> allocation_probe;
  /// Receives every telemetry record, in order, on the writer thread. If it throws, the writer
  /// stops consuming and RunReport::consumer_error says what it threw.
  std::function<void(const TelemetryRecord<N>&)> consumer;
};

template <int N>
class RtLoop {
 public:
  using Record = TelemetryRecord<N>;
  using Ring = SpscRing<Record, kTelemetryCapacity>;

  /// Validates the options and preallocates the telemetry ring and the timing statistics.
  static Expected<RtLoop> create(const LoopOptions& options);

  /// Runs controller against device for the requested periods (see the header comment).
  /// Fails only for a bad period (neither the override nor the device's period is in
  /// (0, 10] s), a duration shorter than one period, or a thread that cannot be started;
  /// realtime refusals are reported, never failed.
  Expected<RunReport> run(Controller<N>& controller, Device<N>& device,
                          const LoopHooks<N>& hooks = {});

  /// Ends the current run after the period in progress. Async-signal-safe (a lock-free store);
  /// a run started afterwards clears it.
  void request_stop() noexcept { stop_->store(true, std::memory_order_relaxed); }

  const LoopOptions& options() const noexcept { return options_; }

 private:
  explicit RtLoop(const LoopOptions& options);

  LoopOptions options_;
  std::unique_ptr<Ring> ring_;
  std::unique_ptr<TimingStats> jitter_;
  std::unique_ptr<TimingStats> step_;
  std::unique_ptr<std::atomic<bool>> stop_;  // on the heap so that RtLoop stays movable
};

}  // namespace iad::rt
