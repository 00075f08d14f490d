// One control period of the simulated IAD (controller + device with its substeps), and the
// real-time factor of the full 4-axis closed loop.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "iad/core/controller.hpp"
#include "iad/sim/scenario.hpp"
#include "iad/sim/simulated_device.hpp"

namespace {

using iad::CommandFrame;
using iad::Controller;
using iad::ControllerType;
using iad::Vec;
using iad::sim::SimParams;
using iad::sim::SimulatedDevice;

// a back-and-forth force on x and y, the typical state of an interactive run
Vec<4> operator_force(double t) {
  return Vec<4>(40.0 * std::sin(2.0 * 3.141592653589793 * 0.25 * t),
                30.0 * std::cos(2.0 * 3.141592653589793 * 0.2 * t), 0.0, 0.0);
}

void BM_ControlPeriod(benchmark::State& state) {
  const auto type = static_cast<ControllerType>(state.range(0));
  const SimParams sim;
  auto dev = SimulatedDevice::create(sim.device, 1);
  auto ctl = Controller<4>::create(iad::sim::matched_controller_params(sim.device, type));
  if (!dev || !ctl) {
    state.SkipWithError("cannot build the simulation");
    return;
  }
  auto period = [&] {
    dev->apply_operator_force(operator_force(dev->time()));
    const CommandFrame<4> cmd = ctl->step(dev->read());
    dev->write(cmd);
    dev->advance();
  };
  // warm up to a moving state (2 s)
  for (int k = 0; k < 1000; ++k)
    period();

  std::vector<double> ns;
  ns.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    period();
    const auto t1 = std::chrono::steady_clock::now();
    if (ns.size() < ns.capacity()) {
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
    benchmark::DoNotOptimize(dev->state().axes[0].drive_position);
  }
  std::sort(ns.begin(), ns.end());
  if (!ns.empty()) {
    state.counters["p99_ns"] =
        ns[static_cast<std::size_t>(0.99 * static_cast<double>(ns.size() - 1))];
    state.counters["max_ns"] = ns.back();
  }
  state.SetLabel(iad::to_string(type));
}
BENCHMARK(BM_ControlPeriod)
    ->Arg(static_cast<int>(ControllerType::Pid))
    ->Arg(static_cast<int>(ControllerType::ComputedTorque));

// the device alone: 4 axes x 20 substeps, sensors and delay line
void BM_DeviceAdvance(benchmark::State& state) {
  const SimParams sim;
  auto dev = SimulatedDevice::create(sim.device, 1);
  CommandFrame<4> cmd;
  cmd.current = Vec<4>(5.0, -3.0, dev->axis(2).hold_current(), 1.0);
  for (auto _ : state) {
    dev->apply_operator_force(operator_force(dev->time()));
    benchmark::DoNotOptimize(dev->read());
    dev->write(cmd);
    dev->advance();
  }
}
BENCHMARK(BM_DeviceAdvance);

// simulated seconds per wall-clock second of a whole scenario run (recording included)
void BM_RealTimeFactor(benchmark::State& state) {
  const SimParams sim;
  iad::sim::RunOptions o;
  o.scenario = "back-and-forth-x";
  o.seconds = 20.0;
  const auto cp = iad::sim::matched_controller_params(sim.device, ControllerType::ComputedTorque);
  double simulated = 0.0;
  for (auto _ : state) {
    auto r = iad::sim::run_scenario(sim, cp, o);
    benchmark::DoNotOptimize(r.has_value());
    simulated += *o.seconds;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RealTimeFactor)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
