#pragma once
// Google Benchmark's loop over the step fixture (step_fixture.hpp): 1000 steps of warm-up (the
// controller enabled, the device moving), then one step per iteration under the operator's
// forces. Shared by controller_benchmark.cpp, payload_estimation_benchmark.cpp and
// variable_admittance_benchmark.cpp.
#include <benchmark/benchmark.h>

#include "step_fixture.hpp"

namespace iad_bench {

inline void step_loop(benchmark::State& state, Loop& loop) {
  const auto in = forces(1 << 14);
  for (std::size_t j = 0; j < 1000; ++j)
    benchmark::DoNotOptimize(loop.step(in[j]));
  std::size_t k = 0;
  for (auto _ : state) {
    auto out = loop.step(in[k]);
    benchmark::DoNotOptimize(out);
    if (++k == in.size()) k = 0;
  }
}

}  // namespace iad_bench
