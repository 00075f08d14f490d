#include "iad/core/safety_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "iad/core/controller.hpp"

using iad::Fault;
using iad::SafetyMode;
using iad::Vec;

namespace {

iad::ControllerParams<4> params() {
  iad::ControllerParams<4> p;
  p.type = iad::ControllerType::ComputedTorque;
  p.input.position_min.setConstant(-10.0);
  p.input.position_max.setConstant(10.0);
  p.model.mass = Vec<4>(507, 356, 150, 30);
  p.safety.hands_off_enabled = false;
  return p;
}

/// An ideal device around the controller: position and velocity follow the reference.
struct Rig {
  explicit Rig(const iad::ControllerParams<4>& p) : c(*iad::Controller<4>::create(p)) {
    f.has_velocity = true;
  }
  iad::CommandFrame<4> step(double force_x) {
    f.time = k++ * 0.002;
    f.force = Vec<4>(force_x, 0, 0, 0);
    last = c.step(f);
    f.position = last.position_reference;
    f.velocity = last.velocity_desired;
    return last;
  }
  iad::Controller<4> c;
  iad::SensorFrame<4> f;
  iad::CommandFrame<4> last;
  int k{0};
};

}  // namespace

TEST(SafetyMonitor, NanForceLatchesAHoldThatRampsToRestAtTheDecelerationLimit) {
  Rig r(params());
  for (int i = 0; i < 1000; ++i)
    r.step(150.0);  // moving at about v_sat
  const double v0 = r.last.velocity_desired[0];
  ASSERT_GT(v0, 0.5);
  r.f.force[0] = std::nan("");
  r.f.time = r.k++ * 0.002;
  auto out = r.c.step(r.f);
  EXPECT_TRUE(out.safety.latched.has(Fault::ForceInvalid));
  EXPECT_EQ(out.safety.mode, SafetyMode::Holding);
  double v = out.velocity_desired[0];
  int steps = 0;
  while (v > 0.0 && steps < 10000) {
    const auto o = r.step(150.0);  // the operator keeps pushing: the hold ignores it
    EXPECT_GE((o.velocity_desired[0] - v) / 0.002, -3.0 - 1e-9);  // never harder than a⁻
    v = o.velocity_desired[0];
    ++steps;
  }
  EXPECT_EQ(v, 0.0);
  EXPECT_LT(steps * 0.002, v0 / 2.0 + 0.3);  // about v0 / a⁻ plus the transition
  for (int i = 0; i < 500; ++i)
    EXPECT_EQ(r.step(150.0).velocity_desired[0], 0.0);
  EXPECT_TRUE(r.c.reset_faults());  // the force is valid again
  for (int i = 0; i < 200; ++i)
    r.step(150.0);
  EXPECT_GT(r.last.velocity_desired[0], 0.1);  // moves again after the reset
}

TEST(SafetyMonitor, EncoderJumpStopsThenRemovesTheCurrent) {
  Rig r(params());
  for (int i = 0; i < 500; ++i)
    r.step(100.0);
  r.f.position[1] += 0.5;  // y jumps 0.5 m in one period
  r.f.time = r.k++ * 0.002;
  auto out = r.c.step(r.f);
  EXPECT_TRUE(out.safety.latched.has(Fault::EncoderJump));
  EXPECT_EQ(out.safety.mode, SafetyMode::Stopping);
  int steps = 0;
  while (r.last.safety.mode != SafetyMode::Stopped && steps < 5000) {
    r.step(100.0);
    ++steps;
  }
  EXPECT_EQ(r.last.safety.mode, SafetyMode::Stopped);
  EXPECT_EQ(r.last.current, Vec<4>::Zero());
  EXPECT_EQ(r.last.velocity_desired, Vec<4>::Zero());
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(r.step(100.0).current, Vec<4>::Zero());
  EXPECT_TRUE(r.c.reset_faults());
  EXPECT_EQ(r.c.safety().mode, SafetyMode::Normal);
}

TEST(SafetyMonitor, ResetIsRefusedWhileTheCausePersists) {
  Rig r(params());
  r.step(0.0);
  for (int i = 0; i < 10; ++i) {
    r.f.time = r.k++ * 0.002;
    r.f.force[0] = INFINITY;
    r.last = r.c.step(r.f);
  }
  EXPECT_TRUE(r.last.safety.active.has(Fault::ForceInvalid));
  EXPECT_FALSE(r.c.reset_faults());
  r.step(0.0);
  EXPECT_TRUE(r.c.reset_faults());
}

TEST(SafetyMonitor, StaleFramesStopAfterTheirCount) {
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

TEST(SafetyMonitor, MissedPeriodsBeyondTheLimitHold) {
  Rig r(params());
  for (int i = 0; i < 10; ++i)
    r.step(10.0);
  r.k += 5;  // 5 periods missing: tolerated
  EXPECT_TRUE(r.step(10.0).safety.latched.empty());
  r.k += 20;  // 20 missing: more than missed_periods_max = 10
  const auto out = r.step(10.0);
  EXPECT_TRUE(out.safety.latched.has(Fault::MissedPeriods));
  EXPECT_EQ(out.safety.mode, SafetyMode::Holding);
}

TEST(SafetyMonitor, FollowingErrorStopsOnlyAfterItsTime) {
  Rig r(params());
  for (int i = 0; i < 600; ++i)
    r.step(150.0);
  // the device stops following: the measured velocity stays 0 while v_d is about 0.7
  int steps = 0;
  while (!r.last.safety.any_latched() && steps < 1000) {
    r.f.time = r.k++ * 0.002;
    r.f.velocity.setZero();
    r.last = r.c.step(r.f);
    ++steps;
  }
  EXPECT_TRUE(r.last.safety.latched.has(Fault::FollowingError));
  EXPECT_NEAR(steps * 0.002, 0.5, 0.01);
}

TEST(SafetyMonitor, BoundViolationStops) {
  auto p = params();
  p.virtual_limits.enabled = true;
  p.virtual_limits.lower = Vec<4>(0, 0, 0, -1.047);
  p.virtual_limits.upper = Vec<4>(3.3, 2.15, 0.52, 1.047);
  p.virtual_limits.margin = Vec<4>(0.06, 0.06, 0.03, 0.05);
  p.virtual_limits.band = Vec<4>(0.3, 0.3, 0.1, 0.4);
  p.saturation.limit = Vec<4>(0.7, 0.7, 0.35, 0.7);
  p.saturation.delta = Vec<4>(0.23, 0.23, 0.115, 0.23);
  Rig r(p);
  r.f.position = Vec<4>(1, 1, 0.2, 0);
  r.step(0.0);
  r.f.position[2] = 0.6;  // z beyond its upper bound by more than 0.03 m (a 0.4 m jump too)
  r.f.time = r.k++ * 0.002;
  const auto out = r.c.step(r.f);
  EXPECT_TRUE(out.safety.latched.has(Fault::BoundViolation));
  EXPECT_EQ(out.safety.mode, SafetyMode::Stopping);
}

TEST(SafetyMonitor, OverrunsBeyondTheLimitHold) {
  Rig r(params());
  r.step(0.0);
  r.c.notify_overrun(3);
  EXPECT_FALSE(r.step(0.0).safety.any_latched());
  r.c.notify_overrun(3);  // 6 in this second > 5
  EXPECT_TRUE(r.step(0.0).safety.latched.has(Fault::Overrun));
}

TEST(SafetyMonitor, WarnReportsWithoutLatching) {
  auto p = params();
  p.safety.on_force_saturated = iad::Reaction::Warn;
  Rig r(p);
  const auto out = r.step(460.0);  // above force_saturation 450, below force_max 500
  EXPECT_TRUE(out.safety.active.has(Fault::ForceSaturated));
  EXPECT_FALSE(out.safety.any_latched());
  EXPECT_EQ(out.safety.mode, SafetyMode::Normal);
}

TEST(SafetyMonitor, HandsOffBringsToRestAndAPushResumes) {
  auto p = params();
  p.safety.hands_off_enabled = true;
  Rig r(p);
  for (int i = 0; i < 500; ++i)
    r.step(100.0);
  int steps = 0;
  while (r.last.safety.mode != SafetyMode::HandsOff && steps < 1000) {
    r.step(0.5);  // below hands_off_force 1.5 N
    ++steps;
  }
  EXPECT_NEAR(steps * 0.002, 0.5, 0.01);
  for (int i = 0; i < 1000; ++i)
    r.step(0.5);
  EXPECT_EQ(r.last.velocity_desired[0], 0.0);
  EXPECT_FALSE(r.last.safety.any_latched());
  r.step(50.0);
  EXPECT_EQ(r.last.safety.mode, SafetyMode::Normal);
  for (int i = 0; i < 100; ++i)
    r.step(50.0);
  EXPECT_GT(r.last.velocity_desired[0], 0.05);
}

TEST(SafetyMonitor, RejectsBadParams) {
  iad::SafetyParams<4> s;
  s.stale_frames_max = 0;
  EXPECT_FALSE(iad::SafetyMonitor<4>::create(s, 0.002));
  s = {};
  s.following_error_time = 0.0;
  EXPECT_FALSE(iad::SafetyMonitor<4>::create(s, 0.002));
}

namespace {

/// z carries a weight (model gravity) and has a holding brake.
iad::ControllerParams<4> braked_z() {
  auto p = params();
  p.model.gravity = Vec<4>(0, 0, 9.81, 0);
  p.safety.brake = {false, false, true, false};
  p.safety.standstill_window = Vec<4>(0, 0, 0.02, 0);
  return p;
}

}  // namespace

namespace {

/// One period in which x follows its reference and z sinks at `v` by itself.
void sink_step(Rig& r, double v) {
  r.f.time = r.k++ * 0.002;
  r.f.force = Vec<4>(80, 0, 0, 0);
  r.f.position[0] = r.last.position_reference[0];
  r.f.velocity[0] = r.last.velocity_desired[0];
  r.f.velocity[2] = -v;
  r.f.position[2] -= v * 0.002;
  r.last = r.c.step(r.f);
}

}  // namespace

TEST(SafetyMonitor, StandstillStopsAnAxisThatMovesByItselfAndBrakesItAtOnce) {
  // 0.4 m/s is beyond z's following-error bound (0.3 m/s); the others are below it
  for (double v : {0.4, 0.25, 0.1, 0.01}) {
    Rig r(braked_z());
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
    // e = v t passes the 0.02 m window at t = 0.02 / v; the monitor latches one period later
    const double t = 0.02 / v;
    EXPECT_NEAR(k * 0.002, t + 0.002, 0.0041) << v;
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

TEST(SafetyMonitor, NeitherAStaleFrameNorAReEnableReleasesABrakedStop) {
  Rig r(braked_z());
  for (int i = 0; i < 100; ++i)
    r.step(0.0);
  r.f.position[1] += 0.5;  // a stop
  for (int i = 0; i < 1000; ++i)
    r.step(0.0);
  ASSERT_EQ(r.last.safety.mode, SafetyMode::Stopped);
  ASSERT_TRUE(r.last.brake.test(2));
  ASSERT_EQ(r.last.current[2], 0.0);
  // re-enabled while stopped: z stays braked, without current
  r.c.reset();
  for (int i = 0; i < 100; ++i) {
    const auto out = r.step(0.0);
    EXPECT_TRUE(out.brake.test(2));
    EXPECT_EQ(out.current[2], 0.0);
  }
  // a stale frame just after the reset repeats the zero current: the brake stays on
  ASSERT_TRUE(r.c.reset_faults());
  const auto held = r.c.step(r.f);  // the same time again
  EXPECT_EQ(held.status, iad::Status::InvalidInput);
  EXPECT_EQ(held.current[2], 0.0);
  EXPECT_TRUE(held.brake.test(2));
  // the next fresh frame gives z its current back and releases the brake together
  const auto fresh = r.step(0.0);
  EXPECT_FALSE(fresh.brake.test(2));
  EXPECT_NEAR(fresh.current[2], 150.0 * 9.81 / r.c.params().drive.force_constant[2], 1e-6);
}

TEST(SafetyMonitor, AStopBrakesAWeightCarryingAxisBeforeItsCurrentIsRemoved) {
  for (bool has_brake : {true, false}) {
    auto p = braked_z();
    p.safety.brake[2] = has_brake;
    Rig r(p);
    for (int i = 0; i < 300; ++i)
      r.step(80.0);
    r.f.position[1] += 0.5;  // y jumps: a stop
    r.f.time = r.k++ * 0.002;
    r.last = r.c.step(r.f);
    ASSERT_EQ(r.last.safety.mode, SafetyMode::Stopping);
    const double hold = 150.0 * 9.81 / p.drive.force_constant[2];
    int periods_braked = -1;
    for (int i = 0; i < 2000; ++i) {
      const auto out = r.step(80.0);
      if (out.brake.test(2) && periods_braked < 0) periods_braked = 0;
      if (periods_braked >= 0) ++periods_braked;
      if (out.safety.mode != SafetyMode::Stopped) continue;
      EXPECT_EQ(out.current[0], 0.0);
      EXPECT_EQ(out.current[1], 0.0);
      if (!has_brake) {
        EXPECT_NEAR(out.current[2], hold, 1e-6) << "no brake: z keeps holding its weight";
      } else if (periods_braked * 0.002 <= p.safety.brake_engage_time) {
        EXPECT_NEAR(out.current[2], hold, 1e-6) << "the drive holds until the brake does";
      } else {
        EXPECT_EQ(out.current[2], 0.0) << "braked: z's current removed";
      }
    }
    EXPECT_EQ(r.last.safety.mode, SafetyMode::Stopped);
    EXPECT_EQ(r.last.brake.test(2), has_brake);
    EXPECT_FALSE(r.last.brake.test(0));
    if (has_brake) {
      EXPECT_GT(periods_braked * 0.002, p.safety.brake_engage_time);
    }
    ASSERT_TRUE(r.c.reset_faults());
    const auto resumed = r.step(0.0);
    EXPECT_FALSE(resumed.brake.test(2)) << "released when the fault is reset";
    EXPECT_NEAR(resumed.current[2], hold, 1e-6);
  }
}

TEST(SafetyMonitor, AHoldBrakesTheAxisButKeepsItsCurrent) {
  auto p = braked_z();
  p.safety.on_encoder_jump = iad::Reaction::Hold;
  Rig r(p);
  r.step(0.0);
  r.f.position[1] += 0.5;
  r.f.time = r.k++ * 0.002;
  r.last = r.c.step(r.f);
  ASSERT_EQ(r.last.safety.mode, SafetyMode::Holding);
  bool braked = false;
  for (int i = 0; i < 500; ++i) {
    const auto out = r.step(0.0);
    braked = braked || out.brake.test(2);
    EXPECT_GT(out.current[2], 0.0);
  }
  EXPECT_TRUE(braked);
  EXPECT_TRUE(r.last.brake.test(2));
}
