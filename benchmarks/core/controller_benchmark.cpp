// Controller<4>::step with every stage and every safety function on, PID and computed torque.
//   build/benchmarks/core/core_benchmark
// The device is ideal: it is where the controller puts it (position = x_ref, velocity = v_d),
// so the step runs its normal path, not a stop. benchmarks/core/compare_step.sh builds this
// file against an earlier commit too (IAD_BENCH_BASELINE: the API before the safety
// functions) and runs both in one session, beside the instruction counts under callgrind.
// BM_Step*: ns per step (Google Benchmark's mean over many steps).
// BM_Latency*: each step timed alone with steady_clock; counters p50_ns, p99_ns, max_ns are the
// step's own time (the clock-pair overhead, measured in the same run, is subtracted and shown
// as clock_ns).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "step_loop.hpp"

namespace {

using iad_bench::forces;
using iad_bench::Loop;

void step_benchmark(benchmark::State& state, iad::ControllerType type) {
  Loop loop(type);
  iad_bench::step_loop(state, loop);
}

void latency_benchmark(benchmark::State& state, iad::ControllerType type) {
  using clock = std::chrono::steady_clock;
  const auto in = forces(100000);
  std::vector<double> ns(in.size());
  std::vector<double> overhead(10000);
  for (auto _ : state) {
    for (auto& o : overhead) {
      const auto a = clock::now();
      const auto b = clock::now();
      o = std::chrono::duration<double, std::nano>(b - a).count();
    }
    Loop loop(type);
    for (std::size_t k = 0; k < in.size(); ++k) {
      const auto a = clock::now();
      auto out = loop.step(in[k]);
      benchmark::DoNotOptimize(out);
      const auto b = clock::now();
      ns[k] = std::chrono::duration<double, std::nano>(b - a).count();
    }
  }
  std::sort(overhead.begin(), overhead.end());
  const double clock_ns = overhead[overhead.size() / 2];
  std::sort(ns.begin(), ns.end());
  const auto pct = [&](double q) {
    return ns[static_cast<std::size_t>(q * static_cast<double>(ns.size() - 1))] - clock_ns;
  };
  state.counters["p50_ns"] = pct(0.5);
  state.counters["p99_ns"] = pct(0.99);
  state.counters["max_ns"] = ns.back() - clock_ns;
  state.counters["clock_ns"] = clock_ns;
}

}  // namespace

BENCHMARK_CAPTURE(step_benchmark, Pid, iad::ControllerType::Pid);
BENCHMARK_CAPTURE(step_benchmark, ComputedTorque, iad::ControllerType::ComputedTorque);
BENCHMARK_CAPTURE(latency_benchmark, Pid, iad::ControllerType::Pid)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(latency_benchmark, ComputedTorque, iad::ControllerType::ComputedTorque)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
