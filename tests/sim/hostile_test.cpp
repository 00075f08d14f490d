// Issue 6 item 4: hostile operators on the simulated device. For seeded force sequences
// (random, maximal, sign flipping every period, impulses, slow drift): |v_d| <= v_sat, the
// desired acceleration within the deceleration limit, the reference inside the virtual bounds,
// and the command finite and within the current limit.
//
// CI runs IAD_HOSTILE_CASES (default 2000) sequences of 0.5 s; the documented larger run:
//   IAD_HOSTILE_CASES=10000 build/tests/sim/sim_hostile_tests
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"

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
  auto cfg = iad::io::load_config(std::string(IAD_SOURCE_DIR) + "/configs/iad4.yaml");
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto& p = cfg->controller;
  p.virtual_limits.enabled = true;
  std::mt19937_64 rng(20121114);
  const int n_cases = cases();
  const std::size_t n = 250;  // 0.5 s
  int latched = 0;
  for (int c = 0; c < n_cases; ++c) {
    iad::sim::RunOptions o;
    o.scenario = "replay";
    o.seed = static_cast<std::uint64_t>(c);
    o.replay_force = sequence(c % 5, rng, n);
    const auto rec = iad::sim::run_scenario(*cfg->simulation, p, o);
    ASSERT_TRUE(rec) << rec.error().message;
    for (int i = 0; i < 4; ++i) {
      const std::string a(iad::kIadAxisNames[static_cast<std::size_t>(i)]);
      const auto& vd = *rec->column(a + "_velocity_desired");
      const auto& ad = *rec->column(a + "_acceleration_desired");
      const auto& xr = *rec->column(a + "_position_reference");
      const auto& u = *rec->column(a + "_command");
      for (std::size_t k = 0; k < vd.size(); ++k) {
        ASSERT_LE(std::fabs(vd[k]), p.saturation.limit[i] + 1e-12) << "case " << c << " " << a;
        ASSERT_LE(std::fabs(ad[k]), p.acceleration.decel[i] + 1e-9) << "case " << c << " " << a;
        ASSERT_GE(xr[k], p.virtual_limits.lower[i] + p.virtual_limits.margin[i] - 1e-9);
        ASSERT_LE(xr[k], p.virtual_limits.upper[i] - p.virtual_limits.margin[i] + 1e-9);
        ASSERT_TRUE(std::isfinite(u[k])) << "case " << c << " " << a;
        ASSERT_LE(std::fabs(u[k]), p.drive.current_max[i] + 1e-12) << "case " << c << " " << a;
      }
    }
    if (rec->column("safety_mode")->back() >= 2.0) ++latched;
  }
  RecordProperty("cases", n_cases);
  RecordProperty("latched", latched);
  std::printf("hostile operators: %d sequences, %d ended holding or stopped\n", n_cases, latched);
}
