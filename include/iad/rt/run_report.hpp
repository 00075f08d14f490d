#pragma once
/// RunReport: what one run of the real-time loop did, and its timing statistics.

#include <cstdint>
#include <string>

#include "iad/core/status.hpp"
#include "iad/rt/timing_stats.hpp"

namespace iad::rt {

/// What the loop asked of the operating system for --realtime, and what it got.
struct RealtimeReport {
  bool requested{false};       ///< LoopOptions::realtime
  bool memory_locked{false};   ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  std::string memory_message;  ///< "granted", the errno text, or why it was not tried
  bool fifo_granted{false};    ///< the loop thread ran under SCHED_FIFO
  int fifo_priority{0};        ///< the priority asked for (and granted when fifo_granted)
  std::string fifo_message;    ///< "granted", the errno text, or why it was not tried
};

struct RunReport {
  double period{0.0};                 ///< T [s] the loop ran at
  bool simulated_time{false};         ///< true: no sleeping, as fast as possible
  std::int64_t periods_requested{0};  ///< deadlines in the run: duration / T
  std::int64_t periods_run{0};        ///< periods executed (read, step, write)
  std::int64_t overruns{0};           ///< periods whose work ended after the next deadline
  std::int64_t periods_missed{0};     ///< deadlines skipped because of overruns
  double elapsed{0.0};                ///< wall-clock time of the periodic part [s]
  /// wake-up time minus deadline per period [ns] ("jitter", as cyclictest's latency);
  /// empty in simulated time
  TimingSummary jitter;
  TimingSummary step;  ///< read + step + write + advance + push per period [ns]
  RealtimeReport realtime;
  std::uint64_t telemetry_records{0};  ///< records handed to the consumer
  std::uint64_t telemetry_dropped{0};  ///< records dropped because the ring was full
  Status worst_status{Status::Ok};     ///< the worst CommandFrame::status seen
  std::int64_t non_ok_periods{0};      ///< periods whose command status was not Ok
  /// heap allocations on the loop thread during the periodic part, as counted by
  /// LoopHooks::allocation_probe; -1 when no probe was set
  std::int64_t loop_allocations{-1};
  bool stopped_early{false};   ///< request_stop() ended the run
  std::string consumer_error;  ///< what the consumer threw, if it did (then it stopped)
};

/// A short human-readable block: periods, overruns, jitter and step time, realtime, telemetry.
std::string format_report(const RunReport& report);

}  // namespace iad::rt
