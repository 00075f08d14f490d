// One period of the simulated device (read, write, advance: all four axes, substeps included)
// on MuJoCo beside the project's plant, in the same run; counter x_real_time = simulated
// seconds per wall-clock second. Arg: MuJoCo substeps per 2 ms period (the tests accept 4).
//   build/benchmarks/mujoco/mujoco_benchmark
#include <benchmark/benchmark.h>

#include <cmath>

#include "iad/mujoco/mujoco_plant.hpp"
#include "iad/sim/scenario.hpp"
#include "iad/sim/simulated_device.hpp"

namespace {

using iad::CommandFrame;
using iad::Vec;
using iad::sim::SimParams;
using iad::sim::SimulatedDevice;

Vec<4> operator_force(double t) {
  return Vec<4>(40.0 * std::sin(2.0 * 3.141592653589793 * 0.25 * t),
                30.0 * std::cos(2.0 * 3.141592653589793 * 0.2 * t), 0.0, 0.0);
}

void period(benchmark::State& state, SimulatedDevice& dev) {
  CommandFrame<4> cmd;
  cmd.current = Vec<4>(
      5.0, -3.0, dev.engine() ? dev.engine()->hold_current(2) : dev.axis(2).hold_current(), 1.0);
  for (auto _ : state) {
    dev.apply_operator_force(operator_force(dev.time()));
    benchmark::DoNotOptimize(dev.read());
    dev.write(cmd);
    dev.advance();
  }
  state.counters["x_real_time"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * dev.period(), benchmark::Counter::kIsRate);
}

void BM_ProjectPlantPeriod(benchmark::State& state) {
  const SimParams sim;
  auto dev = SimulatedDevice::create(sim.device, 1);
  period(state, *dev);
}
BENCHMARK(BM_ProjectPlantPeriod);

void BM_MujocoPeriod(benchmark::State& state) {
  const SimParams sim;
  auto dev = SimulatedDevice::create(sim.device, 1,
                                     iad::mujoco::engine_factory(static_cast<int>(state.range(0))));
  if (!dev) {
    state.SkipWithError(dev.error().message.c_str());
    return;
  }
  period(state, *dev);
}
BENCHMARK(BM_MujocoPeriod)->Arg(2)->Arg(4)->Arg(10)->Arg(20);

}  // namespace

BENCHMARK_MAIN();
