// Benchmarks of iad::ident over 10^6 samples: zero-phase FIR (centred and filtfilt), batch least
// squares, RLS and AML, and identify_axis. benchmarks/ident/peers.py compares them with numpy
// and scipy on the same sizes.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "iad/ident/excitation.hpp"
#include "iad/ident/identify.hpp"
#include "iad/ident/least_squares.hpp"
#include "iad/ident/recursive.hpp"
#include "iad/ident/signal.hpp"

namespace {

constexpr int kSamples = 1'000'000;
constexpr double kT = 0.002;

// a deterministic test signal of n samples (the same formula as peers.py)
std::vector<double> test_signal(int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = k * kT;
    x[static_cast<std::size_t>(k)] = 0.3 * std::sin(2 * M_PI * 0.7 * t) +
                                     0.05 * std::sin(2 * M_PI * 23.0 * t + 1.0) +
                                     0.01 * std::sin(2 * M_PI * 97.0 * t);
  }
  return x;
}

iad::ident::Regressor test_regressor(int n, Eigen::VectorXd& y) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  iad::ident::Regressor phi(n, 3);
  y.resize(n);
  for (int k = 0; k < n; ++k) {
    phi.row(k) = iad::ident::axis_regressor(g(rng), g(rng)).transpose();
    y[k] = phi.row(k).dot(iad::Vec<3>(10.0, 7.0, 1.8)) + 0.1 * g(rng);
  }
  return phi;
}

void BM_FilterCentred(benchmark::State& state) {
  const auto h = *iad::ident::fir_lowpass(251, 10.0, kT);
  const auto x = test_signal(kSamples);
  for (auto _ : state)
    benchmark::DoNotOptimize(iad::ident::filter_centred(h, x));
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_FilterCentred)->Unit(benchmark::kMillisecond);

void BM_Filtfilt(benchmark::State& state) {
  const auto h = *iad::ident::fir_lowpass(251, 10.0, kT);
  const auto x = test_signal(kSamples);
  for (auto _ : state)
    benchmark::DoNotOptimize(iad::ident::filtfilt(h, x));
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_Filtfilt)->Unit(benchmark::kMillisecond);

void BM_LeastSquares(benchmark::State& state) {
  Eigen::VectorXd y;
  const auto phi = test_regressor(kSamples, y);
  for (auto _ : state)
    benchmark::DoNotOptimize(iad::ident::least_squares(phi, y));
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_LeastSquares)->Unit(benchmark::kMillisecond);

template <class Estimator>
void run_recursive(benchmark::State& state, Estimator est) {
  Eigen::VectorXd y;
  const auto phi = test_regressor(kSamples, y);
  for (auto _ : state) {
    est.reset_covariance();
    for (int k = 0; k < kSamples; ++k) {
      benchmark::DoNotOptimize(est.update(phi.row(k).transpose(), y[k]));
    }
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}

void BM_Rls(benchmark::State& state) {
  run_recursive(state, *iad::ident::Rls<3>::create({}));
}
BENCHMARK(BM_Rls)->Unit(benchmark::kMillisecond);

void BM_Aml(benchmark::State& state) {
  run_recursive(state, *iad::ident::Aml<3, 2>::create({}));
}
BENCHMARK(BM_Aml)->Unit(benchmark::kMillisecond);

// latency of one online update (the control-loop use): mean, p99 and worst case per update,
// each timed with steady_clock (the clock read, ~20 ns, is included)
template <class Estimator>
void latency(benchmark::State& state, Estimator est) {
  Eigen::VectorXd y;
  const int n = 100000;
  const auto phi = test_regressor(n, y);
  std::vector<double> ns(static_cast<std::size_t>(n));
  for (auto _ : state) {
    for (int k = 0; k < n; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(est.update(phi.row(k).transpose(), y[k]));
      const auto t1 = std::chrono::steady_clock::now();
      ns[static_cast<std::size_t>(k)] = std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
  }
  std::sort(ns.begin(), ns.end());
  state.counters["p99_ns"] = ns[static_cast<std::size_t>(0.99 * n)];
  state.counters["max_ns"] = ns.back();
}
void BM_RlsUpdateLatency(benchmark::State& state) {
  latency(state, *iad::ident::Rls<3>::create({0.999, 1e4, 1e-12}));
}
BENCHMARK(BM_RlsUpdateLatency)->Iterations(1)->Unit(benchmark::kMillisecond);
void BM_AmlUpdateLatency(benchmark::State& state) {
  latency(state, *iad::ident::Aml<3, 2>::create({0.999, 1e4, 1e-12}));
}
BENCHMARK(BM_AmlUpdateLatency)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_IdentifyAxis(benchmark::State& state) {
  iad::ident::MultisineParams ms;
  ms.duration = kSamples * kT;
  const auto sig = *iad::ident::Multisine::create(ms);
  std::vector<double> t(kSamples), x(kSamples), u(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const auto r = sig.at(k * kT);
    const auto i = static_cast<std::size_t>(k);
    t[i] = k * kT;
    x[i] = r.x;
    u[i] = 10.14 * r.xdd + 7.38 * r.xd + 1.84 * iad::sign(r.xd);
  }
  iad::ident::IdentifyOptions o;
  o.method = static_cast<iad::ident::Method>(state.range(0));
  o.current_max = 0.0;
  for (auto _ : state)
    benchmark::DoNotOptimize(iad::ident::identify_axis(t, x, u, o));
  state.SetItemsProcessed(state.iterations() * kSamples);
  state.SetLabel(iad::ident::to_string(o.method));
}
BENCHMARK(BM_IdentifyAxis)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
