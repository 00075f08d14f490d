#include "iad/core/controller.hpp"

#include <gtest/gtest.h>

#include "fixtures.hpp"

#include <cmath>
#include <limits>
#include <random>

using iad::Vec;

namespace {

/// The paper's controller (configs/iad4.yaml's controller section, paper_params.hpp) with the
/// stages these tests look at alone: the chain up to the velocity controller, without the jerk
/// cap, the virtual limits and the safety functions' thresholds of the config (the defaults,
/// the speed limit at 1.1 v_sat); the input bounds beyond the workspace and the force range
/// (500 N on every axis, theta included).
iad::ControllerParams<4> paper_params(iad::ControllerType type) {
  iad::ControllerParams<4> p = iad::test::paper_params(type);
  p.input.position_min = Vec<4>(-0.2, -0.2, -0.2, -1.3);
  p.input.position_max = Vec<4>(3.5, 2.35, 0.72, 1.3);
  p.input.force_max.setConstant(500.0);
  p.input.acceleration_max.setZero();  // off: 500 N·m on theta is not the device's
  p.jerk = {};
  p.virtual_limits = {};
  p.safety = {};
  p.safety.speed_limit = 1.1 * p.saturation.limit;
  return p;
}

/// Jerk of the shaping chain on an ideal device (docs/reproduce.md#fig-5-velocity-saturation,
/// docs/reproduce.md#fig-6-acceleration-limits).
double max_jerk(const iad::ControllerParams<4>& p, double amplitude, double seconds) {
  iad::test::IdealRig<4> rig(p, Vec<4>::Zero(), iad::sim::IdealVelocity::Planned);
  double a_prev = 0.0, jmax = 0.0;
  const int n = static_cast<int>(std::lround(seconds / p.period)) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = rig.frame().time;
    const auto out = rig.step(Vec<4>(amplitude * std::sin(2.0 * M_PI * 0.4 * t), 0, 0, 0));
    if (k > 0) jmax = std::max(jmax, std::fabs(out.acceleration_desired[0] - a_prev) / p.period);
    a_prev = out.acceleration_desired[0];
  }
  return jmax;
}

// the shaping chain alone, as in the paper's Figs 5 and 6: some of its variants run faster than
// any speed limit, so the safety functions are off
iad::ControllerParams<4> shaping_only(iad::ControllerParams<4> p) {
  p.force.tare_samples = 0;  // the push from the first period (ForceBias: its own tests)
  p.force.deadband.setZero();
  p.force.lowpass_hz.setZero();
  p.saturation.anti_windup = false;
  p.safety.enabled = false;
  return p;
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool all_finite(const iad::CommandFrame<4>& c) {
  return c.current.allFinite() && c.velocity_desired.allFinite() &&
         c.acceleration_desired.allFinite() && c.position_reference.allFinite() &&
         c.velocity_measured.allFinite();
}

}  // namespace

// docs/reproduce.md#fig-5-velocity-saturation (paper Fig. 5): F = 70 N, 0.4 Hz, no acceleration
// limit, no anti-windup
TEST(Controller, Fig5JerkBasicAgainstCubic) {
  auto p = shaping_only(paper_params(iad::ControllerType::ComputedTorque));
  p.acceleration.mode = iad::AccelerationLimitMode::Off;
  p.saturation.shape = iad::SaturationShape::Clamp;
  EXPECT_NEAR(max_jerk(p, 70.0, 2.5), 277.0, 0.02 * 277.0);
  p.saturation.shape = iad::SaturationShape::Cubic;
  EXPECT_NEAR(max_jerk(p, 70.0, 2.5), 8.0,
              0.5);  // docs/reproduce.md#fig-5-velocity-saturation: 8.2
  p.saturation.shape = iad::SaturationShape::Quintic;
  EXPECT_NEAR(max_jerk(p, 70.0, 2.5), 6.0, 0.5);
  p.saturation.shape = iad::SaturationShape::None;
  EXPECT_NEAR(max_jerk(p, 70.0, 2.5), 5.0, 0.5);
}

// docs/reproduce.md#fig-6-acceleration-limits (paper Fig. 6): F = 140 N, no velocity saturation, a+
// 2, a- 3, γ 25
TEST(Controller, Fig6JerkBasicAgainstExponentialTransition) {
  auto p = shaping_only(paper_params(iad::ControllerType::ComputedTorque));
  p.saturation.shape = iad::SaturationShape::None;
  p.acceleration.mode = iad::AccelerationLimitMode::Basic;
  EXPECT_NEAR(max_jerk(p, 140.0, 3.0), 500.0, 0.02 * 500.0);
  p.acceleration.mode = iad::AccelerationLimitMode::Smooth;
  EXPECT_NEAR(max_jerk(p, 140.0, 3.0), 31.0, 0.02 * 31.0);
  p.acceleration.mode = iad::AccelerationLimitMode::Off;
  EXPECT_NEAR(max_jerk(p, 140.0, 3.0), 10.0, 1.0);
}

// seeded property: a_d inside the active interval at v_s, |v_d| <= v_sat, command finite
TEST(Controller, DesiredAccelerationStaysInTheActiveIntervalForRandomForces) {
  for (auto type : {iad::ControllerType::Pid, iad::ControllerType::ComputedTorque}) {
    auto p = paper_params(type);
    p.input.position_min.setConstant(-1e3);  // the ideal device wanders freely
    p.input.position_max.setConstant(1e3);
    iad::test::IdealRig<4> rig(p, Vec<4>(1.6, 1.0, 0.26, 0.0));
    const auto acc = *iad::AccelerationLimits<4>::create(p.acceleration);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> force(-300.0, 300.0);
    std::uniform_int_distribution<int> hold(1, 400);
    Vec<4> push = Vec<4>::Zero();
    int left = 0;
    for (int k = 0; k < 50000; ++k) {
      if (left-- <= 0) {
        for (int i = 0; i < 4; ++i)
          push[i] = force(rng);
        left = hold(rng);
      }
      const Vec<4> vs = rig.c.admittance_velocity();
      const auto interval = acc.interval(vs);
      const auto out = rig.step(push);
      ASSERT_TRUE(all_finite(out));
      ASSERT_FALSE(out.safety.any_latched()) << k << " " << iad::to_string(out.safety.first);
      for (int i = 0; i < 4; ++i) {
        if (k > 0) {
          ASSERT_GE(out.acceleration_desired[i], std::min(0.0, interval.lo[i]) - 1e-9) << k;
          ASSERT_LE(out.acceleration_desired[i], std::max(0.0, interval.hi[i]) + 1e-9) << k;
        }
        ASSERT_LE(std::fabs(out.velocity_desired[i]), p.saturation.limit[i] + 1e-12);
        ASSERT_LE(std::fabs(out.current[i]), p.drive.current_max[i] + 1e-12);
      }
    }
  }
}

// each sensor field: NaN, infinity and an absurd value give a finite command and a named cause
TEST(Controller, BadInputInEveryFieldGivesAFiniteCommandAndItsCause) {
  struct Case {
    const char* what;
    void (*spoil)(iad::SensorFrame<4>&);
    iad::Cause cause;
  };
  const Case cases[] = {
      {"force nan", [](auto& f) { f.force[1] = kNan; }, iad::Cause::ForceNotFinite},
      {"force inf", [](auto& f) { f.force[1] = -kInf; }, iad::Cause::ForceNotFinite},
      {"force absurd", [](auto& f) { f.force[1] = 1e6; }, iad::Cause::ForceOutOfRange},
      {"position nan", [](auto& f) { f.position[1] = kNan; }, iad::Cause::PositionNotFinite},
      {"position inf", [](auto& f) { f.position[1] = kInf; }, iad::Cause::PositionNotFinite},
      {"position absurd", [](auto& f) { f.position[1] = 1e9; }, iad::Cause::PositionOutOfRange},
      {"velocity nan", [](auto& f) { f.velocity[1] = kNan; }, iad::Cause::VelocityNotFinite},
      {"velocity absurd", [](auto& f) { f.velocity[1] = 1e4; }, iad::Cause::VelocityOutOfRange},
  };
  for (auto type : {iad::ControllerType::OpenLoop, iad::ControllerType::Pid,
                    iad::ControllerType::ComputedTorque}) {
    for (const auto& tc : cases) {
      auto c = *iad::Controller<4>::create(paper_params(type));
      iad::SensorFrame<4> f;
      f.position = Vec<4>(1.6, 1.0, 0.26, 0.0);
      f.has_velocity = true;
      f.force = Vec<4>(20, 20, 0, 0);
      for (int k = 0; k < 200; ++k) {
        f.time = k * 0.002;
        (void)c.step(f);
      }
      f.time = 200 * 0.002;
      tc.spoil(f);
      const auto out = c.step(f);
      EXPECT_TRUE(all_finite(out)) << tc.what;
      // a bad force or position latches a fault: the device stops, and the status says so; a
      // bad frame velocity is replaced by the position difference: degraded input only
      const bool velocity =
          tc.cause == iad::Cause::VelocityNotFinite || tc.cause == iad::Cause::VelocityOutOfRange;
      const auto expected = velocity ? iad::Status::InvalidInput : iad::Status::Fault;
      EXPECT_EQ(out.status, expected) << tc.what;
      EXPECT_EQ(out.axes[1].status, expected) << tc.what;
      EXPECT_EQ(out.axes[1].cause, tc.cause) << tc.what;
      EXPECT_TRUE(out.axes[1].faulted.has(iad::Stage::Input)) << tc.what;
      EXPECT_EQ(out.axes[0].cause, iad::Cause::None) << tc.what;  // other axes unaffected
      // the spoiled axis comes to rest within the deceleration limit; others go on
      for (int k = 201; k < 2000; ++k) {
        f.time = k * 0.002;
        const auto o = c.step(f);
        ASSERT_TRUE(all_finite(o)) << tc.what;
        ASSERT_LE(std::fabs(o.current[1]), 30.0) << tc.what;
      }
    }
  }
}

// a frame whose time cannot be trusted measures nothing: the command ramps to the safe state
// (here zero current on x; z keeps the model's gravity) at I_max T / invalid_frame_ramp_time per
// period, and is never simply repeated
TEST(Controller, BadOrStaleTimeRampsTheCommandToTheSafeState) {
  auto p = paper_params(iad::ControllerType::ComputedTorque);
  p.force.tare_samples = 0;  // pushed from the first frame: no tare (ForceBias: its own tests)
  auto c = *iad::Controller<4>::create(p);
  iad::SensorFrame<4> f;
  f.position = Vec<4>(1.6, 1.0, 0.26, 0.0);
  f.force[0] = 100.0;
  iad::CommandFrame<4> last;
  for (int k = 0; k < 100; ++k) {
    f.time = k * 0.002;
    last = c.step(f);
    f.position += 0.002 * last.velocity_desired;
  }
  ASSERT_GT(last.current[0], 1.0);
  const double step = p.drive.current_max[0] * p.period / p.safety.invalid_frame_ramp_time;
  const double gravity = p.model.mass[2] * 9.81 / p.drive.force_constant[2];  // M_z g / K_f
  struct Bad {
    double t;
    iad::Cause cause;
  };
  const Bad bad[] = {{kNan, iad::Cause::TimeNotFinite},
                     {kInf, iad::Cause::TimeNotFinite},
                     {0.1, iad::Cause::TimeBackward},
                     {99 * 0.002, iad::Cause::TimeNotAdvancing},
                     {1e6, iad::Cause::TimeJump}};
  for (const Bad& b : bad) {
    f.time = b.t;
    const auto out = c.step(f);
    EXPECT_NEAR(out.current[0], std::max(0.0, last.current[0] - step), 1e-12) << b.t;
    EXPECT_NEAR(out.current[2], gravity, 1e-9) << "z keeps holding its weight";
    EXPECT_LT(static_cast<int>(out.status), 0);
    EXPECT_EQ(out.frame_cause, b.cause) << b.t;
    EXPECT_EQ(out.sequence, last.sequence + 1);
    last = out;
  }
  // within invalid_frame_ramp_time the safe state is reached, and held
  for (int k = 0; k < 60; ++k) {
    f.time = 99 * 0.002;
    last = c.step(f);
  }
  EXPECT_EQ(last.current[0], 0.0);
  EXPECT_TRUE(c.safety().latched.has(iad::Fault::TimeInvalid));
  EXPECT_TRUE(c.safety().latched.has(iad::Fault::TimeJump));
  EXPECT_TRUE(c.safety().latched.has(iad::Fault::TimeReverse));
  EXPECT_TRUE(c.safety().latched.has(iad::Fault::StaleFrame));
  // valid frames afterwards are measured again (the far-future frame was no new reference),
  // the stop runs from the measured state, and once no cause persists the reset is granted
  for (int k = 100; k < 400; ++k) {
    f.time = k * 0.002;
    f.force[0] = 0.0;
    last = c.step(f);
    ASSERT_EQ(last.frame_cause, iad::Cause::None) << k;
  }
  EXPECT_TRUE(last.safety.stopped());
  EXPECT_EQ(last.status, iad::Status::Fault);
  EXPECT_TRUE(c.reset_faults());
  f.time = 400 * 0.002;
  const auto out = c.step(f);
  EXPECT_FALSE(out.safety.stopped());
  EXPECT_EQ(out.safety.mode, iad::SafetyMode::HandsOff);  // nobody pushes
  EXPECT_EQ(out.frame_cause, iad::Cause::None);
}

TEST(Controller, ReportsWhichStageLimitedPerAxis) {
  iad::test::IdealRig<4> rig(paper_params(iad::ControllerType::ComputedTorque),
                             Vec<4>(1.6, 1.0, 0.26, 0.0));
  bool accel_limited = false, saturated = false;
  for (int k = 0; k < 2000; ++k) {
    const auto out = rig.step(Vec<4>(200, 0, 0, 0));
    accel_limited = accel_limited || out.axes[0].limited.has(iad::Stage::AccelerationLimits);
    saturated = saturated || out.axes[0].limited.has(iad::Stage::VelocitySaturation);
    EXPECT_FALSE(out.axes[1].limited.has(iad::Stage::AccelerationLimits));
  }
  EXPECT_TRUE(accel_limited);  // 200 N / 36 kg = 5.6 m/s² > a+ = 2
  EXPECT_TRUE(saturated);      // the velocity reaches the polynomial region
}

// enabled at rest, unpowered: the currents ramp from zero to what the controller computes
TEST(Controller, FirstStepHasNoFeedbackAndStartsAtRestUnpowered) {
  const auto p = paper_params(iad::ControllerType::Pid);
  auto c = *iad::Controller<4>::create(p);
  iad::SensorFrame<4> f;
  f.time = 5.0;
  f.position = Vec<4>(1.0, 0.5, 0.1, 0.2);
  auto out = c.step(f);
  EXPECT_EQ(out.velocity_desired, Vec<4>::Zero());
  EXPECT_EQ(out.position_reference, f.position);
  EXPECT_NEAR(out.current[0], 0.0, 1e-12);
  const double step = p.drive.current_max[2] * p.period / p.safety.invalid_frame_ramp_time;
  EXPECT_NEAR(out.current[2], step, 1e-12);  // z: toward its gravity feed-forward
  for (int k = 1; k < 30; ++k) {
    f.time = 5.0 + k * p.period;
    out = c.step(f);
  }
  EXPECT_NEAR(out.current[2], p.model.mass[2] * 9.81 / p.drive.force_constant[2], 1e-9);
}

// an invalid position in the first frame enables nothing: no current until every axis is valid
TEST(Controller, AnInvalidFirstPositionEnablesNothing) {
  auto p = paper_params(iad::ControllerType::ComputedTorque);
  auto c = *iad::Controller<4>::create(p);
  iad::SensorFrame<4> f;
  f.position = Vec<4>(1.0, kNan, 0.1, 0.2);
  f.force[0] = 50.0;
  for (int k = 0; k < 20; ++k) {
    f.time = k * p.period;
    const auto out = c.step(f);
    EXPECT_FALSE(c.enabled());
    EXPECT_EQ(out.current, Vec<4>::Zero());
    EXPECT_EQ(out.velocity_desired, Vec<4>::Zero());
  }
  f.position[1] = 0.5;
  f.time = 20 * p.period;
  const auto out = c.step(f);
  EXPECT_TRUE(c.enabled());
  EXPECT_EQ(out.position_reference, f.position) << "the reference starts at the valid position";
}

TEST(Controller, CreateRejectsInconsistentParams) {
  auto p = paper_params(iad::ControllerType::ComputedTorque);
  p.virtual_limits.enabled = true;
  p.virtual_limits.lower = Vec<4>(0, 0, 0, -1.047);
  p.virtual_limits.upper = Vec<4>(0.5, 2.15, 0.52, 1.047);  // bands overlap on x
  p.virtual_limits.margin = Vec<4>(0.06, 0.06, 0.03, 0.05);
  p.virtual_limits.band = Vec<4>(0.3, 0.3, 0.1, 0.2);
  const auto c = iad::Controller<4>::create(p);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("virtual_limits"), std::string::npos) << c.error().message;
  p = paper_params(iad::ControllerType::ComputedTorque);
  p.period = 0.0;
  EXPECT_FALSE(iad::Controller<4>::create(p));
}
