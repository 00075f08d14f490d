// SpscRing against its peer, a std::mutex + std::deque queue, doing the same work in the same
// run. Items are TelemetryRecord<4> (what the real-time loop pushes).
//   build/benchmarks/rt/rt_benchmark
// BM_*Single: one thread, bursts of 64 pushes then 64 pops; ns per item (push + pop).
// BM_*TwoThreads: a producer (the benchmark thread) and a consumer thread passing 2^16 items per
//   iteration; the producer retries when the ring is full; ns per item.
// BM_*PushLatency: as the real-time loop pushes, one try_push per item (dropped when full) with
//   a consumer thread draining; each push timed alone: p50_ns, p99_ns, max_ns (the tail is what
//   the loop pays; the steady_clock pair, ~20-30 ns, is included) and dropped_pct.
// At the end, the ratio mutex+deque / ring of each pair (> 1: the ring is faster), of the
// medians over the repetitions.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "iad/rt/spsc_ring.hpp"
#include "iad/rt/telemetry.hpp"

namespace {

using Record = iad::rt::TelemetryRecord<4>;
constexpr std::size_t kCapacity = 8192;
constexpr int kBurst = 64;
constexpr std::int64_t kItemsPerIteration = 1 << 16;

/// The peer: a bounded queue on std::deque guarded by a std::mutex, with the ring's interface.
class MutexQueue {
 public:
  bool try_push(const Record& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() >= kCapacity) return false;
    queue_.push_back(r);
    return true;
  }
  bool try_pop(Record& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return false;
    out = queue_.front();
    queue_.pop_front();
    return true;
  }

 private:
  std::mutex mutex_;
  std::deque<Record> queue_;
};

using Ring = iad::rt::SpscRing<Record, kCapacity>;

template <class Queue>
void single(benchmark::State& state) {
  auto q = std::make_unique<Queue>();
  Record in{};
  Record out{};
  for (auto _ : state) {
    for (int i = 0; i < kBurst; ++i) {
      in.period = i;
      benchmark::DoNotOptimize(q->try_push(in));
    }
    for (int i = 0; i < kBurst; ++i) {
      benchmark::DoNotOptimize(q->try_pop(out));
      benchmark::DoNotOptimize(out);
    }
  }
  state.SetItemsProcessed(state.iterations() * kBurst);
}

/// Passes kItemsPerIteration items from this thread to a consumer thread, the producer
/// retrying when the queue is full.
template <class Queue>
void pass_items(Queue& q) {
  std::atomic<bool> go{false};
  std::thread consumer([&] {
    while (!go.load(std::memory_order_acquire)) {
    }
    Record out{};
    std::int64_t received = 0;
    while (received < kItemsPerIteration) {
      if (q.try_pop(out)) {
        ++received;
      } else {
        std::this_thread::yield();
      }
    }
    benchmark::DoNotOptimize(out);
  });
  go.store(true, std::memory_order_release);
  Record in{};
  for (std::int64_t i = 0; i < kItemsPerIteration; ++i) {
    in.period = i;
    while (!q.try_push(in))
      std::this_thread::yield();
  }
  consumer.join();
}

/// As the real-time loop pushes: one try_push per item, dropped when full, each timed alone
/// into latency [ns] (preallocated); returns the number dropped.
template <class Queue>
std::int64_t push_timed(Queue& q, std::vector<std::int64_t>& latency) {
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    Record out{};
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      while (q.try_pop(out))
        benchmark::DoNotOptimize(out);
      if (finished) break;
      std::this_thread::yield();
    }
  });
  Record in{};
  std::int64_t dropped = 0;
  for (std::int64_t i = 0; i < kItemsPerIteration; ++i) {
    in.period = i;
    const auto a = std::chrono::steady_clock::now();
    const bool ok = q.try_push(in);
    const auto b = std::chrono::steady_clock::now();
    if (!ok) ++dropped;
    latency[static_cast<std::size_t>(i)] =
        std::chrono::duration_cast<std::chrono::nanoseconds>(b - a).count();
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  return dropped;
}

template <class Queue>
void two_threads(benchmark::State& state) {
  auto q = std::make_unique<Queue>();
  for (auto _ : state)
    pass_items(*q);
  state.SetItemsProcessed(state.iterations() * kItemsPerIteration);
}

template <class Queue>
void push_latency(benchmark::State& state) {
  auto q = std::make_unique<Queue>();
  std::vector<std::int64_t> latency(kItemsPerIteration);
  std::vector<std::int64_t> all;
  std::int64_t dropped = 0;
  for (auto _ : state) {
    dropped += push_timed(*q, latency);
    all.insert(all.end(), latency.begin(), latency.end());
  }
  std::sort(all.begin(), all.end());
  const auto pct = [&](double p) {
    return static_cast<double>(
        all[static_cast<std::size_t>(p * static_cast<double>(all.size() - 1))]);
  };
  state.counters["p50_ns"] = pct(0.5);
  state.counters["p99_ns"] = pct(0.99);
  state.counters["max_ns"] = static_cast<double>(all.back());
  state.counters["dropped_pct"] =
      100.0 * static_cast<double>(dropped) / static_cast<double>(all.size());
  state.SetItemsProcessed(state.iterations() * kItemsPerIteration);
}

void BM_RingSingle(benchmark::State& s) {
  single<Ring>(s);
}
void BM_MutexDequeSingle(benchmark::State& s) {
  single<MutexQueue>(s);
}
void BM_RingTwoThreads(benchmark::State& s) {
  two_threads<Ring>(s);
}
void BM_MutexDequeTwoThreads(benchmark::State& s) {
  two_threads<MutexQueue>(s);
}
void BM_RingPushLatency(benchmark::State& s) {
  push_latency<Ring>(s);
}
void BM_MutexDequePushLatency(benchmark::State& s) {
  push_latency<MutexQueue>(s);
}

/// The console output, plus the mutex+deque / ring ratio of each pair at the end.
/// With repetitions, the ratio is that of the medians.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        const std::string& name = r.run_name.function_name;
        time_[name].push_back(r.GetAdjustedRealTime());  // per iteration
        for (const auto& [counter, c] : r.counters)
          counters_[name][counter].push_back(c.value);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nmutex+deque / SpscRing (same run):\n");
    for (const char* pair : {"Single", "TwoThreads", "PushLatency"}) {
      const std::string ring = std::string("BM_Ring") + pair;
      const std::string peer = std::string("BM_MutexDeque") + pair;
      if (!time_.count(ring) || !time_.count(peer)) continue;
      std::printf("  %-12s time per item x%.2f", pair, median(time_[peer]) / median(time_[ring]));
      if (counters_[ring].count("p99_ns")) {
        std::printf("   push p99 x%.2f   push max x%.2f",
                    median(counters_[peer]["p99_ns"]) / median(counters_[ring]["p99_ns"]),
                    median(counters_[peer]["max_ns"]) / median(counters_[ring]["max_ns"]));
      }
      std::printf("\n");
    }
  }

 private:
  static double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
  std::map<std::string, std::vector<double>> time_;
  std::map<std::string, std::map<std::string, std::vector<double>>> counters_;
};

}  // namespace

BENCHMARK(BM_RingSingle);
BENCHMARK(BM_MutexDequeSingle);
// two threads on a shared 2-core machine are noisy: 5 repetitions, ratios of the medians
BENCHMARK(BM_RingTwoThreads)->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(5);
BENCHMARK(BM_MutexDequeTwoThreads)->Unit(benchmark::kMillisecond)->UseRealTime()->Repetitions(5);
BENCHMARK(BM_RingPushLatency)
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5);
BENCHMARK(BM_MutexDequePushLatency)
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
