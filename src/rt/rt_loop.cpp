#include "iad/rt/rt_loop.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <exception>
#include <string>
#include <system_error>
#include <thread>

#include "iad/core/validation.hpp"

namespace iad::rt {

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / kNsPerS);
  ts.tv_nsec = static_cast<long>(t % kNsPerS);
  // restart after a signal: the deadline is absolute, so nothing drifts
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

std::string errno_text(int e) {
  return std::error_code(e, std::generic_category()).message();
}

/// Touches a stack region so that its pages are resident (and locked, after mlockall).
void prefault_stack() noexcept {
  unsigned char buffer[64 * 1024];
  std::memset(buffer, 0, sizeof buffer);
  asm volatile("" : : "r"(buffer) : "memory");
}

/// What the loop thread reports back; filled on the loop thread, read after join().
struct LoopOutcome {
  std::int64_t periods_run{0};
  std::int64_t overruns{0};
  std::int64_t periods_missed{0};
  std::int64_t elapsed_ns{0};
  Status worst{Status::Ok};
  std::int64_t non_ok{0};
  std::int64_t allocations{-1};
  bool stopped{false};
  bool fifo_tried{false};
  bool fifo_granted{false};
  int fifo_errno{0};
};

}  // namespace

Expected<void> LoopOptions::validate() const {
  Validator v;
  v.check(std::isfinite(period) && period >= 0.0, "period",
          "must be 0 (the device's) or > 0 [s] (got " + format_number(period) + ")");
  v.check(std::isfinite(duration) && duration >= 0.0 && duration <= 1e8, "duration",
          "must be in [0, 1e8] [s] (got " + format_number(duration) + ")");
  v.check(periods >= 0, "periods", "must be >= 0 (got " + std::to_string(periods) + ")");
  v.check(periods > 0 || duration > 0.0, "duration",
          "the run needs a length: duration > 0 or periods > 0");
  v.in_range("priority", priority, 1, 99);
  v.check(stats_capacity >= 1, "stats_capacity", "must be >= 1");
  v.check(std::isfinite(writer_poll) && writer_poll > 0.0 && writer_poll <= 1.0, "writer_poll",
          "must be in (0, 1] [s] (got " + format_number(writer_poll) + ")");
  if (!v.ok()) return unexpected(v.to_error("loop options"));
  return {};
}

template <int N>
RtLoop<N>::RtLoop(const LoopOptions& options)
    : options_(options),
      ring_(std::make_unique<Ring>()),
      jitter_(std::make_unique<TimingStats>(options.stats_capacity)),
      step_(std::make_unique<TimingStats>(options.stats_capacity)),
      stop_(std::make_unique<std::atomic<bool>>(false)) {}

template <int N>
Expected<RtLoop<N>> RtLoop<N>::create(const LoopOptions& options) {
  if (auto ok = options.validate(); !ok) return unexpected(ok.error());
  return RtLoop(options);
}

template <int N>
Expected<RunReport> RtLoop<N>::run(Controller<N>& controller, Device<N>& device,
                                   const LoopHooks<N>& hooks) {
  // the period and the number of deadlines
  const double period = options_.period > 0.0 ? options_.period : device.period();
  if (!std::isfinite(period) || period <= 0.0 || period > 10.0) {
    return unexpected(ErrorCode::InvalidArgument,
                      "rt loop: period must be in (0, 10] s (got " + format_number(period) +
                          (options_.period > 0.0 ? ", from the options)" : ", from the device)"));
  }
  const auto period_ns = static_cast<std::int64_t>(std::llround(period * 1e9));
  const std::int64_t requested =
      options_.periods > 0 ? options_.periods : std::llround(options_.duration / period);
  if (requested < 1 || period_ns < 1) {
    return unexpected(ErrorCode::InvalidArgument,
                      "rt loop: duration " + format_number(options_.duration) +
                          " s is shorter than one period of " + format_number(period) + " s");
  }
  const bool simulated = options_.simulated_time;

  RunReport report;
  report.period = static_cast<double>(period_ns) * 1e-9;
  report.simulated_time = simulated;
  report.periods_requested = requested;

  // realtime: memory locking is process-wide and done here; SCHED_FIFO on the loop thread
  RealtimeReport& rt = report.realtime;
  rt.requested = options_.realtime;
  rt.fifo_priority = options_.priority;
  const bool want_rt = options_.realtime && !simulated;
  if (!options_.realtime) {
    rt.memory_message = "not requested";
    rt.fifo_message = "not requested";
  } else if (simulated) {
    rt.memory_message = "not applied: simulated time";
    rt.fifo_message = "not applied: simulated time";
  } else if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    rt.memory_locked = true;
    rt.memory_message = "granted";
  } else {
    const int e = errno;
    rt.memory_message = "mlockall(MCL_CURRENT | MCL_FUTURE) failed: " + errno_text(e) +
                        " (needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK)";
  }

  // fresh state for this run
  stop_->store(false, std::memory_order_relaxed);
  jitter_->clear();
  step_->clear();
  Ring& ring = *ring_;
  TimingStats& jitter = *jitter_;
  TimingStats& step_time = *step_;
  const std::uint64_t dropped_before = ring.dropped();
  std::atomic<bool>& stop = *stop_;
  std::atomic<bool> loop_done{false};

  // the writer thread: pops records and hands them to the consumer, polls when empty
  std::uint64_t consumed = 0;
  std::string consumer_error;
  const auto poll = std::chrono::duration<double>(options_.writer_poll);
  const auto write_telemetry = [&] {
    bool failed = false;
    Record r;
    for (;;) {
      const bool done = loop_done.load(std::memory_order_acquire);
      bool any = false;
      while (ring.try_pop(r)) {
        any = true;
        ++consumed;
        if (!hooks.consumer || failed) continue;
        try {
          hooks.consumer(r);
        } catch (const std::exception& e) {
          failed = true;
          consumer_error = e.what();
        } catch (...) {
          failed = true;
          consumer_error = "unknown exception";
        }
      }
      if (done) break;
      if (!any) std::this_thread::sleep_for(poll);
    }
  };

  // the loop thread: the periodic part
  LoopOutcome out;
  const int priority = options_.priority;
  const auto periodic = [&]() noexcept {
    if (want_rt) {
      sched_param sp{};
      sp.sched_priority = priority;
      out.fifo_tried = true;
      if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
        out.fifo_granted = true;
      } else {
        out.fifo_errno = errno;
      }
      if (rt.memory_locked) prefault_stack();
    }

    const std::size_t allocations_before = hooks.allocation_probe ? hooks.allocation_probe() : 0;
    const std::int64_t t_begin = now_ns();
    // the first deadline one period ahead leaves the thread time to settle
    const std::int64_t t0 = simulated ? t_begin : t_begin + period_ns;
    std::int64_t k = 0;
    while (k < requested) {
      if (stop.load(std::memory_order_relaxed)) {
        out.stopped = true;
        break;
      }
      // wait for the deadline d_k
      const std::int64_t deadline = t0 + k * period_ns;
      std::int64_t latency = 0;
      std::int64_t begin = 0;
      if (simulated) {
        begin = now_ns();
      } else {
        sleep_until_ns(deadline);
        begin = now_ns();
        latency = begin - deadline;
        jitter.record(latency);
      }

      // one period: read, step, write, advance
      const SensorFrame<N> in = device.read();
      const CommandFrame<N> cmd = controller.step(in);
      device.write(cmd);
      if (hooks.advance) hooks.advance();

      // telemetry: in simulated time wait for room (nothing is lost), in real time drop
      const Record rec = make_record(k, static_cast<double>(k * period_ns) * 1e-9,
                                     static_cast<double>(latency) * 1e-9, in, cmd);
      if (simulated) {
        while (ring.write_available() == 0)
          std::this_thread::yield();
      }
      (void)ring.try_push(rec);
      const std::int64_t end = now_ns();
      step_time.record(end - begin);

      ++out.periods_run;
      out.worst = worst_of(out.worst, cmd.status);
      if (cmd.status != Status::Ok) ++out.non_ok;

      // overrun: the work ended after d_{k+1}; skip to the first deadline in the future
      const std::int64_t next = deadline + period_ns;
      if (!simulated && end > next) {
        const std::int64_t missed = (end - next) / period_ns + 1;
        ++out.overruns;
        out.periods_missed += std::min(missed, requested - (k + 1));
        k += 1 + missed;
        if (hooks.on_overrun)
          hooks.on_overrun(static_cast<int>(std::min<std::int64_t>(missed, INT_MAX)));
      } else {
        ++k;
      }
    }
    out.elapsed_ns = now_ns() - t_begin;
    if (hooks.allocation_probe) {
      out.allocations = static_cast<std::int64_t>(hooks.allocation_probe() - allocations_before);
    }
    loop_done.store(true, std::memory_order_release);
  };

  // start the writer, then the loop; a thread that cannot start fails the run cleanly
  std::thread writer;
  std::thread loop;
  try {
    writer = std::thread(write_telemetry);
    loop = std::thread(periodic);
  } catch (const std::system_error& e) {
    loop_done.store(true, std::memory_order_release);
    if (writer.joinable()) writer.join();
    if (rt.memory_locked) munlockall();
    return unexpected(ErrorCode::RunFailed,
                      std::string("rt loop: cannot start a thread: ") + e.what());
  }

  loop.join();
  writer.join();
  if (rt.memory_locked) munlockall();

  // the report
  report.periods_run = out.periods_run;
  report.overruns = out.overruns;
  report.periods_missed = out.periods_missed;
  report.elapsed = static_cast<double>(out.elapsed_ns) * 1e-9;
  report.jitter = jitter.summary();
  report.step = step_time.summary();
  report.telemetry_records = consumed;
  report.telemetry_dropped = ring.dropped() - dropped_before;
  report.worst_status = out.worst;
  report.non_ok_periods = out.non_ok;
  report.loop_allocations = out.allocations;
  report.stopped_early = out.stopped;
  report.consumer_error = std::move(consumer_error);
  if (want_rt) {
    if (out.fifo_granted) {
      rt.fifo_granted = true;
      rt.fifo_message = "granted";
    } else {
      rt.fifo_message = "sched_setscheduler(SCHED_FIFO, " + std::to_string(priority) +
                        ") failed: " + errno_text(out.fifo_errno) +
                        " (needs CAP_SYS_NICE or an RLIMIT_RTPRIO >= " + std::to_string(priority) +
                        ")";
    }
  }
  return report;
}

template class RtLoop<1>;
template class RtLoop<2>;
template class RtLoop<3>;
template class RtLoop<4>;
template class RtLoop<6>;

}  // namespace iad::rt
