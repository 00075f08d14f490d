// The safety functions inside Controller::step, on an ideal device whose measured state is the
// controller's reference: the detectors, the latching, the stop of each axis (SS1, SS2 with SOS,
// STO), SLS, SLP with SDI, SBC, the operator inputs. What the plant does under each fault is
// tested on the simulated device (tests/sim/fault_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "iad/core/controller.hpp"
#include "iad/core/paper_params.hpp"
#include "iad/core/safe_limits.hpp"
#include "iad/core/safe_stop.hpp"

using iad::Fault;
using iad::SafetyMode;
using iad::StopFunction;
using iad::Vec;

namespace {

constexpr double kT = 0.002;

/// The library's defaults (every fault SS2, no brake, no virtual limits, no force conditioning:
/// what these tests count periods against) around the paper's model; no hands-off stop.
iad::ControllerParams<4> params() {
  const iad::ControllerParams<4> paper = iad::paper_controller_params();
  iad::ControllerParams<4> p;
  p.type = iad::ControllerType::ComputedTorque;
  p.input.position_min.setConstant(-10.0);
  p.input.position_max.setConstant(10.0);
  p.model.mass = paper.model.mass;
  p.model.coulomb = paper.model.coulomb;
  p.safety.hands_off_enabled = false;
  p.safety.speed_limit.setConstant(0.77);
  return p;
}

/// z carries a weight (model gravity) and has a holding brake; its stops are SS1.
iad::ControllerParams<4> braked_z() {
  auto p = params();
  const iad::ControllerParams<4> paper = iad::paper_controller_params();
  p.model.gravity = paper.model.gravity;
  p.drive.force_constant[2] = paper.drive.force_constant[2];
  p.safety.brake = {false, false, true, false};
  p.safety.standstill_window = Vec<4>(0, 0, 0.02, 0);
  for (auto& row : p.safety.functions)
    row[2] = row[2] == StopFunction::SS2 ? StopFunction::SS1 : row[2];
  return p;
}

/// An ideal device around the controller: position and velocity follow the reference.
struct Rig {
  explicit Rig(const iad::ControllerParams<4>& p) : c(*iad::Controller<4>::create(p)) {
    f.has_velocity = true;
    f.position = Vec<4>(1, 1, 0.2, 0);
  }
  iad::CommandFrame<4> step(double force_x) {
    f.time = k++ * kT;
    f.force = Vec<4>(force_x, 0, 0, 0);
    last = c.step(f);
    f.position = last.position_reference;
    f.velocity = last.velocity_desired;
    return last;
  }
  /// Steps until the stop of every stopping axis has ended (or n periods).
  void settle(double force_x, int n = 3000) {
    for (int i = 0; i < n && (last.safety.ramping.any() || i < 5); ++i)
      step(force_x);
  }
  iad::Controller<4> c;
  iad::SensorFrame<4> f;
  iad::CommandFrame<4> last;
  int k{0};
};

double jerk_max(const std::vector<double>& a) {
  double j = 0.0;
  for (std::size_t k = 1; k < a.size(); ++k)
    j = std::max(j, std::fabs(a[k] - a[k - 1]) / kT);
  return j;
}

}  // namespace

TEST(SafetyFunctions, NanForceLatchesAnSs2RampWithinItsJerkThenSosAndAResetResumes) {
  const auto p = params();
  Rig r(p);
  for (int i = 0; i < 1000; ++i)
    r.step(150.0);  // moving at about v_sat
  const double v0 = r.last.velocity_desired[0];
  ASSERT_GT(v0, 0.5);
  r.f.force[0] = std::nan("");
  r.f.time = r.k++ * kT;
  r.last = r.c.step(r.f);
  EXPECT_TRUE(r.last.safety.latched.has(Fault::ForceInvalid));
  EXPECT_EQ(r.last.safety.mode, SafetyMode::Stopping);
  EXPECT_EQ(r.last.status, iad::Status::Fault);
  std::vector<double> a{r.last.acceleration_desired[0]};
  int steps = 0;
  while (r.last.safety.ramping.test(0) && steps < 10000) {
    const auto o = r.step(150.0);  // the operator keeps pushing: the stop ignores it
    a.push_back(o.acceleration_desired[0]);
    EXPECT_GE(o.acceleration_desired[0], -p.stop_deceleration(0) - 1e-9);
    EXPECT_NE(o.status, iad::Status::Ok) << "a stopping device never reports ok";
    ++steps;
  }
  EXPECT_LE(jerk_max(a), p.safety.stop_jerk[0] * (1 + 1e-9));
  // the ramp takes v0 / a plus the jerk phases, then stop_settle_time at measured standstill
  const double a_stop = p.stop_deceleration(0);
  EXPECT_LT(steps * kT, v0 / a_stop + a_stop / p.safety.stop_jerk[0] + 0.2 + 0.05);
  EXPECT_EQ(r.last.safety.mode, SafetyMode::Holding);
  EXPECT_TRUE(r.last.safety.holding.test(0));
  for (int i = 0; i < 500; ++i)
    EXPECT_EQ(r.step(150.0).velocity_desired[0], 0.0);
  EXPECT_TRUE(r.c.reset_faults());  // the force is valid again
  for (int i = 0; i < 200; ++i)
    r.step(150.0);
  EXPECT_GT(r.last.velocity_desired[0], 0.1);     // moves again after the reset
  EXPECT_GE(static_cast<int>(r.last.status), 0);  // ok or saturated: running
}

// a stop ramp starts from the command while the device is where the command is or behind it,
// and from the measured speed when that exceeds the command's by more than
// safety.ramp_start_tolerance (a device pushed or driven past its command); the current of a
// ramp restarted from the measured speed comes back through the power ramp: no period steps it
// by more than
// Δ_up = (M + p m_p,max) J_stop T / K_f
TEST(SafetyFunctions, AStopRampStartsFromTheMeasuredSpeedWhenTheDeviceIsNotWhereTheCommandIs) {
  const auto p = params();
  for (double apart : {0.05, 0.2, -0.2}) {
    Rig r(p);
    for (int i = 0; i < 1000; ++i)
      r.step(150.0);  // moving at about v_sat
    const double vd = r.last.velocity_desired[0];
    const Vec<4> u0 = r.last.current;
    r.f.force[0] = std::nan("");  // force-invalid: SS2
    r.f.velocity[0] = vd + apart;
    r.f.time = r.k++ * kT;
    r.last = r.c.step(r.f);
    ASSERT_TRUE(r.last.safety.ramping.test(0)) << apart;
    const bool from_measured = apart > p.safety.ramp_start_tolerance[0];
    EXPECT_EQ(r.last.velocity_desired[0], from_measured ? vd + apart : vd) << apart;
    const double m = p.model.mass[0] + p.model.payload_inertia[0] * p.model.payload_max;
    const double up = m * p.safety.stop_jerk[0] * kT / p.drive.force_constant[0];
    // a device behind its command is driven by the feedback as in any period (not a stop's step)
    if (from_measured) {
      EXPECT_LE(std::fabs(r.last.current[0] - u0[0]), std::max(up, 1e-9) + 1e-9) << apart;
    }
  }
}

// one sample far from the prediction (y 0.5 m off for one period) is rejected: it enters no
// state and is predicted over, counted, not a fault
TEST(SafetyFunctions, ARejectedEncoderSampleEntersNoStateAndIsNoStop) {
  Rig r(params());
  for (int i = 0; i < 500; ++i)
    r.step(100.0);
  const double y = r.f.position[1];
  r.f.position[1] += 0.5;  // y jumps 0.5 m in one period
  r.f.time = r.k++ * kT;
  const auto out = r.c.step(r.f);
  EXPECT_FALSE(out.safety.active.has(Fault::EncoderJump));
  EXPECT_FALSE(out.safety.any_latched());
  EXPECT_EQ(out.axes[1].cause, iad::Cause::PositionJump);
  EXPECT_NEAR(out.position_reference[1], y, 1e-12) << "the glitch is not the new reference";
  EXPECT_EQ(out.safety.mode, SafetyMode::Normal);
  r.f.position[1] = y;  // the next samples are right again
  for (int i = 0; i < 100; ++i)
    r.step(100.0);
  EXPECT_FALSE(r.last.safety.any_latched());
  EXPECT_GT(r.last.velocity_desired[0], 0.3) << "the operator still drives x";
}

// the encoder goes on 0.5 m off (its offset changed): after kResyncFrames consistent samples
// the new track is taken, 0.5 m from the prediction, beyond the jump threshold: encoder-jump,
// and the axis is stopped and held where it was re-acquired (SS1 here: then STO)
TEST(SafetyFunctions, AnEncoderOnANewTrackFarFromThePredictionStopsTheDevice) {
  auto p = params();
  p.safety.functions[static_cast<std::size_t>(Fault::EncoderJump)].fill(StopFunction::SS1);
  Rig r(p);
  for (int i = 0; i < 500; ++i)
    r.step(100.0);
  const double y = r.f.position[1] + 0.5;  // y at rest, read 0.5 m off from here on
  const auto step = [&](double fx) {
    r.f.time = r.k++ * kT;
    r.f.force = Vec<4>(fx, 0, 0, 0);
    r.f.position[1] = y;
    r.last = r.c.step(r.f);
    r.f.position = r.last.position_reference;
    r.f.velocity = r.last.velocity_desired;
    return r.last;
  };
  for (int k = 1; k < iad::InputCheck<4>::kResyncFrames; ++k) {
    const auto out = step(100.0);
    EXPECT_FALSE(out.safety.any_latched()) << "a rejected sample, predicted over";
    EXPECT_EQ(out.axes[1].cause, iad::Cause::PositionJump);
  }
  const auto out = step(100.0);
  EXPECT_TRUE(out.safety.latched.has(Fault::EncoderJump));
  EXPECT_EQ(out.safety.mode, SafetyMode::Stopping);
  EXPECT_NEAR(out.position_reference[1], y, 1e-12) << "held where it was re-acquired";
  for (int i = 0; i < 1500; ++i)
    step(100.0);
  EXPECT_EQ(r.last.safety.mode, SafetyMode::Stopped);
  EXPECT_EQ(r.last.current, Vec<4>::Zero());
  EXPECT_TRUE(r.c.reset_faults());
  step(0.0);
  EXPECT_EQ(r.c.safety().mode, SafetyMode::Normal);
}

// an encoder that keeps giving samples the motion cannot explain (every other one 5 mm off):
// input.rejections_max of them within input.rejection_window is encoder-jump
TEST(SafetyFunctions, EncoderSamplesRejectedTooOftenAreEncoderJump) {
  auto p = params();
  p.input.rejections_max = 4;
  Rig r(p);
  for (int i = 0; i < 200; ++i)
    r.step(100.0);
  int rejected = 0;
  for (int i = 0; i < 20 && !r.last.safety.any_latched(); ++i) {
    if (i % 2 == 0) r.f.position[1] += 0.02;
    r.step(100.0);
    rejected += r.last.axes[1].cause == iad::Cause::PositionJump;
  }
  EXPECT_TRUE(r.last.safety.latched.has(Fault::EncoderJump));
  EXPECT_EQ(rejected, p.input.rejections_max);
}

TEST(SafetyFunctions, ResetIsRefusedWhileTheCausePersists) {
  Rig r(params());
  r.step(0.0);
  for (int i = 0; i < 10; ++i) {
    r.f.time = r.k++ * kT;
    r.f.force[0] = INFINITY;
    r.last = r.c.step(r.f);
  }
  EXPECT_TRUE(r.last.safety.active.has(Fault::ForceInvalid));
  EXPECT_FALSE(r.c.reset_faults());
  r.step(0.0);
  EXPECT_TRUE(r.c.reset_faults());
}

TEST(SafetyFunctions, StaleFramesLatchAfterTheirCount) {
  Rig r(params());
  for (int i = 0; i < 10; ++i)
    r.step(10.0);
  const double t = r.f.time;
  for (int i = 0; i < 4; ++i) {
    r.f.time = t;
    EXPECT_FALSE(r.c.step(r.f).safety.latched.has(Fault::StaleFrame)) << i;
  }
  r.f.time = t;
  EXPECT_TRUE(r.c.step(r.f).safety.latched.has(Fault::StaleFrame));
}

TEST(SafetyFunctions, MissedPeriodsUseTheRealElapsedTimeAndBeyondTheLimitAreATimeJump) {
  auto p = params();
  Rig r(p);
  r.f.has_velocity = false;  // the controller differentiates the positions
  for (int i = 0; i < 300; ++i)
    r.step(60.0);
  const double v = r.last.velocity_desired[0];
  ASSERT_GT(v, 0.3);
  // 3 periods missing: the device moved 4 periods' worth; the estimate stays v (no kick)
  r.k += 3;
  r.f.position[0] += 3 * kT * v;
  const auto out = r.step(60.0);
  EXPECT_TRUE(out.safety.latched.empty());
  EXPECT_NEAR(out.velocity_measured[0], v, 0.01);
  EXPECT_LT(std::fabs(out.current[0] - r.c.params().drive.current_max[0]), 30.0);
  // 20 missing: more than missed_periods_max = 10, a time jump; the frame is not a reference
  r.k += 20;
  const auto jump = r.step(60.0);
  EXPECT_TRUE(jump.safety.latched.has(Fault::TimeJump));
  EXPECT_EQ(jump.frame_cause, iad::Cause::TimeJump);
  // frames that follow it at the period are a re-based clock after kResyncFrames: measured
  iad::CommandFrame<4> after;
  for (int i = 0; i < iad::InputCheck<4>::kResyncFrames + 2; ++i)
    after = r.step(60.0);
  EXPECT_EQ(after.frame_cause, iad::Cause::None);
  EXPECT_TRUE(after.safety.ramping.test(0) || after.safety.holding.test(0));
}

TEST(SafetyFunctions, OneFrameFarInTheFutureIsNoReferenceAndTheResetIsGranted) {
  Rig r(params());
  for (int i = 0; i < 100; ++i)
    r.step(50.0);
  r.f.time = 1e6;
  const auto bad = r.c.step(r.f);
  EXPECT_EQ(bad.frame_cause, iad::Cause::TimeJump);
  r.settle(0.0);
  EXPECT_EQ(r.last.frame_cause, iad::Cause::None) << "the true frames are measured";
  EXPECT_TRUE(r.c.reset_faults());
  r.step(50.0);
  EXPECT_EQ(r.last.safety.mode, SafetyMode::Normal);
}

TEST(SafetyFunctions, FollowingErrorLatchesOnlyAfterItsTime) {
  Rig r(params());
  for (int i = 0; i < 600; ++i)
    r.step(150.0);
  // the device stops following: the measured velocity stays 0 while v_d is about 0.7
  int steps = 0;
  while (!r.last.safety.any_latched() && steps < 1000) {
    r.f.time = r.k++ * kT;
    r.f.velocity.setZero();
    r.last = r.c.step(r.f);
    ++steps;
  }
  EXPECT_TRUE(r.last.safety.latched.has(Fault::FollowingError));
  EXPECT_NEAR(steps * kT, 0.5, 0.01);
}

TEST(SafetyFunctions, SlsWatchesTheMeasuredSpeed) {
  Rig r(params());
  for (int i = 0; i < 200; ++i)
    r.step(50.0);
  ASSERT_TRUE(r.last.safety.latched.empty());
  // pushed past what is commanded: the device runs at 0.8 m/s, above speed_limit 0.77
  r.f.time = r.k++ * kT;
  r.f.velocity[0] = 0.8;
  const auto out = r.c.step(r.f);
  EXPECT_TRUE(out.safety.latched.has(Fault::SpeedLimit));
  EXPECT_TRUE(out.safety.ramping.test(0));
}

TEST(SafetyFunctions, SlpTakesTheBrakingDistanceAndSdiLetsTheOperatorLeave) {
  iad::SafePositionParams<1> sp;
  sp.enabled = true;
  sp.lower.setConstant(0.0);
  sp.upper.setConstant(3.3);
  sp.tolerance.setConstant(0.03);
  sp.stop_decel.setConstant(2.5);
  sp.stop_jerk.setConstant(100.0);
  sp.reaction_time.setConstant(0.006);
  const auto slp = *iad::SafePosition<1>::create(sp);
  const iad::AxisMask all{1};
  // at 0.7 m/s: S = 0.7 * 0.006 + 0.49 / 5 + 0.7 * 2.5 / 200 = 0.0042 + 0.098 + 0.00875
  const double s = slp.braking_distance(0, 0.7);
  EXPECT_NEAR(s, 0.0042 + 0.098 + 0.00875, 1e-12);
  const Vec<1> v(0.7);
  EXPECT_FALSE(slp.step(Vec<1>(3.33 - s - 1e-6), v, all).violation.any());
  EXPECT_TRUE(slp.step(Vec<1>(3.33 - s + 1e-6), v, all).violation.any());
  // beyond the bound at rest: no violation, but only motion away from it (SDI)
  const auto rest = slp.step(Vec<1>(3.35), Vec<1>(0.0), all);
  EXPECT_FALSE(rest.violation.any());
  EXPECT_TRUE(rest.beyond_upper.test(0));
  EXPECT_FALSE(slp.step(Vec<1>(3.35), Vec<1>(-0.2), all).violation.any()) << "leaving";
  EXPECT_TRUE(slp.step(Vec<1>(3.35), Vec<1>(0.01), all).violation.any()) << "further out";
}

TEST(SafetyFunctions, BeyondABoundOnlyMotionAwayFromItIsCommanded) {
  auto p = params();
  p.virtual_limits.enabled = true;
  p.virtual_limits.lower = Vec<4>(0, 0, 0, -1.047);
  p.virtual_limits.upper = Vec<4>(3.3, 2.15, 0.52, 1.047);
  p.virtual_limits.margin = Vec<4>(0.06, 0.06, 0.03, 0.05);
  p.virtual_limits.band = Vec<4>(0.3, 0.3, 0.1, 0.4);
  p.saturation.limit = Vec<4>(0.7, 0.7, 0.35, 0.7);
  p.saturation.delta = Vec<4>(0.23, 0.23, 0.115, 0.23);
  p.safety.speed_limit = 1.1 * p.saturation.limit;
  Rig r(p);
  r.f.position = Vec<4>(3.4, 1, 0.2, 0);  // x beyond its upper bound by more than 0.03 m
  for (int i = 0; i < 300; ++i)
    r.step(100.0);  // pushed outward: nothing moves out
  EXPECT_LE(r.last.velocity_desired[0], 0.0);
  EXPECT_LE(r.last.position_reference[0], 3.4 + 1e-12);
  for (int i = 0; i < 300; ++i)
    r.step(-100.0);  // pulled back in: free
  EXPECT_LT(r.last.velocity_desired[0], -0.1);
}

TEST(SafetyFunctions, OverrunsBeyondTheLimitLatch) {
  Rig r(params());
  r.step(0.0);
  r.c.notify_overrun(3);
  EXPECT_FALSE(r.step(0.0).safety.any_latched());
  r.c.notify_overrun(3);  // 6 in this second > 5
  EXPECT_TRUE(r.step(0.0).safety.latched.has(Fault::Overrun));
}

TEST(SafetyFunctions, WarnReportsWithoutLatching) {
  auto p = params();
  p.safety.functions[static_cast<std::size_t>(Fault::ForceSaturated)].fill(StopFunction::Warn);
  Rig r(p);
  const auto out = r.step(460.0);  // above force_saturation 450, below force_max 500
  EXPECT_TRUE(out.safety.active.has(Fault::ForceSaturated));
  EXPECT_FALSE(out.safety.any_latched());
  EXPECT_EQ(out.safety.mode, SafetyMode::Normal);
}

TEST(SafetyFunctions, HandsOffRampsToRestWithinTheStopJerkAndAPushResumes) {
  auto p = params();
  p.safety.hands_off_enabled = true;
  Rig r(p);
  for (int i = 0; i < 500; ++i)
    r.step(100.0);
  int steps = 0;
  std::vector<double> a;
  while (std::fabs(r.last.velocity_desired[0]) > 1e-12 && steps < 3000) {
    a.push_back(r.step(0.5).acceleration_desired[0]);  // below hands_off_force 1.5 N
    ++steps;
  }
  EXPECT_LT(steps, 3000);
  for (int i = 0; i < 10; ++i)
    a.push_back(r.step(0.5).acceleration_desired[0]);
  EXPECT_NEAR(r.last.velocity_desired[0], 0.0, 1e-12) << "at rest, no overshoot";
  EXPECT_LE(jerk_max(a), p.safety.stop_jerk[0] * (1 + 1e-9));
  EXPECT_EQ(r.last.safety.mode, SafetyMode::HandsOff);
  EXPECT_FALSE(r.last.safety.any_latched());
  r.step(50.0);
  EXPECT_EQ(r.last.safety.mode, SafetyMode::Normal);
  for (int i = 0; i < 100; ++i)
    r.step(50.0);
  EXPECT_GT(r.last.velocity_desired[0], 0.05);
}

TEST(SafetyFunctions, RejectsBadParams) {
  iad::SafetyParams<4> s;
  s.stale_frames_max = 0;
  EXPECT_FALSE(iad::SafetyMonitor<4>::create(s, kT));
  s = {};
  s.following_error_time = 0.0;
  EXPECT_FALSE(iad::SafetyMonitor<4>::create(s, kT));
  s = {};
  s.functions[static_cast<std::size_t>(Fault::EmergencyStop)][1] = StopFunction::SS2;
  EXPECT_FALSE(iad::SafetyMonitor<4>::create(s, kT)) << "an emergency stop is ss1 or sto";
}

namespace {

/// One period in which x follows its reference and z sinks at `v` by itself.
void sink_step(Rig& r, double v) {
  r.f.time = r.k++ * kT;
  r.f.force = Vec<4>(80, 0, 0, 0);
  r.f.position[0] = r.last.position_reference[0];
  r.f.velocity[0] = r.last.velocity_desired[0];
  r.f.velocity[2] = -v;
  r.f.position[2] -= v * kT;
  r.last = r.c.step(r.f);
}

/// Steps at rest until every brake of the enable has opened.
void power_up(Rig& r) {
  for (int i = 0; i < 200; ++i)
    r.step(0.0);
  ASSERT_FALSE(r.last.brake.test(2)) << "z released once its drive holds the weight";
}

}  // namespace

TEST(SafetyFunctions, AtEnableABrakeOpensOnlyOnceTheDriveHoldsTheGravity) {
  const auto p = braked_z();
  Rig r(p);
  const double hold = 150.0 * 9.81 / 200.0;
  int released_at = -1;
  for (int i = 0; i < 200; ++i) {
    const auto out = r.step(0.0);
    if (!out.brake.test(2) && released_at < 0) released_at = i;
    if (out.brake.test(2)) {
      EXPECT_EQ(out.velocity_desired[2], 0.0);
    }
    if (released_at < 0) {
      EXPECT_LE(out.current[2], hold + 1e-9);
    }
  }
  ASSERT_GT(released_at, 0);
  const double step = p.drive.current_max[2] * kT / p.safety.invalid_frame_ramp_time;
  EXPECT_GE(released_at, static_cast<int>(hold / step)) << "the current ramps up first";
  EXPECT_NEAR(r.last.current[2], hold, 1e-6);
}

TEST(SafetyFunctions, StandstillStopsAnAxisThatMovesByItselfAndBrakesItAtOnce) {
  // 0.4 m/s is beyond z's following-error bound (0.3 m/s); the others are below it
  for (double v : {0.4, 0.25, 0.1, 0.01}) {
    Rig r(braked_z());
    power_up(r);
    for (int i = 0; i < 200; ++i)
      r.step(80.0);  // x moves, z stands still
    ASSERT_GT(r.last.velocity_desired[0], 0.1);
    ASSERT_TRUE(r.last.safety.latched.empty());
    int k = 0;
    while (!r.last.safety.latched.has(Fault::Standstill) && k < 5000) {
      sink_step(r, v);
      ++k;
    }
    ASSERT_TRUE(r.last.safety.latched.has(Fault::Standstill)) << v;
    // e = v t passes the 0.02 m window at t = 0.02 / v
    EXPECT_NEAR(k * kT, 0.02 / v, 0.0041) << v;
    EXPECT_EQ(r.last.safety.mode, SafetyMode::Stopping);
    EXPECT_TRUE(r.last.brake.test(2)) << v << " m/s: z moved by itself, braked at once";
    EXPECT_FALSE(r.last.brake.test(0)) << "x has no brake";
    // still sinking (the brake has not yet acted): a reset is refused
    sink_step(r, v);
    EXPECT_TRUE(r.last.safety.active.has(Fault::Standstill)) << v;
    EXPECT_FALSE(r.c.reset_faults()) << v;
    for (int i = 0; i < 3; ++i)  // held by its brake: z at rest (the monitor sees it late)
      EXPECT_TRUE(r.step(0.0).brake.test(2));
    EXPECT_FALSE(r.last.safety.active.has(Fault::Standstill));
    EXPECT_TRUE(r.c.reset_faults()) << v;
  }
}

TEST(SafetyFunctions, NeitherAStaleFrameNorAReEnableReleasesABrakedStop) {
  Rig r(braked_z());
  power_up(r);
  r.f.force[1] = std::nan("");  // a stop: z's is SS1 (brake, then STO)
  r.f.time = r.k++ * kT;
  r.last = r.c.step(r.f);
  r.settle(0.0);
  for (int i = 0; i < 200; ++i)
    r.step(0.0);
  ASSERT_TRUE(r.last.safety.torque_off.test(2));
  ASSERT_TRUE(r.last.brake.test(2));
  ASSERT_EQ(r.last.current[2], 0.0);
  // re-enabled while stopped: z stays braked, without current
  r.c.reset();
  for (int i = 0; i < 100; ++i) {
    const auto out = r.step(0.0);
    EXPECT_TRUE(out.brake.test(2));
    EXPECT_EQ(out.current[2], 0.0);
  }
  // a stale frame just after the reset: the brake stays on
  ASSERT_TRUE(r.c.reset_faults());
  const auto held = r.c.step(r.f);  // the same time again
  EXPECT_LT(static_cast<int>(held.status), 0);
  EXPECT_TRUE(held.brake.test(2));
  // fresh frames: z's current ramps back to its weight, then the brake opens
  const double hold = 150.0 * 9.81 / 200.0;
  bool opened = false;
  for (int i = 0; i < 200 && !opened; ++i) {
    const auto out = r.step(0.0);
    opened = !out.brake.test(2);
    if (opened) {
      EXPECT_NEAR(out.current[2], hold, 1e-6);
    }
  }
  EXPECT_TRUE(opened);
}

TEST(SafetyFunctions, Ss1BrakesAWeightCarryingAxisBeforeItsCurrentIsRemoved) {
  for (bool has_brake : {true, false}) {
    auto p = braked_z();
    p.safety.brake[2] = has_brake;
    Rig r(p);
    power_up(r);
    for (int i = 0; i < 300; ++i)
      r.step(80.0);
    r.f.force[1] = std::nan("");  // no force on y: a stop
    r.f.time = r.k++ * kT;
    r.last = r.c.step(r.f);
    ASSERT_EQ(r.last.safety.mode, SafetyMode::Stopping);
    const double hold = 150.0 * 9.81 / p.drive.force_constant[2];
    int braked = -1;
    for (int i = 0; i < 2000; ++i) {
      const auto out = r.step(80.0);
      if (out.brake.test(2) && braked < 0) braked = 0;
      if (braked >= 0) ++braked;
      if (!out.safety.torque_off.test(2)) {
        if (i > 10) {
          EXPECT_NEAR(out.current[2], hold, 1e-6) << "the drive holds z";
        }
        continue;
      }
      EXPECT_TRUE(has_brake) << "no brake: z never loses its current";
      EXPECT_GT(braked * kT, p.safety.brake_engage_time) << "the brake holds first";
      EXPECT_EQ(out.current[2], 0.0);
    }
    EXPECT_EQ(r.last.brake.test(2), has_brake);
    EXPECT_FALSE(r.last.brake.test(0));
    EXPECT_TRUE(r.last.safety.holding.test(0)) << "x: SS2, held with power";
  }
}

TEST(SafetyFunctions, StoRemovesTheCurrentAtOnceAndEngagesTheBrake) {
  auto p = braked_z();
  p.safety.functions[static_cast<std::size_t>(Fault::EmergencyStop)].fill(StopFunction::STO);
  Rig r(p);
  power_up(r);
  for (int i = 0; i < 300; ++i)
    r.step(80.0);
  r.f.estop = true;
  const auto out = r.step(80.0);
  EXPECT_TRUE(out.safety.latched.has(Fault::EmergencyStop));
  EXPECT_EQ(out.current, Vec<4>::Zero());
  EXPECT_TRUE(out.brake.test(2));
  EXPECT_EQ(out.safety.mode, SafetyMode::Stopped);
  EXPECT_FALSE(r.c.reset_faults()) << "refused while the emergency stop is pressed";
  r.f.estop = false;
  r.step(0.0);
  EXPECT_TRUE(r.c.reset_faults());
}

TEST(SafetyFunctions, AnEmergencyStopIsAnSs1ThatLatches) {
  Rig r(braked_z());
  power_up(r);
  for (int i = 0; i < 300; ++i)
    r.step(80.0);
  r.f.estop = true;
  r.step(80.0);
  EXPECT_TRUE(r.last.safety.latched.has(Fault::EmergencyStop));
  EXPECT_TRUE(r.last.safety.ramping.test(0));
  r.f.estop = false;  // released: still latched
  r.settle(80.0);
  for (int i = 0; i < 200; ++i)
    r.step(80.0);
  EXPECT_TRUE(r.last.safety.torque_off.test(0)) << "ss1: power off once at rest";
  EXPECT_EQ(r.last.current[0], 0.0);
  EXPECT_TRUE(r.c.reset_faults());
}

TEST(SafetyFunctions, ReleasingTheEnablingInputStopsAndHoldsAndHoldingItAgainResumes) {
  Rig r(params());
  for (int i = 0; i < 300; ++i)
    r.step(80.0);
  r.f.enabling = false;
  r.settle(80.0);
  for (int i = 0; i < 200; ++i)
    r.step(80.0);
  EXPECT_TRUE(r.last.safety.holding.test(0)) << "ss2: stopped with power, SOS";
  EXPECT_EQ(r.last.velocity_desired[0], 0.0);
  EXPECT_FALSE(r.last.safety.any_latched()) << "the enabling input does not latch";
  EXPECT_NE(r.last.status, iad::Status::Ok);
  r.f.enabling = true;
  for (int i = 0; i < 200; ++i)
    r.step(80.0);
  EXPECT_EQ(r.last.safety.mode, SafetyMode::Normal);
  EXPECT_GT(r.last.velocity_desired[0], 0.1);
}

TEST(SafetyFunctions, EveryCommandFrameCarriesTheNextSequenceNumber) {
  Rig r(params());
  std::uint32_t last = r.step(0.0).sequence;
  for (int i = 0; i < 10; ++i) {
    if (i == 5) r.f.time = std::nan("");  // held frames count too
    const auto out = i == 5 ? r.c.step(r.f) : r.step(0.0);
    EXPECT_EQ(out.sequence, last + 1);
    last = out.sequence;
  }
}

// an emergency stop whose function is STO removes the current at once, frames valid or not
TEST(SafetyFunctions, AnStoEmergencyStopActsAtOnceEvenWhileFramesAreFrozen) {
  auto p = params();
  p.safety.functions[static_cast<std::size_t>(Fault::EmergencyStop)].fill(StopFunction::STO);
  Rig r(p);
  for (int i = 0; i < 300; ++i)
    r.step(80.0);
  ASSERT_GT(std::fabs(r.last.current[0]), 0.5);
  r.f.estop = true;
  const auto out = r.c.step(r.f);  // the same time again: a frozen frame
  EXPECT_LT(static_cast<int>(out.status), 0);
  EXPECT_EQ(out.current, Vec<4>::Zero());
  EXPECT_TRUE(out.safety.torque_off.test(0));
}
