// VariableAdmittance<4>::step in steady state, and Controller<4>::step with it off and on, in
// one run (part of core_benchmark):
//   build/benchmarks/core/core_benchmark --benchmark_filter=VariableAdmittance
// BM_VariableAdmittanceStep: the stage alone; the admittance velocity of each axis is a sine
// of 0.5 m/s (a new value every period, 0.3 Hz, phases apart), so the axes speed up, slow down
// and cross the deadband; counters ns_per_axis (the mean step / 4) and rate_limited_pct.
// BM_ControllerStepVariableAdmittance/0 and /1: step_fixture.hpp's controller (every stage,
// every safety function, computed torque) on the ideal device, the stage off (0) and on (1).
#include <benchmark/benchmark.h>

#include <bit>
#include <cmath>
#include <numbers>
#include <vector>

#include "iad/core/paper_params.hpp"
#include "iad/core/variable_admittance.hpp"
#include "step_loop.hpp"

namespace {

constexpr double kT = 0.002;

void BM_VariableAdmittanceStep(benchmark::State& state) {
  iad::VariableAdmittanceParams<4> p;
  p.enabled = true;
  auto va = *iad::VariableAdmittance<4>::create(p, iad::Vec<4>::Constant(60.0), kT);
  const std::size_t n = 1 << 14;
  std::vector<iad::Vec<4>> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (int i = 0; i < 4; ++i)
      v[k][i] = 0.5 * std::sin(2.0 * std::numbers::pi * 0.3 * static_cast<double>(k) * kT + i);
  }
  for (std::size_t k = 0; k < 1000; ++k)
    benchmark::DoNotOptimize(va.step(v[k]));  // warm up
  std::size_t k = 0, limited = 0, steps = 0;
  for (auto _ : state) {
    const auto out = va.step(v[k]);
    benchmark::DoNotOptimize(out);
    limited += static_cast<std::size_t>(std::popcount(out.rate_limited.bits));
    ++steps;
    if (++k == n) k = 0;
  }
  state.counters["ns_per_axis"] =
      benchmark::Counter(4.0 * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rate_limited_pct"] =
      100.0 * static_cast<double>(limited) / (4.0 * static_cast<double>(steps));
}

void BM_ControllerStepVariableAdmittance(benchmark::State& state) {
  auto p = iad_bench::all_stages(iad::ControllerType::ComputedTorque);
  // configs/iad4.yaml's settings (theta's are a tenth of x's, as its admittance)
  p.variable_admittance = iad::paper_controller_params().variable_admittance;
  p.variable_admittance.enabled = state.range(0) != 0;
  iad_bench::Loop loop(p);
  iad_bench::step_loop(state, loop);
}

}  // namespace

BENCHMARK(BM_VariableAdmittanceStep);
BENCHMARK(BM_ControllerStepVariableAdmittance)->Arg(0)->Arg(1);
