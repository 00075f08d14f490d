// JerkLimiter<4>::step in steady state (part of core_benchmark):
//   build/benchmarks/core/core_benchmark --benchmark_filter=JerkLimiter
// The target of each axis is a sine, a new value every period, of amplitude A (the argument, in
// cm/s) at 0.49, 0.98, 1.46 and 1.95 Hz: with A = 0.3 m/s its jerk (up to 45 m/s³) and
// acceleration (up to 3.7 m/s²) exceed the cap of 40 m/s³ and the interval [-3, 2] m/s² part of
// the time (counter limited_pct: 43 %), with A = 0.5 m/s most of the time (69 %), as in
// Ruckig's velocity-interface benchmark. Velocity bounds ±0.7 m/s.
// ns_per_axis: the mean time of one step divided by 4. BM_JerkLimiterLatency: each step timed
// alone with steady_clock; p50_ns, p99_ns, max_ns per step with the clock-pair overhead
// (clock_ns, measured in the same run) subtracted.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "iad/core/jerk_limiter.hpp"

namespace {

constexpr double kT = 0.002;
constexpr std::size_t kSamples = 4096;  // one common period of the four sines (8.192 s)

iad::JerkLimiter<4> make_limiter() {
  iad::JerkLimiterParams<4> p;
  p.jerk_limit.setConstant(40.0);
  return *iad::JerkLimiter<4>::create(p, kT);
}

std::vector<iad::Vec<4>> targets(double amplitude) {
  std::vector<iad::Vec<4>> out(kSamples);
  const double cycle = static_cast<double>(kSamples) * kT;
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = static_cast<double>(k) * kT;
    for (int i = 0; i < 4; ++i)
      out[k][i] = amplitude * std::sin(2.0 * std::numbers::pi * 4.0 * (i + 1) / cycle * t + i);
  }
  return out;
}

iad::JerkLimiter<4>::Input bounded_input(const iad::JerkLimiter<4>& lim) {
  auto in = lim.make_input(iad::Vec<4>::Zero());
  in.accel_lo.setConstant(-3.0);
  in.accel_hi.setConstant(2.0);
  in.velocity_lo.setConstant(-0.7);
  in.velocity_hi.setConstant(0.7);
  return in;
}

void BM_JerkLimiterStep(benchmark::State& state) {
  auto lim = make_limiter();
  const auto target = targets(0.01 * static_cast<double>(state.range(0)));
  auto in = bounded_input(lim);
  // warm up over one full cycle of the targets
  for (std::size_t k = 0; k < kSamples; ++k) {
    in.target = target[k];
    benchmark::DoNotOptimize(lim.step(in));
  }
  std::size_t k = 0, limited = 0, steps = 0;
  for (auto _ : state) {
    in.target = target[k];
    const auto out = lim.step(in);
    benchmark::DoNotOptimize(out);
    limited += static_cast<std::size_t>(std::popcount(out.flags.limited.bits));
    ++steps;
    if (++k == kSamples) k = 0;
  }
  state.counters["ns_per_axis"] =
      benchmark::Counter(4.0 * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["limited_pct"] =
      100.0 * static_cast<double>(limited) / (4.0 * static_cast<double>(steps));
}

void BM_JerkLimiterLatency(benchmark::State& state) {
  using clock = std::chrono::steady_clock;
  auto lim = make_limiter();
  const auto target = targets(0.01 * static_cast<double>(state.range(0)));
  auto in = bounded_input(lim);
  const std::size_t n = 25 * kSamples;
  std::vector<double> ns(n);
  std::vector<double> overhead(10000);
  for (auto _ : state) {
    for (auto& o : overhead) {
      const auto a = clock::now();
      const auto b = clock::now();
      o = std::chrono::duration<double, std::nano>(b - a).count();
    }
    for (std::size_t k = 0; k < n; ++k) {
      in.target = target[k % kSamples];
      const auto a = clock::now();
      auto out = lim.step(in);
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

BENCHMARK(BM_JerkLimiterStep)->Arg(30)->Arg(50);
BENCHMARK(BM_JerkLimiterLatency)->Arg(30)->Iterations(3)->Unit(benchmark::kMillisecond);
