// The input check in the closed loop (docs/safety.md#frames-that-cannot-be-trusted), on the
// simulated IAD and, built again in tests/mujoco, on the MuJoCo device, with the shipped config;
// every assertion is on the plant's state (x's drive and handle position and speed, its current):
//   - an encoder glitch below the rejection threshold (4 and 5 mm, at v_sat) steps x's current
//     by no more than 4 A and stops nothing: the drive keeps its speed;
//   - the same in the hands-off ramp after a release (5 mm);
//   - one or two force readings above force_max in a push (a noisy sensor) stop nothing; a
//     reading that stays there for force_saturation_time does: the drive comes to rest;
//   - an encoder that goes on 0.1 m off while the device is pushed against the +x bound keeps
//     the handle within 20 mm of the bound, at rest;
//   - frames lost for 0.6 s near the +x bound, coming back beyond the encoder range: x ends at
//     rest, held (its current not 0, the push resisted), not carried on by the push.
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

constexpr double kT = 0.002;

using iad::test::kDevice;

const iad::io::Config& config() {
  return iad::test::shipped_config();
}

using Outcome = iad::test::Trace;

/// A fault (on x, where it takes an axis) from `start` for `duration` s (0: one period, < 0: to the
/// end).
iad::sim::FaultEvent fault(iad::sim::FaultKind kind, double start, double duration,
                           double value = std::nan("")) {
  iad::sim::FaultEvent e;
  e.kind = kind;
  e.start = start;
  e.duration = duration;
  e.axis = iad::sim::fault_kind_info(kind).takes_axis ? 0 : iad::sim::FaultEvent::kDefaultAxis;
  e.value = value;
  return e;
}

/// A push of `force` N on x from 0.2 s, the faults given, the shipped controller of `type`.
Outcome run(double force, const std::vector<iad::sim::FaultEvent>& faults, double seconds,
            iad::ControllerType type = iad::ControllerType::Pid) {
  iad::sim::RunOptions o;
  o.scenario = "replay";
  o.controller = type;
  o.payload = 0.0;
  o.seed = 7;
  const auto n = static_cast<std::size_t>(std::llround(seconds / kT));
  o.replay_force.assign(n, iad::Vec<4>::Zero());
  for (std::size_t k = 0; k < n; ++k) {
    if (static_cast<double>(k) * kT >= 0.2) o.replay_force[k][0] = force;
  }
  o.faults = faults;
  o.engine = iad::test::engine();
  iad::ControllerParams<4> cp = config().controller;
  cp.type = type;
  auto r = iad::sim::run_scenario(*config().simulation, cp, o);
  EXPECT_TRUE(r) << r.error().message;
  Outcome out;
  if (r) out.rec = *r;
  return out;
}

/// A push toward -x that holds x at v_sat: PID needs more than computed torque, which a push of
/// 180 N or more takes past SLS (docs/safety.md#stops-and-functions).
double push_at_vsat(iad::ControllerType type) {
  return type == iad::ControllerType::Pid ? -250.0 : -150.0;
}

/// The largest |u[k] - u[k-1]| on x over [from, to] s [A].
double largest_step(const Outcome& r, double from, double to) {
  const auto& u = r["x_command"];
  double worst = 0.0;
  for (std::size_t k = std::max<std::size_t>(r.at(from), 1); k <= r.at(to); ++k)
    worst = std::max(worst, std::fabs(u[k] - u[k - 1]));
  return worst;
}

/// The time the handle first passes x [s].
double time_at(const Outcome& r, double x) {
  const auto& xs = r["x_structure_position"];
  for (std::size_t k = 0; k < xs.size(); ++k) {
    if (xs[k] >= x) return static_cast<double>(k) * kT;
  }
  return -1.0;
}

}  // namespace

// docs/safety.md#frames-that-cannot-be-trusted: a glitch under the 10 mm threshold is predicted
// over; the current does not follow it
TEST(InputClosedLoop, AnEncoderGlitchBelowTheRejectionThresholdDoesNotKickTheCurrent) {
  for (auto type : {iad::ControllerType::Pid, iad::ControllerType::ComputedTorque}) {
    for (double mm : {4.0, 5.0}) {
      for (double d : {0.0, 0.006}) {  // one period, three periods
        SCOPED_TRACE(std::string(iad::to_string(type)) + " " + std::to_string(mm) + " mm for " +
                     std::to_string(d) + " s");
        const double at = 1.3;  // at v_sat toward -x
        const double push = push_at_vsat(type);
        const auto glitch = fault(iad::sim::FaultKind::EncoderGlitch, at, d, mm * 1e-3);
        const auto clean = run(push, {}, 2.0, type);
        const auto r = run(push, {glitch}, 2.0, type);
        const auto& vc = clean["x_drive_velocity"];
        const auto& v = r["x_drive_velocity"];
        const double step = largest_step(r, at - 0.01, at + 0.5);
        const double clean_step = largest_step(clean, at - 0.01, at + 0.5);
        std::printf(
            "[%s] %s %.0f mm glitch for %.3f s at %.3f m/s: largest x current step %.2f A "
            "(%.2f A without it), drive speed 0.5 s later %.3f m/s (%.3f without it)\n",
            kDevice, iad::to_string(type), mm, d, v[r.at(at)], step, clean_step, v[r.at(at + 0.5)],
            vc[r.at(at + 0.5)]);
        EXPECT_LT(v[r.at(at)], -0.6) << "at speed (PID's steady speed under 250 N: 0.66 m/s)";
        EXPECT_LE(step, clean_step + 4.0) << "no more than 4 A of step from the glitch";
        double apart = 0.0;  // the glitch changes the drive's motion by no more than this
        for (std::size_t k = r.at(at); k <= r.at(at + 0.5); ++k)
          apart = std::max(apart, std::fabs(v[k] - vc[k]));
        EXPECT_LT(apart, 0.01) << "no stop: the drive keeps its speed";
      }
    }
  }
}

// the same during the hands-off ramp after a release (the operator lets go at 1.3 s): a 5 mm
// glitch in the ramp changes neither the current nor the way the device comes to rest
TEST(InputClosedLoop, AnEncoderGlitchDuringTheHandsOffRampDoesNotKickTheCurrent) {
  for (auto type : {iad::ControllerType::Pid, iad::ControllerType::ComputedTorque}) {
    SCOPED_TRACE(iad::to_string(type));
    const double push = push_at_vsat(type);
    const auto release = fault(iad::sim::FaultKind::Release, 1.3, -1.0);
    const auto clean = run(push, {release}, 2.5, type);
    const auto r = run(push, {release, fault(iad::sim::FaultKind::EncoderGlitch, 1.45, 0.0, 0.005)},
                       2.5, type);
    const auto& v = r["x_drive_velocity"];
    const auto& vc = clean["x_drive_velocity"];
    const double step = largest_step(r, 1.44, 2.5);
    const double clean_step = largest_step(clean, 1.44, 2.5);
    double apart = 0.0;
    for (std::size_t k = r.at(1.44); k <= r.at(2.5); ++k)
      apart = std::max(apart, std::fabs(v[k] - vc[k]));
    std::printf(
        "[%s] %s 5 mm glitch in the hands-off ramp at %.3f m/s: largest x current step "
        "%.2f A (%.2f A without it), drive speeds at most %.4f m/s apart\n",
        kDevice, iad::to_string(type), v[r.at(1.45)], step, clean_step, apart);
    EXPECT_GT(std::fabs(v[r.at(1.45)]), 0.1) << "in the ramp, still moving";
    EXPECT_LE(step, clean_step + 4.0);
    EXPECT_LT(apart, 0.01);
  }
}

// docs/safety.md#frames-that-cannot-be-trusted: a finite force beyond force_max is clamped, a
// fault only once it lasts force_saturation_time
TEST(InputClosedLoop, AForceReadingBeyondItsRangeIsAStopOnlyWhenItLasts) {
  const double sat = config().controller.safety.force_saturation_time;
  const double vsat = config().controller.saturation.limit[0];
  for (double d : {0.0, 0.002}) {  // one reading, two
    SCOPED_TRACE(d);
    const auto r = run(-150.0, {fault(iad::sim::FaultKind::Spike, 1.3, d, -520.0)}, 1.8,
                       iad::ControllerType::ComputedTorque);
    const auto& v = r["x_drive_velocity"];
    std::printf(
        "[%s] -520 N for %.3f s in a -150 N push (ct) at %.3f m/s: drive speed 0.5 s later "
        "%.3f m/s\n",
        kDevice, d, v[r.at(1.3)], v[r.at(1.8)]);
    EXPECT_LT(v[r.at(1.3)], -0.95 * vsat) << "at v_sat";
    double slowest_after = -1e9;  // toward -x: the largest v
    for (std::size_t k = r.at(1.3); k <= r.at(1.8); ++k)
      slowest_after = std::max(slowest_after, v[k]);
    EXPECT_LT(slowest_after, -0.95 * vsat) << "no stop: the drive keeps its speed";
  }
  // beyond the range for longer than force_saturation_time: a stop (x's is SS2)
  const auto r = run(-250.0, {fault(iad::sim::FaultKind::Spike, 1.3, 4 * sat, -520.0)}, 3.0);
  const auto& v = r["x_drive_velocity"];
  std::printf("[%s] 520 N for %.3f s: drive speed at 3 s %.4f m/s\n", kDevice, 4 * sat,
              v[r.at(3.0)]);
  EXPECT_LT(std::fabs(v[r.at(3.0)]), 0.01) << "stopped at rest";
}

// docs/safety.md#frames-that-cannot-be-trusted: an encoder on a new track 0.1 m from the
// prediction is held where it was re-acquired
TEST(InputClosedLoop, AnEncoderOffsetAgainstTheBoundKeepsTheHandleAtTheBound) {
  const double bound = config().controller.input.position_max[0];
  const auto r = run(150.0, {fault(iad::sim::FaultKind::EncoderGlitch, 7.0, -1.0, 0.1)}, 10.0);
  const auto& xs = r["x_structure_position"];
  const auto& v = r["x_drive_velocity"];
  double worst = -1e9;
  for (double x : xs)
    worst = std::max(worst, x);
  std::printf(
      "[%s] +0.1 m encoder offset at the bound under 150 N: handle at 7 s %.4f m, "
      "farthest %.4f m (bound %.2f), speed at 10 s %.4f m/s\n",
      kDevice, xs[r.at(7.0)], worst, bound, v[r.at(10.0)]);
  ASSERT_GT(xs[r.at(7.0)], bound - 0.2) << "against the bound when the offset comes";
  EXPECT_LE(worst, bound + 0.02);
  EXPECT_LT(std::fabs(v[r.at(10.0)]), 0.01);
}

// docs/safety.md#frames-that-cannot-be-trusted: frames lost near the bound come back beyond the
// encoder range; the axis is re-acquired and stopped from where it is
TEST(InputClosedLoop, FramesLostNearTheBoundEndAtRestOnceReacquired) {
  const double bound = config().controller.input.position_max[0];
  const auto pre = run(150.0, {}, 6.0);
  const double at = time_at(pre, bound - 0.3);
  ASSERT_GT(at, 0.0);
  const double d = 0.6;
  const auto r = run(150.0, {fault(iad::sim::FaultKind::Dropout, at, d)}, at + 4.0);
  const auto& xs = r["x_structure_position"];
  const auto& xd = r["x_drive_position"];
  const auto& v = r["x_drive_velocity"];
  const std::size_t back = r.at(at + d);
  const std::size_t end = r.rec.rows() - 1;
  std::printf(
      "[%s] 0.6 s dropout at %.3f m under 150 N: back at %.4f m (%.3f m/s), "
      "ends at %.4f m, %.4f m/s\n",
      kDevice, xs[r.at(at)], xd[back], v[back], xd[end], v[end]);
  EXPECT_LT(std::fabs(v[end]), 0.01) << "at rest";
  // while it is not measured the axis moves, and it never says it holds
  const auto& stop = r["x_stop"];
  for (std::size_t k = r.at(at); k < back; ++k) {
    if (std::fabs(v[k]) > 0.05) {
      ASSERT_NE(stop[k], static_cast<double>(iad::AxisStop::Holding))
          << "at " << static_cast<double>(k) * kT << " s";
    }
  }
  // stopped from the re-acquired state: no farther than the speed it had allows
  EXPECT_LE(xd[end] - xd[back], std::max(0.0, v[back]) * 0.5 + 0.05);
}
