// Controller<4>::step with every stage enabled, PID and computed torque (issue 2 item 8).
//   build/benchmarks/core/core_benchmark
// BM_Step*: ns per step (Google Benchmark's mean over many steps).
// BM_Latency*: each step timed alone with steady_clock; counters p50_ns, p99_ns, max_ns are the
// step's own time (the clock-pair overhead, measured in the same run, is subtracted and shown
// as clock_ns).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "iad/core/controller.hpp"

namespace {

iad::ControllerParams<4> all_stages(iad::ControllerType type) {
  iad::ControllerParams<4> p;
  p.type = type;
  p.input.position_min = iad::Vec<4>(-0.2, -0.2, -0.2, -1.3);
  p.input.position_max = iad::Vec<4>(3.5, 2.35, 0.72, 1.3);
  p.force.deadband = iad::Vec<4>(1, 1, 1, 0.1);
  p.force.lowpass_hz.setConstant(20.0);
  p.admittance.mass = iad::Vec<4>(36, 36, 36, 3.6);
  p.admittance.damping = iad::Vec<4>(60, 60, 60, 6);
  p.saturation.limit = iad::Vec<4>(0.7, 0.7, 0.35, 1.0);
  p.saturation.delta = iad::Vec<4>(0.23, 0.23, 0.115, 0.33);
  p.acceleration.accel = iad::Vec<4>(2, 2, 2, 3);
  p.acceleration.decel = iad::Vec<4>(3, 3, 3, 4.5);
  p.virtual_limits.enabled = true;
  p.virtual_limits.lower = iad::Vec<4>(0, 0, 0, -1.047);
  p.virtual_limits.upper = iad::Vec<4>(3.3, 2.15, 0.52, 1.047);
  p.virtual_limits.margin = iad::Vec<4>(0.06, 0.06, 0.03, 0.05);
  p.virtual_limits.band = iad::Vec<4>(0.3, 0.3, 0.1, 0.3);
  p.pid.kp = iad::Vec<4>(50, 60, 20, 20);
  p.pid.gravity_feedforward = true;
  p.computed_torque.feedback_gain = iad::Vec<4>(40, 40, 16, 16);
  p.model.mass = iad::Vec<4>(507, 356, 150, 30);
  p.model.viscous = iad::Vec<4>(369, 32, 200, 10);
  p.model.coulomb = iad::Vec<4>(92, 71, 40, 5);
  p.model.gravity = iad::Vec<4>(0, 0, 9.81, 0);
  p.drive.force_constant = iad::Vec<4>(50, 50, 150, 10);
  p.drive.current_rate_max.setConstant(10000.0);
  return p;
}

/// Sensor frames of an operator pushing the device around mid-workspace (prepared up front).
std::vector<iad::SensorFrame<4>> frames(std::size_t n) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.4);
  std::vector<iad::SensorFrame<4>> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * 0.002;
    auto& f = out[k];
    f.time = t;
    for (int i = 0; i < 4; ++i) {
      f.force[i] = 60.0 * std::sin(2.0 * M_PI * 0.3 * t + i) + noise(rng);
      // mid-workspace, outside the virtual-limit bands (the common case)
      const double centre[] = {1.65, 1.075, 0.26, 0.0};
      const double stroke[] = {0.5, 0.4, 0.05, 0.3};
      f.position[i] = centre[i] + stroke[i] * std::sin(2.0 * M_PI * 0.3 * t + i);
    }
  }
  return out;
}

void step_benchmark(benchmark::State& state, iad::ControllerType type) {
  auto c = *iad::Controller<4>::create(all_stages(type));
  const auto in = frames(1 << 14);
  std::size_t k = 0;
  double time_offset = 0.0;
  for (auto _ : state) {
    iad::SensorFrame<4> f = in[k];
    f.time += time_offset;
    auto out = c.step(f);
    benchmark::DoNotOptimize(out);
    if (++k == in.size()) {
      k = 0;
      time_offset += static_cast<double>(in.size()) * 0.002;
    }
  }
}

void latency_benchmark(benchmark::State& state, iad::ControllerType type) {
  using clock = std::chrono::steady_clock;
  auto c = *iad::Controller<4>::create(all_stages(type));
  const auto in = frames(100000);
  std::vector<double> ns(in.size());
  std::vector<double> overhead(10000);
  for (auto _ : state) {
    for (auto& o : overhead) {
      const auto a = clock::now();
      const auto b = clock::now();
      o = std::chrono::duration<double, std::nano>(b - a).count();
    }
    c.reset();
    for (std::size_t k = 0; k < in.size(); ++k) {
      const auto a = clock::now();
      auto out = c.step(in[k]);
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
