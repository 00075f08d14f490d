// Hostile operators on the simulated device. For seeded force sequences (random, maximal, sign
// flipping every period, impulses, slow drift), on the PLANT: the drive's speed within
// safety.speed_limit plus what the drive and the push add in the detection time, the handle
// inside the virtual bounds with their tolerance; on the command: the jerk of v_d never above
// its cap (acceleration.jerk_limit in normal operation, safety.stop_jerk in a stop or
// hands-off), |v_d| <= v_sat, the reference inside the bounds, the current finite and within
// its limit.
//
// CI runs IAD_HOSTILE_CASES (default 2000) sequences of 0.5 s; the documented larger run:
//   IAD_HOSTILE_CASES=10000 build/tests/sim/sim_hostile_tests
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"
#include "shipped_config.hpp"

namespace {

int cases() {
  const char* env = std::getenv("IAD_HOSTILE_CASES");
  return env != nullptr ? std::max(1, std::atoi(env)) : 2000;
}

std::vector<iad::Vec<4>> sequence(int kind, std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<iad::Vec<4>> f(n, iad::Vec<4>::Zero());
  const iad::Vec<4> scale(400.0, 400.0, 400.0, 40.0);
  iad::Vec<4> drift = iad::Vec<4>::Zero(), dir;
  for (int i = 0; i < 4; ++i)
    dir[i] = u(rng) > 0 ? 1.0 : -1.0;
  for (std::size_t k = 0; k < n; ++k) {
    for (int i = 0; i < 4; ++i) {
      switch (kind) {
        case 0:
          f[k][i] = scale[i] * u(rng);
          break;  // random
        case 1:
          f[k][i] = scale[i] * dir[i];
          break;  // maximal
        case 2:
          f[k][i] = scale[i] * ((k % 2) != 0u ? 1.0 : -1.0);
          break;  // sign flips
        case 3:
          f[k][i] = u(rng) > 0.98 ? 5.0 * scale[i] * u(rng) : 0.0;
          break;  // impulses
        default:  // slow drift
          drift[i] += 0.5 * scale[i] * u(rng) * 0.002;
          f[k][i] = std::clamp(drift[i], -scale[i], scale[i]);
      }
    }
  }
  return f;
}

}  // namespace

TEST(HostileOperators, LimitsHoldForEverySequence) {
  auto cfg = iad::test::shipped_config();
  auto& p = cfg.controller;
  p.virtual_limits.enabled = true;
  std::mt19937_64 rng(20121114);
  const int n_cases = cases();
  const std::size_t n = 250;  // 0.5 s
  int latched = 0;
  double jerk_max = 0.0;  // the largest jerk of v_d over its cap
  for (int c = 0; c < n_cases; ++c) {
    iad::sim::RunOptions o;
    o.scenario = "replay";
    o.seed = static_cast<std::uint64_t>(c);
    o.replay_force = sequence(c % 5, rng, n);
    const auto rec = iad::sim::run_scenario(*cfg.simulation, p, o);
    ASSERT_TRUE(rec) << rec.error().message;
    const auto& mode = *rec->column("safety_mode");
    for (int i = 0; i < 4; ++i) {
      const std::string a(iad::kIadAxisNames[static_cast<std::size_t>(i)]);
      const auto& vd = *rec->column(a + "_velocity_desired");
      const auto& ad = *rec->column(a + "_acceleration_desired");
      const auto& xr = *rec->column(a + "_position_reference");
      const auto& u = *rec->column(a + "_command");
      const auto& v = *rec->column(a + "_drive_velocity");
      const auto& xs = *rec->column(a + "_structure_position");
      const auto& stop = *rec->column(a + "_stop");
      const auto& plant = cfg.simulation->device.plant.axes[static_cast<std::size_t>(i)];
      const double a_dev =
          (p.drive.force_constant[i] * p.drive.current_max[i] + 5.0 * 400.0) / plant.mass +
          plant.gravity;
      const double v_limit = p.safety.speed_limit[i] + a_dev * 3 * p.period;
      const double tol = p.safety.bound_tolerance[i];
      for (std::size_t k = 0; k < vd.size(); ++k) {
        ASSERT_LE(std::fabs(v[k]), v_limit) << "case " << c << " " << a << " k " << k;
        ASSERT_GE(xs[k], p.virtual_limits.lower[i] - tol) << "case " << c << " " << a;
        ASSERT_LE(xs[k], p.virtual_limits.upper[i] + tol) << "case " << c << " " << a;
        ASSERT_LE(std::fabs(vd[k]), p.saturation.limit[i] + 1e-12) << "case " << c << " " << a;
        ASSERT_GE(xr[k], p.virtual_limits.lower[i] + p.virtual_limits.margin[i] - 1e-9);
        ASSERT_LE(xr[k], p.virtual_limits.upper[i] - p.virtual_limits.margin[i] + 1e-9);
        ASSERT_TRUE(std::isfinite(u[k])) << "case " << c << " " << a;
        ASSERT_LE(std::fabs(u[k]), p.drive.current_max[i] + 1e-12) << "case " << c << " " << a;
        if (k == 0) continue;
        const double hands_off = static_cast<double>(iad::SafetyMode::HandsOff);
        const bool stopping = stop[k] != 0.0 || stop[k - 1] != 0.0 || mode[k] == hands_off ||
                              mode[k - 1] == hands_off;
        const double cap = stopping ? p.safety.stop_jerk[i] : p.jerk.jerk_limit[i];
        const double jerk = std::fabs(ad[k] - ad[k - 1]) / p.period;
        jerk_max = std::max(jerk_max, jerk / cap);
        ASSERT_LE(jerk, cap * (1.0 + 1e-9) + 1e-9) << "case " << c << " " << a << " k " << k;
      }
    }
    if (rec->column("safety_mode")->back() >= 2.0) ++latched;
  }
  RecordProperty("cases", n_cases);
  RecordProperty("latched", latched);
  std::printf(
      "hostile operators: %d sequences, %d ended holding or stopped, largest jerk %.3f "
      "of its cap\n",
      n_cases, latched, jerk_max);
}
