// The two-mass axis plant against closed forms (docs/simulator.md#the-plant-per-axis).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "iad/sim/plant.hpp"

namespace iad::sim {
namespace {

constexpr double kPeriod = 0.002;
constexpr int kSubsteps = 20;
constexpr double kSubstep = kPeriod / kSubsteps;

AxisPlant make(const AxisPlantParams& p, double payload = 0.0, double h = kSubstep) {
  auto plant = AxisPlant::create(p, payload, h);
  EXPECT_TRUE(plant.has_value()) << (plant ? "" : plant.error().message);
  return *plant;
}

AxisState moving(double v1, double v2, double x1 = 0.0, double x2 = 0.0) {
  AxisState s;
  s.drive_position = x1;
  s.structure_position = x2;
  s.drive_velocity = v1;
  s.structure_velocity = v2;
  return s;
}

void run(AxisPlant& plant, double current, double force, double seconds) {
  const auto n = static_cast<long>(std::llround(seconds / kPeriod));
  for (long k = 0; k < n; ++k)
    plant.advance(current, force, kSubsteps);
}

// -------------------------------------------------------------------------------------------
struct TerminalCase {
  int axis;
  double current;
  double seconds;
};

class TerminalSpeed : public ::testing::TestWithParam<TerminalCase> {};

TEST_P(TerminalSpeed, IsDriveForceMinusCoulombAndWeightOverViscous) {
  const TerminalCase c = GetParam();
  const AxisPlantParams p = default_axis_plant(c.axis);
  AxisPlant plant = make(p);
  plant.command_brake(false);  // z starts on its brake; released before the run's start
  run(plant, p.gravity * p.mass / p.force_constant, 0.0, 2.0 * p.brake_delay);
  run(plant, c.current, 0.0, c.seconds);
  const double weight = p.gravity * p.mass;
  const double expected = (p.force_constant * c.current - p.coulomb - weight) / p.viscous;
  ASSERT_GT(expected, 0.1);
  EXPECT_NEAR(plant.state().drive_velocity, expected, 1e-6 * expected);
  EXPECT_NEAR(plant.state().structure_velocity, expected, 1e-6 * expected);
  EXPECT_NEAR(plant.state().current, c.current, 1e-9);
}

// time constants M / f_v: x 1.4 s, y 11 s, z 0.5 s, theta 1.5 s
std::string axis_name(const ::testing::TestParamInfo<TerminalCase>& p) {
  static const char* const kNames[] = {"x", "y", "z", "theta"};
  return kNames[p.param.axis];
}

INSTANTIATE_TEST_SUITE_P(Axes, TerminalSpeed,
                         ::testing::Values(TerminalCase{0, 10.0, 25.0}, TerminalCase{1, 2.0, 200.0},
                                           TerminalCase{2, 9.0, 10.0}, TerminalCase{3, 10.0, 25.0}),
                         axis_name);

TEST(AxisPlant, CurrentIsLimitedToCurrentMax) {
  AxisPlantParams p = default_axis_plant(0);
  AxisPlant plant = make(p);
  run(plant, 1000.0, 0.0, 0.1);
  EXPECT_NEAR(plant.state().current, p.current_max, 1e-9);
  run(plant, -1000.0, 0.0, 0.1);
  EXPECT_NEAR(plant.state().current, -p.current_max, 1e-9);
}

TEST(AxisPlant, CurrentLoopIsFirstOrderWithItsTimeConstant) {
  const AxisPlantParams p = default_axis_plant(0);
  AxisPlant plant = make(p);
  plant.advance(10.0, 0.0, kSubsteps);
  EXPECT_NEAR(plant.state().current, 10.0 * (1.0 - std::exp(-kPeriod / p.current_time_constant)),
              1e-12);
}

// -------------------------------------------------------------------------------------------
// rigid body with Coulomb + viscous friction from v0: d = (M/f_v)[v0 − (f_c/f_v) ln(1 + f_v
// v0/f_c)]
double coast_distance(double mass, double fv, double fc, double v0) {
  return mass / fv * (v0 - fc / fv * std::log(1.0 + fv * v0 / fc));
}

TEST(AxisPlant, CoastDownDistanceMatchesCoulombViscousClosedForm) {
  for (double payload : {0.0, 113.0}) {
    AxisPlantParams p = default_axis_plant(0);
    p.stiction_ratio = 1.0;  // no Stribeck hump: the closed form's friction
    AxisPlant plant = make(p, payload);
    plant.set_state(moving(0.5, 0.5));
    run(plant, 0.0, 0.0, 8.0);
    const double d = coast_distance(p.mass + payload, p.viscous, p.coulomb, 0.5);
    EXPECT_NEAR(plant.state().drive_position, d, 0.01 * d) << "payload " << payload;
    EXPECT_TRUE(plant.state().stuck);
    EXPECT_EQ(plant.state().drive_velocity, 0.0);
  }
}

TEST(AxisPlant, StribeckFrictionShortensTheCoastBetweenCoulombAndStictionBounds) {
  const AxisPlantParams p = default_axis_plant(0);  // f_s = 1.3 f_c
  AxisPlant plant = make(p);
  plant.set_state(moving(0.5, 0.5));
  run(plant, 0.0, 0.0, 8.0);
  const double x = plant.state().drive_position;
  EXPECT_LT(x, coast_distance(p.mass, p.viscous, p.coulomb, 0.5));
  EXPECT_GT(x, coast_distance(p.mass, p.viscous, p.stiction_ratio * p.coulomb, 0.5));
}

TEST(AxisPlant, FrictionIsStribeckCurveAndOdd) {
  const AxisPlantParams p = default_axis_plant(0);
  const AxisPlant plant = make(p);
  const double fs = p.stiction_ratio * p.coulomb;
  for (double v : {1e-4, 0.005, 0.01, 0.03, 0.5}) {
    const double expected =
        p.coulomb +
        (fs - p.coulomb) * std::exp(-(v / p.stribeck_velocity) * (v / p.stribeck_velocity)) +
        p.viscous * v;
    EXPECT_NEAR(plant.friction(v), expected, 1e-12 * expected) << v;
    EXPECT_EQ(plant.friction(-v), -plant.friction(v));
  }
  EXPECT_EQ(plant.friction(0.0), 0.0);
}

// -------------------------------------------------------------------------------------------
struct Oscillation {
  double frequency_hz;
  double damping_ratio;
};

// free oscillation of x1 − x2 from a deflection, frictionless, sampled every substep
Oscillation free_oscillation(const AxisPlantParams& p, double payload) {
  AxisPlant plant = make(p, payload);
  plant.set_state(moving(0.0, 0.0, 1e-3, 0.0));
  std::vector<double> crossings;  // upward zero crossings [s]
  std::vector<double> peaks;      // positive peaks of the deflection
  double prev = 1e-3, prev2 = 1e-3;
  const int n = 30000;  // 3 s
  for (int j = 1; j <= n; ++j) {
    plant.advance(0.0, 0.0, 1);
    const double r = plant.state().drive_position - plant.state().structure_position;
    if (prev < 0.0 && r >= 0.0) {
      crossings.push_back(kSubstep * (j - 1 + (-prev) / (r - prev)));
    }
    if (prev > prev2 && prev >= r && prev > 0.0) {
      // parabolic refinement of the sampled peak
      const double a = 0.5 * (prev2 - 2.0 * prev + r);
      const double b = 0.5 * (r - prev2);
      peaks.push_back(prev - b * b / (4.0 * a));
    }
    prev2 = prev;
    prev = r;
  }
  Oscillation o{};
  const double cycles = static_cast<double>(crossings.size() - 1);
  o.frequency_hz = cycles / (crossings.back() - crossings.front());
  const double delta =
      std::log(peaks.front() / peaks.back()) / static_cast<double>(peaks.size() - 1);
  o.damping_ratio = delta / std::sqrt(4.0 * std::numbers::pi * std::numbers::pi + delta * delta);
  return o;
}

TEST(AxisPlant, FlexibleModeFreeOscillationHasDesignFrequencyAndDamping) {
  for (int axis : {0, 1}) {
    for (double payload : {0.0, 113.0}) {
      AxisPlantParams p = default_axis_plant(axis);
      p.coulomb = 0.0;
      p.viscous = 0.0;
      const AxisPlant plant = make(p, payload);
      const double m1 = plant.drive_mass(), m2 = plant.structure_mass();
      const double mu = m1 * m2 / (m1 + m2);
      const double wn = std::sqrt(plant.stiffness() / mu);
      const double zeta = plant.damping() / (2.0 * std::sqrt(plant.stiffness() * mu));
      const double fd = wn * std::sqrt(1.0 - zeta * zeta) / (2.0 * std::numbers::pi);
      if (payload == 0.0) {
        EXPECT_NEAR(wn / (2.0 * std::numbers::pi), p.mode_frequency_hz, 1e-12);
        EXPECT_NEAR(zeta, p.mode_damping_ratio, 1e-12);
      }
      const Oscillation o = free_oscillation(p, payload);
      EXPECT_NEAR(o.frequency_hz, fd, 2e-3 * fd) << "axis " << axis << " payload " << payload;
      EXPECT_NEAR(o.damping_ratio, zeta, 0.03 * zeta) << "axis " << axis << " payload " << payload;
    }
  }
}

// -------------------------------------------------------------------------------------------
TEST(AxisPlant, StictionHoldsTheDriveUnderOperatorForceBelowBreakaway) {
  const AxisPlantParams p = default_axis_plant(0);
  for (double sign : {1.0, -1.0}) {
    AxisPlant plant = make(p);
    const double fs = plant.breakaway_force();
    // slow ramp to 0.9 f_s (no overshoot of the spring), then hold
    const int ramp = 1000;
    for (int k = 0; k < ramp; ++k)
      plant.advance(0.0, sign * 0.9 * fs * k / ramp, kSubsteps);
    run(plant, 0.0, sign * 0.9 * fs, 1.0);
    const double x0 = p.initial_position;
    EXPECT_EQ(plant.state().drive_position, x0);
    EXPECT_EQ(plant.state().drive_velocity, 0.0);
    EXPECT_TRUE(plant.state().stuck);
    EXPECT_NEAR(plant.state().structure_position - x0, sign * 0.9 * fs / plant.stiffness(),
                1e-2 * 0.9 * fs / plant.stiffness());
    // above breakaway, the axis slides
    run(plant, 0.0, sign * 1.1 * fs, 1.0);
    EXPECT_GT(sign * (plant.state().drive_position - x0), 1e-3);
    EXPECT_FALSE(plant.state().stuck);
  }
}

TEST(AxisPlant, StictionHoldsTheDriveUnderMotorForceBelowBreakaway) {
  const AxisPlantParams p = default_axis_plant(1);
  AxisPlant plant = make(p);
  const double i_hold = 0.95 * plant.breakaway_force() / p.force_constant;
  run(plant, i_hold, 0.0, 2.0);
  EXPECT_EQ(plant.state().drive_position, p.initial_position);
  EXPECT_EQ(plant.state().structure_position, p.initial_position);
  run(plant, 1.05 * plant.breakaway_force() / p.force_constant, 0.0, 1.0);
  EXPECT_GT(plant.state().drive_position - p.initial_position, 1e-3);
}

TEST(AxisPlant, GravityAxisHoldsAtRestWithItsHoldCurrentAndFallsWithout) {
  AxisPlantParams p = default_axis_plant(2);
  p.brake_force = 0.0;  // without a brake it starts held by its drive
  for (double payload : {0.0, 60.0}) {
    AxisPlant plant = make(p, payload);
    EXPECT_NEAR(plant.hold_current(), p.gravity * (p.mass + payload) / p.force_constant, 1e-12);
    EXPECT_NEAR(plant.state().current, plant.hold_current(), 1e-12);
    const AxisState start = plant.state();
    run(plant, plant.hold_current(), 0.0, 2.0);
    EXPECT_EQ(plant.state().drive_position, start.drive_position);
    EXPECT_NEAR(plant.state().structure_position, start.structure_position, 1e-12);
    run(plant, 0.0, 0.0, 0.3);
    EXPECT_LT(plant.state().drive_position, -0.01);
  }
}

TEST(AxisPlant, BrakeActsAfterItsDelayHoldsTheWeightAndSlipsBeyondItsForce) {
  AxisPlantParams p = default_axis_plant(2);
  ASSERT_GT(p.brake_force, p.gravity * (p.mass + 113.0));
  AxisPlant plant = make(p, 113.0);
  // at power-up it rests on its brake, without current: the brake carries 263 kg
  EXPECT_TRUE(plant.state().brake_engaged);
  EXPECT_EQ(plant.state().current, 0.0);
  const double start = plant.state().drive_position;
  run(plant, 0.0, 0.0, 1.0);
  EXPECT_EQ(plant.state().drive_position, start);

  // released under the hold current: it lets go brake_delay after the command, and the drive
  // holds the weight
  plant.command_brake(false);
  run(plant, plant.hold_current(), 0.0, p.brake_delay);
  EXPECT_TRUE(plant.state().brake_engaged);
  run(plant, plant.hold_current(), 0.0, kPeriod);
  EXPECT_FALSE(plant.state().brake_engaged);
  run(plant, plant.hold_current(), 0.0, 0.5);
  EXPECT_NEAR(plant.state().drive_position, start, 1e-4);

  // engaged again: it acts from brake_delay after the command on, in none of the periods before
  plant.command_brake(true);
  run(plant, plant.hold_current(), 0.0, p.brake_delay);
  EXPECT_FALSE(plant.state().brake_engaged);
  run(plant, plant.hold_current(), 0.0, kPeriod);
  EXPECT_TRUE(plant.state().brake_engaged);
  const double held_at = plant.state().drive_position;
  run(plant, 0.0, 0.0, 2.0);  // no current: the brake carries the weight
  EXPECT_EQ(plant.state().drive_position, held_at);
  EXPECT_TRUE(plant.state().stuck);

  plant.command_brake(false);  // released: the axis falls once the brake lets go
  run(plant, 0.0, 0.0, p.brake_delay - 2 * kPeriod);
  EXPECT_EQ(plant.state().drive_position, held_at);
  run(plant, 0.0, 0.0, 0.2);
  EXPECT_LT(plant.state().drive_position, held_at - 0.01);

  // a brake weaker than the weight slips: the axis falls, slower than without it
  p.brake_force = 1000.0;
  p.brake_delay = 0.0;
  AxisPlant weak = make(p, 113.0);
  p.brake_force = 0.0;
  AxisPlant none = make(p, 113.0);
  run(weak, 0.0, 0.0, 0.2);
  run(none, 0.0, 0.0, 0.2);
  EXPECT_LT(weak.state().drive_position, p.initial_position - 0.005);
  EXPECT_GT(weak.state().drive_position, none.state().drive_position + 0.005);
}

// -------------------------------------------------------------------------------------------
TEST(AxisPlant, CreatesNoEnergyWithZeroInput) {
  // damped and frictional: the energy decays; undamped and frictionless: it stays bounded
  for (bool lossless : {false, true}) {
    for (int axis : {0, 1, 2, 3}) {
      AxisPlantParams p = default_axis_plant(axis);
      if (lossless) {
        p.coulomb = 0.0;
        p.viscous = 0.0;
        p.mode_damping_ratio = 0.0;
      }
      AxisPlant plant = make(p, 50.0);
      plant.set_state(moving(0.3, -0.2, 1e-3, 0.0));
      const double e0 = plant.energy();
      // symplectic Euler's energy error oscillates with relative amplitude <= ω h
      const double w = 2.0 * std::numbers::pi * p.mode_frequency_hz;
      const double tol = w * kSubstep * e0;
      double e_max = e0;
      for (int k = 0; k < 5000; ++k) {
        plant.advance(0.0, 0.0, kSubsteps);
        e_max = std::max(e_max, plant.energy());
      }
      EXPECT_LE(e_max, e0 + tol) << "axis " << axis << " lossless " << lossless;
      if (lossless && p.gravity == 0.0) {
        EXPECT_NEAR(plant.energy(), e0, tol) << "axis " << axis;
      } else if (!lossless) {
        EXPECT_LT(plant.energy(), e0 - 0.5 * std::fabs(e0)) << "axis " << axis;
      }
    }
  }
}

// -------------------------------------------------------------------------------------------
// x_2 over one second of a smooth drive for a substep count: the semi-implicit Euler scheme is
// first order, so each halving of h halves the difference to the next trajectory
std::vector<double> trajectory(int substeps) {
  const AxisPlantParams p = default_axis_plant(0);
  AxisPlant plant = make(p, 0.0, kPeriod / substeps);
  plant.set_state(moving(0.5, 0.5));
  std::vector<double> x;
  for (int k = 0; k < 500; ++k) {
    const double i = 8.0 + 4.0 * std::sin(2.0 * std::numbers::pi * 2.0 * k * kPeriod);
    plant.advance(i, 0.0, substeps);
    x.push_back(plant.state().structure_position);
  }
  return x;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    d = std::max(d, std::fabs(a[k] - b[k]));
  return d;
}

TEST(AxisPlant, HalvingTheSubstepHalvesTheTrajectoryChange) {
  const auto x10 = trajectory(10), x20 = trajectory(20), x40 = trajectory(40), x80 = trajectory(80);
  const double e1 = max_difference(x10, x20);
  const double e2 = max_difference(x20, x40);
  const double e3 = max_difference(x40, x80);
  ASSERT_GT(e3, 0.0);
  EXPECT_NEAR(e1 / e2, 2.0, 0.25);
  EXPECT_NEAR(e2 / e3, 2.0, 0.25);
  // and the default substep is accurate to below the encoder quantum (10 µm)
  EXPECT_LT(e2, 1e-5);
}

// -------------------------------------------------------------------------------------------
TEST(AxisPlant, RejectsParametersOutOfBoundsWithTheirKeys) {
  AxisPlantParams p;
  p.mass = -1.0;
  p.drive_fraction = 1.0;
  p.stiction_ratio = 0.5;
  auto plant = AxisPlant::create(p, 0.0, kSubstep);
  ASSERT_FALSE(plant.has_value());
  const std::string& m = plant.error().message;
  EXPECT_NE(m.find("mass"), std::string::npos) << m;
  EXPECT_NE(m.find("drive_fraction"), std::string::npos) << m;
  EXPECT_NE(m.find("stiction_ratio"), std::string::npos) << m;

  AxisPlantParams stiff;
  stiff.mode_frequency_hz = 150.0;  // 2π f h = 0.094 at 0.1 ms: fine; at 1 ms: 0.94, too coarse
  EXPECT_TRUE(AxisPlant::create(stiff, 0.0, kSubstep).has_value());
  EXPECT_FALSE(AxisPlant::create(stiff, 0.0, 1e-3).has_value());
}

}  // namespace
}  // namespace iad::sim
