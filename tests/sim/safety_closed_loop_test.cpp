// The runaway and kick paths (a sensor dropout under a push, an encoder glitch near a bound,
// SS1 at rest, a release), each on the simulated device with the shipped config,
// asserting on the plant: what the drive did (its speed, its travel, its current), not on v_d
// or a mode flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "iad/core/safe_stop.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"
#include "shipped_config.hpp"

namespace {

using iad::ControllerType;
using iad::Vec;

constexpr double kT = 0.002;

iad::io::Config config() {
  return iad::test::shipped_config();
}

/// A push of `force` on x from `from` seconds, for `seconds`.
std::vector<Vec<4>> push_x(double force, double from, double seconds) {
  return iad::test::push(0, force, from, seconds, kT);
}

iad::sim::Recording run(const iad::io::Config& c, const iad::ControllerParams<4>& p,
                        std::vector<Vec<4>> force, std::vector<std::string> faults = {}) {
  iad::sim::RunOptions o;
  o.scenario = "replay";
  o.seed = 11;
  o.replay_force = std::move(force);
  for (const auto& f : faults)
    o.faults.push_back(*iad::sim::parse_fault(f));
  auto r = iad::sim::run_scenario(*c.simulation, p, o);
  EXPECT_TRUE(r) << r.error().message;
  return r ? *r : iad::sim::Recording{};
}

using iad::test::any_stop;
using iad::test::column;

double max_abs(const std::vector<double>& v, std::size_t from = 0) {
  double m = 0.0;
  for (std::size_t k = from; k < v.size(); ++k)
    m = std::max(m, std::fabs(v[k]));
  return m;
}

}  // namespace

// the measured push fed forward: a 449 N push (just below the sensor's range) holds the device
// within 10 % of v_sat, without a fault, both ways; without it the push drives the device past
// v_d through the feedback's finite gain and SLS stops it
TEST(SafetyClosedLoop, ForceFeedforwardHoldsA449NPushWithinTenPercentOfVsat) {
  const auto c = config();
  for (double f : {449.0, -449.0}) {
    auto p = c.controller;
    p.computed_torque.force_feedforward = true;
    const auto r = run(c, p, push_x(f, 0.2, 6.0));
    const double v = max_abs(column(r, "x_drive_velocity"));
    EXPECT_LE(v, 1.1 * p.saturation.limit[0]) << f;
    EXPECT_FALSE(any_stop(r)) << f << " N: no fault";
    std::printf("force feed-forward, %+.0f N: fastest %.3f m/s (v_sat %.2f)\n", f, v,
                p.saturation.limit[0]);

    p.computed_torque.force_feedforward = false;  // the paper's law
    const auto paper = run(c, p, push_x(f, 0.2, 6.0));
    EXPECT_GT(max_abs(column(paper, "x_drive_velocity")), p.saturation.limit[0] + 0.05) << f;
    EXPECT_TRUE(any_stop(paper)) << f << " N: SLS stops it";
    // SLS's contract: the limit, what the drive and the push add in the three periods of
    // detection, and the command's turn from a⁺ at stop_jerk, a⁺²/(2 J_stop)
    const double m = c.simulation->device.plant.axes[0].mass;
    const double a_dev = (p.drive.force_constant[0] * p.drive.current_max[0] + std::fabs(f)) / m;
    const double a_up = p.acceleration.accel[0];
    const double contract =
        p.safety.speed_limit[0] + 3.0 * kT * a_dev + a_up * a_up / (2.0 * p.safety.stop_jerk[0]);
    const double paper_max = max_abs(column(paper, "x_drive_velocity"));
    EXPECT_LE(paper_max, contract) << f;
    std::printf("the paper's law, %+.0f N: fastest %.4f m/s (SLS contract %.4f)\n", f, paper_max,
                contract);
  }
}

// a 5 s sensor dropout under a 120 N push: the current reaches zero within
// invalid_frame_ramp_time (it used to hold 22.9 A: 3.1 m/s, 12 m); once the frames come back
// the device is stopped from its measured state
TEST(SafetyClosedLoop, ADropoutUnderAPushRampsTheCurrentToZeroAndNeverRunsAway) {
  const auto c = config();
  for (auto type : {ControllerType::Pid, ControllerType::ComputedTorque}) {
    auto p = c.controller;
    p.type = type;
    const auto r = run(c, p, push_x(120.0, 0.0, 9.0), {"dropout@0.3:5"});
    const auto& u = column(r, "x_command");
    const auto& v = column(r, "x_drive_velocity");
    const auto k0 = static_cast<std::size_t>(0.3 / kT);
    const auto k_zero = k0 + static_cast<std::size_t>(p.safety.invalid_frame_ramp_time / kT) + 1;
    for (std::size_t k = k_zero; k < k0 + static_cast<std::size_t>(5.0 / kT); ++k) {
      ASSERT_EQ(u[k], 0.0) << "period " << k;
    }
    // unpowered, the push (120 N) against the friction (f_c 92 N) adds at most
    // (120 - 92) / 507 m/s² over the 5 s to the speed it had
    const auto& plant = c.simulation->device.plant.axes[0];
    const double gain = (120.0 - plant.coulomb) / plant.mass * 5.0;
    EXPECT_LT(max_abs(v, k0), std::fabs(v[k0]) + gain + 0.02) << iad::to_string(type);
    EXPECT_LT(max_abs(v, k0), 1.0) << "not 3.1 m/s";
    EXPECT_LT(std::fabs(v.back()), 0.01) << "stopped once measured again";
    EXPECT_TRUE(any_stop(r));
  }
}

// an encoder glitch is no new reference: no kick toward a bound, and the device ends at rest
// inside the bounds (it used to drive +30 A toward the bound and end past it)
TEST(SafetyClosedLoop, AnEncoderGlitchNearABoundDoesNotKickTheDeviceOverIt) {
  const auto c = config();
  for (auto type : {ControllerType::Pid, ControllerType::ComputedTorque}) {
    auto p = c.controller;
    p.type = type;
    const auto r = run(c, p, push_x(120.0, 0.2, 8.0), {"encoder-glitch@3.5/x=-0.1"});
    const auto& xs = column(r, "x_structure_position");
    const auto& u = column(r, "x_command");
    const auto k = static_cast<std::size_t>(3.5 / kT);
    double du = 0.0;
    for (std::size_t j = k; j < k + 50; ++j)
      du = std::max(du, std::fabs(u[j] - u[j - 1]));
    EXPECT_LT(du, 4.0) << iad::to_string(type) << ": no kick";
    EXPECT_LE(*std::max_element(xs.begin(), xs.end()),
              p.virtual_limits.upper[0] + p.safety.bound_tolerance[0]);
    EXPECT_LT(std::fabs(column(r, "x_drive_velocity").back()), 0.01);
  }
}

// SS1 removes power only once the device, not the model, is at rest: with x's stops SS1 and a
// 150 N push at v_sat, x's current goes to zero only after the measured speed has been at
// standstill for stop_settle_time
TEST(SafetyClosedLoop, Ss1RemovesPowerOnlyWhenTheMeasuredDeviceIsAtRest) {
  const auto c = config();
  auto p = c.controller;
  for (auto& row : p.safety.functions)
    row[0] = row[0] == iad::StopFunction::SS2 ? iad::StopFunction::SS1 : row[0];
  const auto r = run(c, p, push_x(-150.0, 0.2, 6.0), {"spike@2.0"});
  const auto& stop = column(r, "x_stop");
  const auto& v = column(r, "x_drive_velocity");
  std::size_t k_sto = stop.size();
  for (std::size_t k = 0; k < stop.size() && k_sto == stop.size(); ++k) {
    if (stop[k] == static_cast<double>(iad::AxisStop::TorqueOff)) k_sto = k;
  }
  ASSERT_LT(k_sto, stop.size()) << "x ends in STO";
  const auto settle = static_cast<std::size_t>(p.safety.stop_settle_time / kT);
  for (std::size_t k = k_sto - settle; k <= k_sto; ++k) {
    EXPECT_LE(std::fabs(v[k]), p.safety.standstill_velocity[0] + 0.003) << "period " << k;
  }
}

// letting go: the device comes to rest along a jerk-limited ramp, a release well under
// 150 m/s³ (it used to switch to a⁻ in one sample, 1367 m/s³)
TEST(SafetyClosedLoop, LettingGoBringsTheDeviceToRestWithinTheStopJerk) {
  const auto c = config();
  const auto& p = c.controller;
  auto f = push_x(100.0, 0.2, 5.0);
  for (std::size_t k = static_cast<std::size_t>(2.0 / kT); k < f.size(); ++k)
    f[k][0] = 0.0;
  const auto r = run(c, p, f);
  const auto& ad = column(r, "x_acceleration_desired");
  double j = 0.0;
  for (std::size_t k = 1; k < ad.size(); ++k)
    j = std::max(j, std::fabs(ad[k] - ad[k - 1]) / kT);
  EXPECT_LE(j, 150.0);
  EXPECT_LE(j, p.safety.stop_jerk[0] * (1 + 1e-9));
  EXPECT_LT(std::fabs(column(r, "x_drive_velocity").back()), 0.01);
  std::printf("release: largest jerk of v_d %.1f m/s³ (stop_jerk %.0f)\n", j,
              p.safety.stop_jerk[0]);
}

// one frame far in the future is no new reference: the device stops and the reset is granted
TEST(SafetyClosedLoop, OneFrameFarInTheFutureStopsTheDeviceAndTheResetIsGranted) {
  const auto c = config();
  auto ctl = *iad::Controller<4>::create(c.controller);
  auto dev = *iad::sim::SimulatedDevice::create(c.simulation->device, 3);
  iad::CommandFrame<4> out;
  for (int k = 0; k < 2500; ++k) {
    dev.apply_operator_force(Vec<4>(k > 100 && k < 1000 ? 80.0 : 0.0, 0, 0, 0));
    auto frame = dev.read();
    if (k == 700) frame.time += 1e6;
    out = ctl.step(frame);
    dev.write(out);
    dev.advance();
  }
  EXPECT_TRUE(out.safety.latched.has(iad::Fault::TimeJump));
  EXPECT_LT(std::fabs(dev.state().axes[0].drive_velocity), 0.005);
  EXPECT_TRUE(ctl.reset_faults());
}
