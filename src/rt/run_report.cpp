#include "iad/rt/run_report.hpp"

#include <algorithm>
#include <cstdio>

namespace iad::rt {

namespace {

void append(std::string& s, const char* fmt, auto... args) {
  char line[256];
  const int n = std::snprintf(line, sizeof line, fmt, args...);
  if (n > 0) s.append(line, static_cast<std::size_t>(std::min<int>(n, sizeof line - 1)));
}

void append_series(std::string& s, const char* name, const TimingSummary& t) {
  if (t.count == 0) {
    append(s, "  %-7s not measured\n", name);
    return;
  }
  append(s, "  %-7s p50 %9.1f  p99 %9.1f  max %9.1f  mean %9.1f us  (%llu samples%s)\n", name,
         static_cast<double>(t.p50_ns) * 1e-3, static_cast<double>(t.p99_ns) * 1e-3,
         static_cast<double>(t.max_ns) * 1e-3, t.mean_ns * 1e-3,
         static_cast<unsigned long long>(t.count), t.exact ? "" : ", percentiles estimated");
}

}  // namespace

std::string format_report(const RunReport& r) {
  std::string s;
  append(s, "rt loop: %lld of %lld periods at %.3f ms (%s), %.3f s%s\n",
         static_cast<long long>(r.periods_run), static_cast<long long>(r.periods_requested),
         r.period * 1e3, r.simulated_time ? "simulated time" : "real time", r.elapsed,
         r.stopped_early ? ", stopped early" : "");
  append(s, "  overruns %lld (%lld periods missed)\n", static_cast<long long>(r.overruns),
         static_cast<long long>(r.periods_missed));
  append_series(s, "jitter", r.jitter);
  append_series(s, "step", r.step);
  if (!r.realtime.requested) {
    s += "  realtime: not requested\n";
  } else {
    append(s, "  realtime: mlockall %s; SCHED_FIFO %d %s\n",
           r.realtime.memory_locked ? "granted" : "NOT granted", r.realtime.fifo_priority,
           r.realtime.fifo_granted ? "granted" : "NOT granted");
    if (!r.realtime.memory_locked) s += "    mlockall: " + r.realtime.memory_message + "\n";
    if (!r.realtime.fifo_granted) s += "    SCHED_FIFO: " + r.realtime.fifo_message + "\n";
  }
  append(s, "  telemetry: %llu records, %llu dropped\n",
         static_cast<unsigned long long>(r.telemetry_records),
         static_cast<unsigned long long>(r.telemetry_dropped));
  if (!r.consumer_error.empty()) s += "  telemetry consumer failed: " + r.consumer_error + "\n";
  append(s, "  command status: worst %s, %lld periods not ok\n", to_string(r.worst_status),
         static_cast<long long>(r.non_ok_periods));
  return s;
}

}  // namespace iad::rt
