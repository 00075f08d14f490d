// SimulatedDevice: sensors, drives' delay line, determinism, real-time rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "iad/sim/simulated_device.hpp"
#include "no_alloc.hpp"

namespace iad::sim {
namespace {

SimulatedDevice make(const SimulatedDeviceParams& p, std::uint64_t seed = 7) {
  auto d = SimulatedDevice::create(p, seed);
  EXPECT_TRUE(d.has_value()) << (d ? "" : d.error().message);
  return std::move(*d);
}

CommandFrame<4> command(const Vec<4>& current) {
  CommandFrame<4> c;
  c.current = current;
  return c;
}

TEST(SimulatedDevice, EncoderReadsTheDrivePositionQuantisedDown) {
  SimulatedDeviceParams p;
  SimulatedDevice dev = make(p);
  dev.write(command(Vec<4>(8.0, -6.0, dev.axis(2).hold_current() + 2.0, 3.0)));
  for (int k = 0; k < 400; ++k) {
    dev.advance(Vec<4>::Zero());
    const SensorFrame<4> f = dev.read();
    const PlantState s = dev.state();
    for (int i = 0; i < 4; ++i) {
      const double q = p.sensors.axes[static_cast<std::size_t>(i)].encoder_resolution;
      const double x1 = s.axes[static_cast<std::size_t>(i)].drive_position;
      EXPECT_LE(f.position[i], x1);
      EXPECT_GT(f.position[i], x1 - q);
      EXPECT_NEAR(f.position[i] / q, std::round(f.position[i] / q), 1e-6);
    }
  }
  // and it did move on every axis
  for (int i = 0; i < 4; ++i)
    EXPECT_GT(std::fabs(dev.read().position[i]), 1e-3) << i;
}

TEST(SimulatedDevice, ForceSensorHasItsNoiseResolutionAndBias) {
  SimulatedDeviceParams p;
  p.sensors.axes[0].force_noise = 0.4;
  p.sensors.axes[0].force_bias = 1.5;
  SimulatedDevice dev = make(p);
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < n; ++k) {
    dev.apply_operator_force(Vec<4>(10.0, 0.0, 0.0, 0.0));
    const double f = dev.read().force[0];
    EXPECT_NEAR(f / 0.05, std::round(f / 0.05), 1e-6);
    sum += f;
    sum2 += f * f;
    dev.advance();
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 11.5, 5.0 * 0.4 / std::sqrt(n));
  // white noise plus the resolution's uniform error
  EXPECT_NEAR(sd, std::sqrt(0.4 * 0.4 + 0.05 * 0.05 / 12.0), 0.02 * 0.4);
}

TEST(SimulatedDevice, ForceDriftAccumulatesAtItsRate) {
  SimulatedDeviceParams p;
  p.sensors.axes[1].force_noise = 0.0;
  p.sensors.axes[1].force_resolution = 0.0;
  p.sensors.axes[1].force_drift_rate = 0.2;
  SimulatedDevice dev = make(p);
  for (int k = 0; k < 5000; ++k)
    dev.advance(Vec<4>::Zero());  // 10 s
  EXPECT_NEAR(dev.read().force[1], 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(dev.time(), 10.0);
}

TEST(SimulatedDevice, ThePowerUpOffsetIsDrawnOnceFromTheSeedWithinItsRange) {
  SimulatedDeviceParams p;
  for (auto& a : p.sensors.axes) {
    a.force_noise = 0.0;
    a.force_resolution = 0.0;
    a.force_offset_max = 10.0;
  }
  p.sensors.axes[3].force_offset_max = 0.0;  // none asked for: none
  std::vector<double> seen;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    SimulatedDevice a = make(p, seed);
    SimulatedDevice b = make(p, seed);
    const Vec<4> f0 = a.read().force;
    for (int k = 0; k < 100; ++k)
      a.advance(Vec<4>::Zero());
    EXPECT_EQ(a.read().force, f0) << "constant after power-up, seed " << seed;
    EXPECT_EQ(b.read().force, f0) << "the seed's, seed " << seed;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::fabs(f0[i]), 10.0);
      seen.push_back(f0[i]);
    }
    EXPECT_EQ(f0[3], 0.0);
  }
  // twelve draws, all different (a uniform draw repeats with probability 0)
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
}

TEST(SimulatedDevice, CommandTakesEffectAfterTheConfiguredDelay) {
  for (int delay : {0, 1, 3}) {
    SimulatedDeviceParams p;
    p.plant.command_delay = delay;
    SimulatedDevice dev = make(p);
    const Vec<4> u(5.0, 5.0, dev.axis(2).hold_current(), 5.0);
    for (int k = 0; k <= delay; ++k) {
      dev.write(command(u));
      dev.advance(Vec<4>::Zero());
      const double ref = dev.state().current_reference[0];
      EXPECT_EQ(ref, k < delay ? 0.0 : 5.0) << "delay " << delay << " period " << k;
    }
  }
}

TEST(SimulatedDevice, CurrentReferenceIsSaturatedAndNonFiniteCommandsAreZero) {
  SimulatedDeviceParams p;
  p.plant.command_delay = 0;
  SimulatedDevice dev = make(p);
  dev.write(command(Vec<4>(100.0, -100.0, std::nan(""), INFINITY)));
  dev.advance(Vec<4>(std::nan(""), 0.0, 0.0, 0.0));
  const PlantState s = dev.state();
  EXPECT_EQ(s.current_reference[0], 30.0);
  EXPECT_EQ(s.current_reference[1], -30.0);
  EXPECT_EQ(s.current_reference[2], 0.0);
  EXPECT_EQ(s.current_reference[3], 0.0);
  EXPECT_EQ(s.operator_force[0], 0.0);
  for (const AxisState& a : s.axes)
    EXPECT_TRUE(std::isfinite(a.drive_position));
}

TEST(SimulatedDevice, StartsAtRestAndStaysThereWithoutInput) {
  SimulatedDeviceParams p;
  SimulatedDevice dev = make(p);
  const PlantState s0 = dev.state();
  for (int k = 0; k < 1000; ++k) {
    dev.write(command(Vec<4>(0.0, 0.0, dev.axis(2).hold_current(), 0.0)));
    dev.advance(Vec<4>::Zero());
  }
  const PlantState s = dev.state();
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.axes[i].drive_position, s0.axes[i].drive_position) << i;
    EXPECT_NEAR(s.axes[i].structure_position, s0.axes[i].structure_position, 1e-12) << i;
  }
}

TEST(SimulatedDevice, SetPayloadChangesTheStructureMass) {
  SimulatedDeviceParams p;
  SimulatedDevice dev = make(p);
  const double m2 = dev.axis(0).structure_mass();
  dev.set_payload(100.0);
  EXPECT_DOUBLE_EQ(dev.axis(0).structure_mass(), m2 + 100.0);
  EXPECT_DOUBLE_EQ(dev.axis(3).structure_mass(),
                   0.3 * p.plant.axes[3].mass + 100.0 * p.plant.axes[3].payload_inertia);
  EXPECT_EQ(dev.state().payload, 100.0);
  dev.set_payload(-1.0);
  EXPECT_EQ(dev.state().payload, 100.0);
}

std::vector<double> run_forces(std::uint64_t seed) {
  SimulatedDeviceParams p;
  SimulatedDevice dev = make(p, seed);
  std::vector<double> out;
  for (int k = 0; k < 500; ++k) {
    dev.apply_operator_force(Vec<4>(20.0, -10.0, 5.0, 1.0));
    const SensorFrame<4> f = dev.read();
    for (int i = 0; i < 4; ++i)
      out.push_back(f.force[i]);
    for (int i = 0; i < 4; ++i)
      out.push_back(f.position[i]);
    dev.write(command(Vec<4>(3.0, 2.0, dev.axis(2).hold_current(), 1.0)));
    dev.advance();
  }
  return out;
}

TEST(SimulatedDevice, SameSeedGivesIdenticalFramesAndAnotherSeedDoesNot) {
  EXPECT_EQ(run_forces(42), run_forces(42));
  EXPECT_NE(run_forces(42), run_forces(43));
}

TEST(SimulatedDevice, ReadWriteAdvanceDoNotAllocate) {
  SimulatedDeviceParams p;
  SimulatedDevice dev = make(p);
  dev.advance(Vec<4>::Zero());
  test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    dev.apply_operator_force(Vec<4>(1.0, 2.0, 3.0, 0.1));
    const SensorFrame<4> f = dev.read();
    dev.write(command(f.force));
    dev.advance();
    const PlantState s = dev.state();
    EXPECT_TRUE(std::isfinite(s.axes[0].drive_position));
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(SimulatedDevice, RejectsInvalidParametersWithKeyPaths) {
  SimulatedDeviceParams p;
  p.plant.axes[1].mass = 0.0;
  p.plant.payload = 200.0;
  p.sensors.axes[3].force_noise = -1.0;
  p.substeps = 0;
  auto d = SimulatedDevice::create(p, 1);
  ASSERT_FALSE(d.has_value());
  const std::string& m = d.error().message;
  for (const char* key :
       {"plant.y.mass", "plant.payload", "sensors.theta.force_noise", "substeps"}) {
    EXPECT_NE(m.find(key), std::string::npos) << key << " in " << m;
  }
  // a mode too fast for the substep is refused with advice
  SimulatedDeviceParams coarse;
  coarse.substeps = 1;
  coarse.plant.axes[0].mode_frequency_hz = 100.0;  // 2π f T = 1.26
  auto c = SimulatedDevice::create(coarse, 1);
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().message.find("plant.x.mode_frequency_hz"), std::string::npos)
      << c.error().message;
}

}  // namespace
}  // namespace iad::sim
