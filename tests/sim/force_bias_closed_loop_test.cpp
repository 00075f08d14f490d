// The force sensor as it is, on the simulated device with the shipped config (tests/mujoco
// builds this file again for the MuJoCo device), judged on the plant's drive positions:
//  - a power-up offset of 10 N (θ 1 N·m) on every axis at once, nobody at the handle: with the
//    tare (ForceBias) every axis moves <= 5 mm in 60 s; without it x runs away (the contrast
//    that shows the test can fail); the same for the sensors' seeded random offset;
//  - a thermal drift of 3 N/min (θ 0.3 N·m/min) for 10 min after the tare, the enabling input
//    held and no hand: with the bias tracking every axis moves <= 20 mm (θ <= 0.02 rad) and
//    no fault latches; without it the standstill monitor latches (the contrast);
//  - a push during the tare: the tare is refused (force-invalid latched) and nothing moves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"
#include "shipped_config.hpp"
#ifdef IAD_ENGINE_MUJOCO
#include "iad/mujoco/mujoco_plant.hpp"
#endif

namespace {

using iad::Vec;

constexpr double kT = 0.002;
constexpr int kTareSamples = 100;  // 0.2 s
constexpr const char* kAxes[] = {"x", "y", "z", "theta"};

/// The shipped controller with the tare and (optionally) the bias tracking on.
iad::ControllerParams<4> with_bias(bool tare, bool track) {
  iad::ControllerParams<4> p = iad::test::shipped_config().controller;
  p.force.tare_samples = tare ? kTareSamples : 0;
  if (track) p.force.drift_rate_max = Vec<4>(0.05, 0.05, 0.05, 0.005);  // 3 N/min
  return p;
}

struct Sensor {
  Vec<4> offset{Vec<4>::Zero()};      // b at power-up [N, N·m]
  Vec<4> offset_max{Vec<4>::Zero()};  // the seeded power-up offset's range [N, N·m]
  Vec<4> drift_rate{Vec<4>::Zero()};  // [N/s, N·m/s]
};

iad::sim::Recording run(const iad::ControllerParams<4>& p, const Sensor& s,
                        std::vector<Vec<4>> force, std::uint64_t seed = 5) {
  iad::sim::SimParams sim = *iad::test::shipped_config().simulation;
  for (int i = 0; i < 4; ++i) {
    auto& a = sim.device.sensors.axes[static_cast<std::size_t>(i)];
    a.force_bias = s.offset[i];
    a.force_offset_max = s.offset_max[i];
    a.force_drift_rate = s.drift_rate[i];
  }
  iad::sim::RunOptions o;
  o.scenario = "replay";
  o.seed = seed;
  o.replay_force = std::move(force);
#ifdef IAD_ENGINE_MUJOCO
  o.engine = iad::mujoco::engine_factory();
#endif
  auto r = iad::sim::run_scenario(sim, p, o);
  EXPECT_TRUE(r) << r.error().message;
  return r ? *r : iad::sim::Recording{};
}

using iad::test::column;

/// The largest excursion of each axis's drive from where it started.
Vec<4> excursion(const iad::sim::Recording& r) {
  Vec<4> e = Vec<4>::Zero();
  for (int i = 0; i < 4; ++i) {
    const auto& x = column(r, std::string(kAxes[i]) + "_drive_position");
    if (x.empty()) continue;
    for (double v : x)
      e[i] = std::max(e[i], std::fabs(v - x.front()));
  }
  return e;
}

std::vector<Vec<4>> silence(double seconds) {
  return std::vector<Vec<4>>(static_cast<std::size_t>(std::llround(seconds / kT)), Vec<4>::Zero());
}

}  // namespace

TEST(SensorOffset, ATaredPowerUpOffsetMovesNoAxis) {
  Sensor s;
  s.offset = Vec<4>(10.0, -10.0, 10.0, 1.0);
  const auto tared = run(with_bias(true, true), s, silence(60.0));
  const Vec<4> e = excursion(tared);
  std::printf("10 N (1 N·m) at power-up, tared, 60 s: x %.2f y %.2f z %.2f mm, theta %.4f rad\n",
              1e3 * e[0], 1e3 * e[1], 1e3 * e[2], e[3]);
  for (int i = 0; i < 3; ++i)
    EXPECT_LE(e[i], 0.005) << kAxes[i];
  EXPECT_LE(e[3], 0.005) << "theta";
  const auto& latched = column(tared, "faults_latched");
  EXPECT_EQ(*std::max_element(latched.begin(), latched.end()), 0.0);

  // the contrast: without the tare, the admittance turns (10 - f_db)/c into x's speed
  const auto untared = run(with_bias(false, false), s, silence(10.0));
  const Vec<4> u = excursion(untared);
  std::printf("the same, no tare, 10 s: x %.3f m\n", u[0]);
  EXPECT_GT(u[0], 0.5);
}

TEST(SensorOffset, ARandomPowerUpOffsetOfEachSeedIsTaredAway) {
  // the simulated sensors' seeded power-up offset, up to 10 N (θ 1 N·m) on every axis
  Sensor s;
  s.offset_max = Vec<4>(10.0, 10.0, 10.0, 1.0);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto r = run(with_bias(true, true), s, silence(60.0), seed);
    const Vec<4> e = excursion(r);
    std::printf("seed %u, tared, 60 s: x %.2f y %.2f z %.2f mm, theta %.4f rad\n",
                static_cast<unsigned>(seed), 1e3 * e[0], 1e3 * e[1], 1e3 * e[2], e[3]);
    for (int i = 0; i < 4; ++i)
      EXPECT_LE(e[i], 0.005) << kAxes[i] << " seed " << seed;
    const auto& latched = column(r, "faults_latched");
    EXPECT_EQ(*std::max_element(latched.begin(), latched.end()), 0.0) << seed;
  }
}

TEST(SensorDrift, TenMinutesOfDriftWithNoHandMoveNoAxis) {
  Sensor s;
  s.drift_rate = Vec<4>(0.05, -0.05, 0.05, 0.005);  // 3 N/min, θ 0.3 N·m/min
  const auto r = run(with_bias(true, true), s, silence(600.0));
  const Vec<4> e = excursion(r);
  std::printf(
      "3 N/min (0.3 N·m/min) for 10 min, tracked: x %.2f y %.2f z %.2f mm, theta %.4f rad\n",
      1e3 * e[0], 1e3 * e[1], 1e3 * e[2], e[3]);
  for (int i = 0; i < 3; ++i)
    EXPECT_LE(e[i], 0.020) << kAxes[i];
  EXPECT_LE(e[3], 0.02) << "theta";

  const auto& latched = column(r, "faults_latched");
  EXPECT_EQ(*std::max_element(latched.begin(), latched.end()), 0.0);

  // the contrast: tared but not tracked, the drift reaches past the dead band: the device is
  // commanded to move while nobody is there, and the standstill monitor of the hands-off
  // state latches (a stop with nobody at the handle)
  const auto untracked = run(with_bias(true, false), s, silence(600.0));
  const auto& l = column(untracked, "faults_latched");
  const unsigned standstill = 1u << static_cast<unsigned>(iad::Fault::Standstill);
  ASSERT_FALSE(l.empty());
  const auto first = std::find_if(l.begin(), l.end(), [](double v) { return v != 0.0; });
  std::printf("the same, not tracked: faults latched %.0f after %.1f s\n", l.back(),
              kT * static_cast<double>(first - l.begin()));
  EXPECT_TRUE(static_cast<unsigned>(l.back()) & standstill);
}

TEST(SensorTare, APushDuringTheTareIsRefusedAndNothingMoves) {
  // 20 N on x from the first frame: the tare's mean beyond offset_max (10 N)
  std::vector<Vec<4>> push = silence(5.0);
  for (auto& f : push)
    f[0] = 20.0;
  const auto r = run(with_bias(true, true), Sensor{}, push);
  const auto& latched = column(r, "faults_latched");
  const unsigned bit = 1u << static_cast<unsigned>(iad::Fault::ForceInvalid);
  ASSERT_FALSE(latched.empty());
  EXPECT_TRUE(static_cast<unsigned>(latched.back()) & bit);
  const Vec<4> e = excursion(r);
  std::printf("20 N push during the tare: refused, x moved %.2f mm\n", 1e3 * e[0]);
  EXPECT_LE(e[0], 0.005);
}
