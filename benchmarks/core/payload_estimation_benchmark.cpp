// PayloadEstimator::step alone, and Controller<4>::step with the payload estimate off and on, in
// one run (part of core_benchmark):
//   build/benchmarks/core/core_benchmark --benchmark_filter=Payload
// BM_PayloadEstimatorStep: z's balance with 60 kg while z moves as a 0.3 Hz sine of 0.2 m/s
// (a new sample every period, current noise 0.05 A), every sample used.
// BM_ControllerStepPayloadEstimation/0 and /1: step_fixture.hpp's controller (every stage, every
// safety function, computed torque) on the ideal device, the estimate off (0) and on (1).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "iad/core/payload_estimator.hpp"
#include "step_loop.hpp"

namespace {

constexpr double kT = 0.002;

void BM_PayloadEstimatorStep(benchmark::State& state) {
  auto e = *iad::PayloadEstimator::create(iad::PayloadEstimatorParams{}, kT, 0.0);
  const std::size_t n = 1 << 14;
  std::vector<iad::PayloadSample> s(n);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (std::size_t k = 0; k < n; ++k) {
    const double w = 2.0 * std::numbers::pi * 0.3, t = static_cast<double>(k) * kT;
    iad::PayloadSample& p = s[k];
    p.velocity = 0.2 * std::sin(w * t);
    p.acceleration = 0.2 * w * std::cos(w * t);
    p.force_constant = 200.0;
    p.mass = 150.0;
    p.gravity = 9.81;
    p.friction = 60.0 * std::tanh(100.0 * p.velocity) + 300.0 * p.velocity;
    p.current = ((150.0 + 60.0) * (p.acceleration + 9.81) + p.friction) / 200.0 + noise(rng);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    e.step(s[k], true);
    benchmark::DoNotOptimize(e.estimate());
    if (++k == n) k = 0;
  }
  state.counters["estimate_kg"] = e.estimate();
}

void BM_ControllerStepPayloadEstimation(benchmark::State& state) {
  auto p = iad_bench::all_stages(iad::ControllerType::ComputedTorque);
  p.payload_estimation.enabled = state.range(0) != 0;
  iad_bench::Loop loop(p);
  iad_bench::step_loop(state, loop);
}

}  // namespace

BENCHMARK(BM_PayloadEstimatorStep);
BENCHMARK(BM_ControllerStepPayloadEstimation)->Arg(0)->Arg(1);
