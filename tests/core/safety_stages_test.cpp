// The safety stages alone, on hand-built inputs: SafeSpeed (SLS), BrakeControl (SBC), SafeStop
// (SS1, SS2 with SOS, STO) and SafetyMonitor::observe (detection, latching, the function per
// axis). The periods are hand-computed; the time step is a power of two (1/64 s or 1/16 s) so
// that the timers' sums are exact and a count of periods is a count, not a rounding.
// What these stages do together inside the controller: safety_functions_test.cpp; what the
// device does under each fault: tests/sim/fault_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "iad/core/brake_control.hpp"
#include "iad/core/safe_limits.hpp"
#include "iad/core/safe_stop.hpp"
#include "iad/core/safety_monitor.hpp"

using iad::AxisMask;
using iad::AxisStop;
using iad::Fault;
using iad::StopFunction;
using iad::Vec;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

AxisMask mask(std::initializer_list<int> axes) {
  AxisMask m;
  for (int i : axes)
    m.set(i);
  return m;
}

AxisMask all4() {
  return mask({0, 1, 2, 3});
}

}  // namespace

// ------------------------------------------------------------------------------------------
// SLS

TEST(SafeSpeed, FlagsOnlyMeasuredAxesStrictlyAboveTheirLimit) {
  auto sls = iad::SafeSpeed<4>::create(Vec<4>(0.77, 0.77, 0.5, 1.0));
  ASSERT_TRUE(sls);
  // at the limit: no; just above: yes; above but unmeasured: no; NaN: no (the input check's)
  const AxisMask over = sls->step(Vec<4>(0.77, -0.7701, 0.9, kNan), mask({0, 1, 3}));
  EXPECT_EQ(over.bits, mask({1}).bits);
  EXPECT_EQ(sls->step(Vec<4>(-0.78, 0.0, -0.51, 1.01), all4()).bits, mask({0, 2, 3}).bits);
  EXPECT_FALSE(sls->step(Vec<4>::Zero(), all4()).any());
}

TEST(SafeSpeed, RefusesALimitThatIsNotPositive) {
  EXPECT_FALSE(iad::SafeSpeed<2>::create(Vec<2>(0.7, 0.0)));
  EXPECT_FALSE(iad::SafeSpeed<2>::create(Vec<2>(-1.0, 0.7)));
  EXPECT_FALSE(iad::SafeSpeed<2>::create(Vec<2>(kNan, 0.7)));
}

// ------------------------------------------------------------------------------------------
// SBC

TEST(BrakeControl, StartsEngagedAndReleasesOnlyAfterTheEngageTime) {
  // t_b = 1/8 s at dt = 1/64 s: the state must last 8 periods after the change
  auto b = iad::BrakeControl<2>::create(mask({1}), 0.125);
  ASSERT_TRUE(b);
  const double dt = 1.0 / 64.0;
  // power-up: axis 1 braked and holding; axis 0 has no brake and is always released
  auto out = b->step(mask({1}), true, dt);
  EXPECT_EQ(out.brake.bits, mask({1}).bits);
  EXPECT_EQ(out.holds.bits, mask({1}).bits);
  EXPECT_EQ(out.released.bits, mask({0}).bits);
  // the release: period 1 changes the command (timer 0), period 9 has lasted 8 periods
  for (int k = 1; k <= 9; ++k) {
    out = b->step(AxisMask{}, true, dt);
    EXPECT_FALSE(out.brake.test(1)) << k;
    EXPECT_FALSE(out.holds.test(1)) << k;
    EXPECT_EQ(out.released.test(1), k == 9) << k;
  }
  // braked again: commanded at once, holding 8 periods later
  for (int k = 1; k <= 9; ++k) {
    out = b->step(mask({0, 1}), true, dt);
    EXPECT_TRUE(out.brake.test(1)) << k;
    EXPECT_FALSE(out.released.test(1)) << k;
    EXPECT_EQ(out.holds.test(1), k == 9) << k;
    EXPECT_FALSE(out.brake.test(0));  // no brake: never commanded
  }
}

TEST(BrakeControl, NeverReleasesInAPeriodThatWasNotMeasured) {
  auto b = iad::BrakeControl<1>::create(mask({0}), 0.125);
  ASSERT_TRUE(b);
  for (int k = 0; k < 20; ++k) {
    const auto out = b->step(AxisMask{}, false, 1.0 / 64.0);  // not wanted, but unmeasured
    EXPECT_TRUE(out.brake.test(0));
    EXPECT_TRUE(out.holds.test(0));
  }
  // measured again: the release starts from there
  EXPECT_FALSE(b->step(AxisMask{}, true, 1.0 / 64.0).brake.test(0));
}

TEST(BrakeControl, AnEngageTimeOfZeroActsWithinThePeriod) {
  auto b = iad::BrakeControl<1>::create(mask({0}), 0.0);
  ASSERT_TRUE(b);
  EXPECT_TRUE(b->step(AxisMask{}, true, 0.002).released.test(0));
  EXPECT_TRUE(b->step(mask({0}), true, 0.002).holds.test(0));
}

TEST(BrakeControl, RefusesAnEngageTimeOutsideZeroToOneSecond) {
  EXPECT_FALSE(iad::BrakeControl<1>::create(mask({0}), -0.01));
  EXPECT_FALSE(iad::BrakeControl<1>::create(mask({0}), 1.5));
  EXPECT_FALSE(iad::BrakeControl<1>::create(mask({0}), kNan));
}

// ------------------------------------------------------------------------------------------
// SS1, SS2, SOS, STO

namespace {

constexpr double kDt = 1.0 / 16.0;  // settle time 1/4 s: 4 periods at rest

iad::SafeStopParams<2> stop_params() {
  iad::SafeStopParams<2> p;
  p.standstill_velocity.setConstant(0.005);
  p.settle_time = 0.25;
  p.sos_window.setConstant(0.0625);
  return p;
}

struct StopRig {
  iad::SafeStop<2> stop;
  iad::SafeStop<2>::Input in;
  StopRig(const iad::SafeStopParams<2>& p) : stop(*iad::SafeStop<2>::create(p)) {
    in.measured = mask({0, 1});
    in.dt = kDt;
  }
  iad::SafeStop<2>::Output step(StopFunction f0, StopFunction f1 = StopFunction::Warn) {
    in.request = {f0, f1};
    return stop.step(in);
  }
};

}  // namespace

TEST(SafeStop, Ss2RampsThenHoldsWhereTheDeviceIsAndEngagesSosAfterTheSettleTime) {
  StopRig r(stop_params());
  r.in.position = Vec<2>(1.0, 2.0);
  r.in.velocity = Vec<2>(0.4, 0.0);
  // the request starts a ramp from the command (no resync: the axis was measured)
  auto out = r.step(StopFunction::SS2);
  EXPECT_EQ(out.state[0], AxisStop::Ramping);
  EXPECT_EQ(out.state[1], AxisStop::Normal);
  EXPECT_TRUE(out.started.test(0));
  EXPECT_FALSE(out.resync.test(0));
  // ramping while the command is not at rest
  r.in.velocity[0] = 0.1;
  out = r.step(StopFunction::SS2);
  EXPECT_EQ(out.state[0], AxisStop::Ramping);
  EXPECT_FALSE(out.started.test(0));
  // the ramp's command at rest: hold at the measured position
  r.in.ramp_done = mask({0});
  r.in.position[0] = 1.25;
  r.in.velocity[0] = 0.0;
  out = r.step(StopFunction::SS2);
  EXPECT_EQ(out.state[0], AxisStop::Holding);
  EXPECT_EQ(out.hold_position[0], 1.25);
  // SOS engages after 4 periods at rest (1/4 s); before that, leaving the window is no
  // violation; after it, 1/16 m is allowed and 0.0626 m is not
  r.in.position[0] = 1.25 + 0.1;
  for (int k = 1; k <= 3; ++k) {
    out = r.step(StopFunction::SS2);
    EXPECT_EQ(out.state[0], AxisStop::Holding) << k;
    EXPECT_FALSE(out.sos_violation.test(0)) << k;
  }
  r.in.position[0] = 1.25 + 0.0625;
  out = r.step(StopFunction::SS2);  // the 4th period at rest: engaged, inside the window
  EXPECT_EQ(out.state[0], AxisStop::Holding);
  EXPECT_FALSE(out.sos_violation.test(0));
  r.in.position[0] = 1.25 + 0.0626;
  out = r.step(StopFunction::SS2);
  EXPECT_TRUE(out.sos_violation.test(0));
  EXPECT_EQ(out.state[0], AxisStop::Ramping);  // resist again, from the measured state
  EXPECT_TRUE(out.started.test(0));
}

TEST(SafeStop, MotionAboveStandstillRestartsTheSettleTime) {
  StopRig r(stop_params());
  r.in.ramp_done = mask({0});
  r.step(StopFunction::SS1);  // ramping
  r.step(StopFunction::SS1);  // holding
  // 3 periods still, one at 6 mm/s, then 4 still: STO on the 4th of those (no brake)
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(r.step(StopFunction::SS1).state[0], AxisStop::Holding);
  r.in.velocity[0] = 0.006;
  EXPECT_EQ(r.step(StopFunction::SS1).state[0], AxisStop::Holding);
  r.in.velocity[0] = -0.005;  // at the threshold counts as still
  for (int k = 1; k <= 4; ++k) {
    EXPECT_EQ(r.step(StopFunction::SS1).state[0], k < 4 ? AxisStop::Holding : AxisStop::TorqueOff)
        << k;
  }
}

TEST(SafeStop, Ss1OfABrakedAxisBrakesFirstAndRemovesTorqueOnceTheBrakeHolds) {
  auto p = stop_params();
  p.brake = mask({0});
  StopRig r(p);
  r.in.ramp_done = mask({0});
  r.step(StopFunction::SS1);
  r.step(StopFunction::SS1);
  for (int k = 1; k <= 3; ++k) {
    const auto out = r.step(StopFunction::SS1);
    EXPECT_FALSE(out.brake.test(0)) << k;
  }
  // engaged: the brake is asked for; torque stays on until it holds
  auto out = r.step(StopFunction::SS1);
  EXPECT_TRUE(out.brake.test(0));
  EXPECT_EQ(out.state[0], AxisStop::Holding);
  out = r.step(StopFunction::SS1);
  EXPECT_EQ(out.state[0], AxisStop::Holding);
  r.in.brake_holds = mask({0});
  out = r.step(StopFunction::SS1);
  EXPECT_EQ(out.state[0], AxisStop::TorqueOff);
}

TEST(SafeStop, Ss1OfAWeightCarryingAxisWithoutABrakeEndsInSos) {
  auto p = stop_params();
  p.keep_power = mask({0});
  StopRig r(p);
  r.in.ramp_done = mask({0});
  for (int k = 0; k < 50; ++k) {
    const auto out = r.step(StopFunction::SS1);
    EXPECT_NE(out.state[0], AxisStop::TorqueOff) << k;
    EXPECT_FALSE(out.brake.test(0));
  }
  EXPECT_EQ(r.stop.state()[0], AxisStop::Holding);
}

TEST(SafeStop, StoActsAtOnceAndWarnResumes) {
  StopRig r(stop_params());
  auto out = r.step(StopFunction::STO, StopFunction::SS2);
  EXPECT_EQ(out.state[0], AxisStop::TorqueOff);
  EXPECT_EQ(out.state[1], AxisStop::Ramping);
  // STO is not left for a weaker request of the same stop
  out = r.step(StopFunction::SS2, StopFunction::SS2);
  EXPECT_EQ(out.state[0], AxisStop::TorqueOff);
  // nothing requested (the faults reset): both back to normal, reported as resumed
  out = r.step(StopFunction::Warn, StopFunction::Warn);
  EXPECT_EQ(out.state[0], AxisStop::Normal);
  EXPECT_EQ(out.state[1], AxisStop::Normal);
  EXPECT_EQ(out.resumed.bits, mask({0, 1}).bits);
}

TEST(SafeStop, AStrongerRequestDuringAnSs2TurnsItIntoAnSs1) {
  StopRig r(stop_params());
  r.in.ramp_done = mask({0});
  r.step(StopFunction::SS2);
  r.step(StopFunction::SS2);  // holding, SS2
  r.step(StopFunction::SS1);  // the function grows to SS1
  // and does not shrink back when only the SS2 fault is requested
  for (int k = 0; k < 2; ++k)
    r.step(StopFunction::SS2);
  EXPECT_EQ(r.step(StopFunction::SS2).state[0], AxisStop::TorqueOff);  // 4 periods at rest
}

TEST(SafeStop, AnUnmeasuredAxisStartsItsRampFromTheMeasuredStateOnceMeasured) {
  StopRig r(stop_params());
  r.in.measured = mask({1});
  auto out = r.step(StopFunction::SS2);
  EXPECT_EQ(out.state[0], AxisStop::Ramping);
  EXPECT_FALSE(out.started.test(0));
  out = r.step(StopFunction::SS2);
  EXPECT_FALSE(out.started.test(0));
  r.in.measured = mask({0, 1});
  out = r.step(StopFunction::SS2);
  EXPECT_TRUE(out.started.test(0));
  EXPECT_TRUE(out.resync.test(0));
  out = r.step(StopFunction::SS2);
  EXPECT_FALSE(out.started.test(0));
}

TEST(SafeStop, AnInterruptRestartsRampingAndHoldingAxesFromTheMeasuredState) {
  StopRig r(stop_params());
  r.in.ramp_done = mask({1});
  r.step(StopFunction::SS2, StopFunction::SS2);
  auto out = r.step(StopFunction::SS2, StopFunction::SS2);  // 0 ramping, 1 holding
  ASSERT_EQ(out.state[0], AxisStop::Ramping);
  ASSERT_EQ(out.state[1], AxisStop::Holding);
  r.stop.interrupt();
  r.in.ramp_done = AxisMask{};
  out = r.step(StopFunction::SS2, StopFunction::SS2);
  EXPECT_EQ(out.started.bits, mask({0, 1}).bits);
  EXPECT_EQ(out.resync.bits, mask({0, 1}).bits);
  EXPECT_EQ(out.state[1], AxisStop::Ramping);
}

TEST(SafeStop, AnAxisThatMovesByItselfIsBrakedToTheEndOfItsStop) {
  auto p = stop_params();
  p.brake = mask({0, 1});
  StopRig r(p);
  r.step(StopFunction::SS2, StopFunction::SS2);
  r.in.moved = mask({0});
  auto out = r.step(StopFunction::SS2, StopFunction::SS2);
  EXPECT_EQ(out.brake.bits, mask({0}).bits);
  r.in.moved = AxisMask{};
  out = r.step(StopFunction::SS2, StopFunction::SS2);
  EXPECT_EQ(out.brake.bits, mask({0}).bits);  // still braked: the stop goes on
  out = r.step(StopFunction::Warn, StopFunction::Warn);
  EXPECT_FALSE(out.brake.any());  // the stop ended
  out = r.step(StopFunction::SS2, StopFunction::SS2);
  EXPECT_FALSE(out.brake.any());  // a new stop starts unbraked
}

TEST(SafeStop, RefusesBadParams) {
  auto p = stop_params();
  p.sos_window[1] = 0.0;
  EXPECT_FALSE(iad::SafeStop<2>::create(p));
  p = stop_params();
  p.settle_time = -1.0;
  EXPECT_FALSE(iad::SafeStop<2>::create(p));
  p = stop_params();
  p.standstill_velocity[0] = kNan;
  EXPECT_FALSE(iad::SafeStop<2>::create(p));
}

// ------------------------------------------------------------------------------------------
// SafetyMonitor::observe

namespace {

constexpr double kP = 1.0 / 64.0;  // the monitor's period and dt

iad::SafetyParams<2> monitor_params() {
  iad::SafetyParams<2> p;
  p.following_error_time = 0.125;    // > 8 periods
  p.command_saturation_time = 0.25;  // > 16 periods
  p.hands_off_time = 0.0625;         // >= 4 periods
  p.stale_frames_max = 3;
  p.overruns_per_second_max = 5;
  p.force_stuck_time = 0.125;         // >= 8 periods
  p.force_saturation_time = 0.03125;  // >= 2 periods
  return p;
}

iad::SafetyMonitor<2> monitor(const iad::SafetyParams<2>& p = monitor_params()) {
  auto m = iad::SafetyMonitor<2>::create(p, kP);
  EXPECT_TRUE(m) << m.error().message;
  return *m;
}

}  // namespace

TEST(SafetyMonitor, AnInvalidForceLatchesItsFunctionOnEveryAxisUntilAResetIsGranted) {
  auto m = monitor();
  iad::SafetyObservation<2> obs;
  obs.force_invalid = mask({1});
  auto d = m.observe(obs, kP);
  EXPECT_TRUE(d.active.has(Fault::ForceInvalid));
  EXPECT_TRUE(d.latched.has(Fault::ForceInvalid));
  EXPECT_EQ(m.first(), Fault::ForceInvalid);
  EXPECT_EQ(d.request[0], StopFunction::SS2);  // the default function, on every axis
  EXPECT_EQ(d.request[1], StopFunction::SS2);
  EXPECT_EQ(d.axes[static_cast<std::size_t>(Fault::ForceInvalid)], mask({1}).bits);
  EXPECT_FALSE(m.reset_faults());  // the cause persists
  d = m.observe(iad::SafetyObservation<2>{}, kP);
  EXPECT_FALSE(d.active.has(Fault::ForceInvalid));
  EXPECT_TRUE(d.latched.has(Fault::ForceInvalid));  // gone, but latched
  EXPECT_EQ(d.request[0], StopFunction::SS2);
  EXPECT_TRUE(m.reset_faults());
  d = m.observe(iad::SafetyObservation<2>{}, kP);
  EXPECT_TRUE(d.latched.empty());
  EXPECT_EQ(d.request[0], StopFunction::Warn);
}

TEST(SafetyMonitor, EachAxisTakesTheStrongestFunctionOfTheLatchedFaults) {
  auto p = monitor_params();
  p.functions[static_cast<std::size_t>(Fault::SpeedLimit)] = {StopFunction::SS1,
                                                              StopFunction::Warn};
  p.functions[static_cast<std::size_t>(Fault::EncoderJump)] = {StopFunction::SS2,
                                                               StopFunction::STO};
  auto m = monitor(p);
  iad::SafetyObservation<2> obs;
  obs.speed_exceeded = mask({0});
  auto d = m.observe(obs, kP);
  EXPECT_EQ(d.request[0], StopFunction::SS1);
  EXPECT_EQ(d.request[1], StopFunction::Warn);  // its function for this fault is warn
  obs = {};
  obs.encoder_jump = mask({0});
  d = m.observe(obs, kP);
  EXPECT_EQ(d.request[0], StopFunction::SS1);  // SS1 (speed) beats SS2 (jump)
  EXPECT_EQ(d.request[1], StopFunction::STO);
  EXPECT_EQ(m.first(), Fault::SpeedLimit);  // the first stays the first
}

TEST(SafetyMonitor, AFaultWhoseFunctionIsWarnEverywhereIsReportedButNeverLatches) {
  auto p = monitor_params();
  p.functions[static_cast<std::size_t>(Fault::BoundViolation)] = {StopFunction::Warn,
                                                                  StopFunction::Warn};
  auto m = monitor(p);
  iad::SafetyObservation<2> obs;
  obs.bound_violation = mask({0});
  const auto d = m.observe(obs, kP);
  EXPECT_TRUE(d.active.has(Fault::BoundViolation));
  EXPECT_TRUE(d.latched.empty());
  EXPECT_EQ(d.request[0], StopFunction::Warn);
}

TEST(SafetyMonitor, TheTimedDetectorsLatchAfterTheirTimeOfMeasuredPeriods) {
  auto m = monitor();
  iad::SafetyObservation<2> obs;
  obs.following_error = mask({0});
  obs.command_saturated = mask({1});
  // following error beyond 1/8 s: the 9th period (8 periods make exactly 1/8 s, not beyond)
  for (int k = 1; k <= 9; ++k) {
    const auto d = m.observe(obs, kP);
    EXPECT_EQ(d.latched.has(Fault::FollowingError), k == 9) << k;
  }
  // an unmeasured period neither counts nor restarts the timer
  iad::SafetyObservation<2> gap = obs;
  gap.fresh = false;
  gap.command_saturated = AxisMask{};  // not seen, but the frame measured nothing
  for (int k = 0; k < 10; ++k)
    EXPECT_FALSE(m.observe(gap, kP).latched.has(Fault::CommandSaturated));
  // the command saturated: 9 measured periods so far, beyond 1/4 s at the 17th
  for (int k = 10; k <= 17; ++k) {
    const auto d = m.observe(obs, kP);
    EXPECT_EQ(d.latched.has(Fault::CommandSaturated), k == 17) << k;
  }
}

TEST(SafetyMonitor, AnUnheldWeightIsCommandSaturatedAtOnceOnItsAxis) {
  auto m = monitor();
  iad::SafetyObservation<2> obs;
  obs.weight_unheld = mask({1});  // LoadFeedback has timed it already
  const auto d = m.observe(obs, kP);
  EXPECT_TRUE(d.latched.has(Fault::CommandSaturated));
  EXPECT_EQ(d.axes[static_cast<std::size_t>(Fault::CommandSaturated)], mask({1}).bits);
  EXPECT_EQ(d.request[1], StopFunction::SS2);  // its function (SS1 with the brake on z)
}

TEST(SafetyMonitor, ATimedDetectorRestartsWhenItsConditionClears) {
  auto m = monitor();
  iad::SafetyObservation<2> on;
  on.following_error = mask({1});
  for (int k = 0; k < 8; ++k)
    (void)m.observe(on, kP);
  (void)m.observe(iad::SafetyObservation<2>{}, kP);  // clear: the timer restarts
  for (int k = 1; k <= 9; ++k)
    EXPECT_EQ(m.observe(on, kP).latched.has(Fault::FollowingError), k == 9) << k;
}

TEST(SafetyMonitor, HandsOffAsksForRestAfterItsTimeWithoutLatching) {
  auto m = monitor();
  iad::SafetyObservation<2> obs;
  obs.hands_off_now = true;
  for (int k = 1; k <= 4; ++k) {
    const auto d = m.observe(obs, kP);
    EXPECT_EQ(d.hands_off, k == 4) << k;  // 4 periods make 1/16 s
    EXPECT_TRUE(d.latched.empty());
    EXPECT_EQ(d.request[0], StopFunction::Warn);
  }
  EXPECT_FALSE(m.observe(iad::SafetyObservation<2>{}, kP).hands_off);  // a push resumes
  auto p = monitor_params();
  p.hands_off_enabled = false;
  auto off = monitor(p);
  for (int k = 0; k < 10; ++k)
    EXPECT_FALSE(off.observe(obs, kP).hands_off);
}

TEST(SafetyMonitor, StaleFramesLatchOnTheirCountAndOverrunsOverOneSecond) {
  auto m = monitor();
  iad::SafetyObservation<2> frozen;
  frozen.fresh = false;
  frozen.time_frozen = true;
  EXPECT_FALSE(m.observe(frozen, kP).active.has(Fault::StaleFrame));
  EXPECT_FALSE(m.observe(frozen, kP).active.has(Fault::StaleFrame));
  EXPECT_TRUE(m.observe(frozen, kP).active.has(Fault::StaleFrame));  // the 3rd
  EXPECT_TRUE(m.latched().has(Fault::StaleFrame));

  // overruns: 5 in one second are allowed, the 6th latches
  auto o = monitor();
  o.notify_overrun(5);
  EXPECT_FALSE(o.observe(iad::SafetyObservation<2>{}, kP).active.has(Fault::Overrun));
  // the one-second window closes after 64 periods of 1/64 s: 62 more, then a new window
  for (int k = 0; k < 62; ++k)
    (void)o.observe(iad::SafetyObservation<2>{}, kP);
  o.notify_overrun(1);  // the 64th period of the first window: 6 in it
  EXPECT_TRUE(o.observe(iad::SafetyObservation<2>{}, kP).active.has(Fault::Overrun));
  auto q = monitor();
  q.notify_overrun(5);
  for (int k = 0; k < 64; ++k)
    (void)q.observe(iad::SafetyObservation<2>{}, kP);
  q.notify_overrun(5);  // in a new window: 5 again, allowed
  EXPECT_FALSE(q.observe(iad::SafetyObservation<2>{}, kP).active.has(Fault::Overrun));
}

TEST(SafetyMonitor, TheEnablingInputRequestsItsFunctionOnlyWhileReleased) {
  auto m = monitor();
  iad::SafetyObservation<2> obs;
  obs.enabling_released = true;
  auto d = m.observe(obs, kP);
  EXPECT_TRUE(d.active.has(Fault::Enabling));
  EXPECT_TRUE(d.latched.empty());
  EXPECT_EQ(d.request[0], StopFunction::SS2);
  d = m.observe(iad::SafetyObservation<2>{}, kP);
  EXPECT_EQ(d.request[0], StopFunction::Warn);
  EXPECT_EQ(d.request[1], StopFunction::Warn);
}

TEST(SafetyMonitor, ForceSaturationAndAStuckForceNeedTheirTime) {
  auto m = monitor();
  iad::SafetyObservation<2> obs;
  obs.force_saturated = mask({0});
  EXPECT_FALSE(m.observe(obs, kP).active.has(Fault::ForceSaturated));
  EXPECT_TRUE(m.observe(obs, kP).active.has(Fault::ForceSaturated));  // 2 periods: 1/32 s
  auto s = monitor();
  iad::SafetyObservation<2> stuck;
  stuck.force_unchanged = true;
  for (int k = 1; k <= 8; ++k)
    EXPECT_EQ(s.observe(stuck, kP).active.has(Fault::ForceStuck), k == 8) << k;
}

TEST(SafetyMonitor, ADisabledMonitorSeesNothing) {
  auto p = monitor_params();
  p.enabled = false;
  auto m = monitor(p);
  iad::SafetyObservation<2> obs;
  obs.force_invalid = mask({0});
  obs.estop = true;
  const auto d = m.observe(obs, kP);
  EXPECT_TRUE(d.active.empty());
  EXPECT_TRUE(d.latched.empty());
  EXPECT_EQ(d.request[0], StopFunction::Warn);
}

TEST(SafetyMonitor, AnEmergencyStopLatchesSs1AndTheDeviceWordsCountWithoutAValidTime) {
  auto m = monitor();
  iad::SafetyObservation<2> obs;
  obs.fresh = false;
  obs.time_valid = false;
  obs.estop = true;
  obs.drive_fault = mask({1});
  const auto d = m.observe(obs, kP);
  EXPECT_TRUE(d.latched.has(Fault::EmergencyStop));
  EXPECT_TRUE(d.latched.has(Fault::TimeInvalid));
  EXPECT_TRUE(d.latched.has(Fault::DriveFault));
  EXPECT_EQ(d.axes[static_cast<std::size_t>(Fault::DriveFault)], mask({1}).bits);
  EXPECT_EQ(d.request[0], StopFunction::SS1);
  EXPECT_EQ(m.first(), Fault::TimeInvalid);  // the table's order within one period
}

// docs/safety.md#frames-that-cannot-be-trusted: an axis that is not measured is reported
// unmeasured, never holding or ramping (nothing holds it), unless it is in STO
TEST(SafetyReport, AnAxisThatIsNotMeasuredIsNeverReportedHolding) {
  iad::SafetyDecision<3> d;
  const std::array<AxisStop, 3> state{AxisStop::Holding, AxisStop::Ramping, AxisStop::TorqueOff};
  AxisMask measured;
  measured.set(0);
  measured.set(1);
  measured.set(2);
  auto r = iad::safety_report<3>(d, state, Fault::EncoderJump, false, measured);
  EXPECT_EQ(r.mode, iad::SafetyMode::Stopping);
  EXPECT_EQ(iad::axis_stop(r, 0), AxisStop::Holding);
  AxisMask none;
  r = iad::safety_report<3>(d, state, Fault::EncoderJump, false, none);
  EXPECT_EQ(r.mode, iad::SafetyMode::Unmeasured);
  EXPECT_EQ(iad::axis_stop(r, 0), AxisStop::Unmeasured);
  EXPECT_EQ(iad::axis_stop(r, 1), AxisStop::Unmeasured);
  EXPECT_EQ(iad::axis_stop(r, 2), AxisStop::TorqueOff) << "STO holds whether measured or not";
  EXPECT_FALSE(r.holding.any());
  EXPECT_FALSE(r.ramping.any());
  EXPECT_EQ(r.unmeasured.bits, 0b011u);
}
