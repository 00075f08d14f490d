// Samples that come over a link: SensorFrame's position_age and force_age. A sample is placed
// at its own time (frame time - age), so a loop that reads late sees no encoder jump and the
// velocity is the samples' own; a sample not yet renewed is predicted (no fault, the force
// still counts); a sample too old is none (position-invalid, stale; force-silent).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fixtures.hpp"
#include "iad/core/controller.hpp"
#include "iad/core/input_check.hpp"

using iad::Fault;
using iad::Vec;

namespace {

constexpr double kT = 0.002;

/// jitter: how far a sample's time may be from when it was taken (sample_time_jitter).
iad::InputCheck<1> check(double jitter = 0.0) {
  iad::InputLimitsParams<1> p;
  p.velocity_max.setConstant(5.0);  // v_max T = 10 mm
  p.acceleration_max.setConstant(30.0);
  p.sample_time_jitter = jitter;
  return *iad::InputCheck<1>::create(p, 10, kT);
}

/// The device moves at 2 m/s and is sampled every period; the loop reads at k T plus a delay
/// of up to 6 ms (a loaded computer, a link's latency) and gets the newest sample then.
struct LateReads {
  int jumps{0};
  int accepted{0};
  int repeated{0};
  double velocity_error{0.0};  // the largest |v̂ - 2| over accepted samples
};

LateReads read_late(bool stamp_ages) {
  auto c = check();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> delay(0.0, 0.006);
  LateReads out;
  double last_read = -1.0;
  for (int k = 0; k < 2000; ++k) {
    const double read = std::max(k * kT + delay(rng), last_read + 1e-4);  // in order
    last_read = read;
    const double sampled = std::floor(read / kT) * kT;  // the newest sample at the read
    iad::SensorFrame<1> f;
    f.time = read;
    f.position[0] = 2.0 * sampled;
    f.position_age[0] = stamp_ages ? read - sampled : 0.0;
    const auto m = c.step(f);
    out.jumps += m.rejected.test(0);
    out.repeated += m.repeated.test(0);
    if (m.accepted.test(0) && k > 0 && std::isfinite(m.velocity[0])) {
      ++out.accepted;
      out.velocity_error = std::max(out.velocity_error, std::fabs(m.velocity[0] - 2.0));
    }
  }
  return out;
}

}  // namespace

TEST(SampleAge, ALoopThatReadsLateSeesNoJumpWhenTheSamplesCarryTheirAge) {
  const LateReads aged = read_late(true);
  EXPECT_EQ(aged.jumps, 0);
  EXPECT_GT(aged.accepted, 1000);
  EXPECT_GT(aged.repeated, 50) << "some reads find no new sample";
  EXPECT_LT(aged.velocity_error, 1e-9) << "the difference over the samples' own times";
  // the counterfactual: the same samples placed at the read times
  const LateReads unaged = read_late(false);
  EXPECT_GT(unaged.jumps, 10) << "samples rejected: the motion they imply is impossible";
  EXPECT_GT(unaged.velocity_error, 0.2);
}

// a sender that is late sends two samples at once: stamped on arrival, they come closer
// together than they were taken (here up to 3 ms of sender delay at 0.7 m/s, the
// sample_time_jitter); no sample is rejected
TEST(SampleAge, SamplesThatArriveInBurstsAreNoJump) {
  auto c = check(0.003);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> late(0.0, 0.003);
  double last_arrival = 0.0;
  int jumps = 0, accepted = 0;
  for (int k = 0; k < 3000; ++k) {
    const double taken = k * kT;
    const double arrival = std::max(taken + late(rng), last_arrival + 2e-5);
    last_arrival = arrival;
    iad::SensorFrame<1> f;
    f.time = arrival + 1e-4;  // the loop reads it just after it arrives
    f.position[0] = 0.7 * taken;
    f.velocity[0] = 0.7;
    f.has_velocity = true;
    f.position_age[0] = f.time - arrival;
    const auto m = c.step(f);
    jumps += m.rejected.test(0);
    accepted += m.accepted.test(0);
  }
  EXPECT_EQ(jumps, 0);
  EXPECT_EQ(accepted, 3000);
}

// the same without a frame velocity: the difference is taken over at least a period, so a
// pair stamped 20 µs apart gives no absurd velocity (it gave 70 m/s, then every sample after
// it was a jump); the velocity estimate, a difference of samples stamped up to 3 ms off, is
// itself off, and the rare sample whose stamp makes it look like an impossible motion is
// predicted over: rejected, never often enough to be encoder-jump
TEST(SampleAge, SamplesThatArriveInBurstsGiveNoAbsurdVelocityWithoutAFrameVelocity) {
  auto c = check(0.003);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> late(0.0, 0.003);
  double last_arrival = 0.0, worst = 0.0;
  int rejected = 0, faults = 0;
  for (int k = 0; k < 3000; ++k) {
    const double taken = k * kT;
    const double arrival = std::max(taken + late(rng), last_arrival + 2e-5);
    last_arrival = arrival;
    iad::SensorFrame<1> f;
    f.time = arrival + 1e-4;
    f.position[0] = 0.7 * taken;
    f.position_age[0] = f.time - arrival;
    const auto m = c.step(f);
    rejected += m.rejected.test(0);
    faults += m.encoder_jump.test(0);
    if (k > 0 && std::isfinite(m.velocity[0])) worst = std::max(worst, std::fabs(m.velocity[0]));
  }
  EXPECT_EQ(faults, 0);
  EXPECT_LT(rejected, 30) << "under 1 % of the samples";
  EXPECT_LT(worst, 2 * 0.7) << "never far above the true 0.7 m/s";
  std::printf("bursts without a frame velocity: %d of 3000 samples rejected, fastest v̂ %.3f\n",
              rejected, worst);
}

// lost, then renewed only every other period: the repeats neither count nor restart the
// re-acquisition, which completes
TEST(SampleAge, AnAxisRenewedEveryOtherPeriodIsReacquired) {
  iad::InputLimitsParams<1> p;
  p.velocity_max.setConstant(5.0);
  auto c = *iad::InputCheck<1>::create(p, 1, kT);  // lost after 2.5 periods
  iad::SensorFrame<1> f;
  for (int k = 0; k < 5; ++k) {
    f.time = k * kT;
    (void)c.step(f);
  }
  // 4 periods without a new sample: lost
  for (int k = 5; k < 9; ++k) {
    f.time = k * kT;
    f.position_age[0] = (k - 4) * kT;
    (void)c.step(f);
  }
  bool reacquired = false;
  double sampled = 8 * kT;
  for (int k = 9; k < 30 && !reacquired; ++k) {
    f.time = k * kT;
    if (k % 2 == 1) sampled = k * kT;  // a new sample every other period
    f.position_age[0] = f.time - sampled;
    reacquired = c.step(f).reacquired.test(0);
  }
  EXPECT_TRUE(reacquired);
}

TEST(SampleAge, ASampleNotRenewedIsPredictedAndNeitherAcceptedNorRejected) {
  auto c = check();
  iad::SensorFrame<1> f;
  for (int k = 0; k < 5; ++k) {  // 1 m/s, sampled as read
    f.time = k * kT;
    f.position[0] = 1.0 * k * kT;
    (void)c.step(f);
  }
  f.time = 5 * kT;  // the same sample (at 4 T), one period older
  f.position_age[0] = kT;
  const auto m = c.step(f);
  EXPECT_TRUE(m.repeated.test(0));
  EXPECT_TRUE(m.measured.test(0));
  EXPECT_FALSE(m.accepted.test(0));
  EXPECT_FALSE(m.encoder_jump.any());
  EXPECT_EQ(m.cause[0], iad::Cause::None);
  EXPECT_NEAR(m.position[0], 5 * kT, 1e-12) << "x_a + v̂ (t - r_a)";
  EXPECT_NEAR(m.velocity[0], 1.0, 1e-9);
  // the next new sample (at 6 T, read at once) continues the motion: accepted
  f.time = 6 * kT;
  f.position[0] = 6 * kT;
  f.position_age[0] = 0.0;
  const auto n = c.step(f);
  EXPECT_TRUE(n.accepted.test(0));
  EXPECT_NEAR(n.velocity[0], 1.0, 1e-9);
}

TEST(SampleAge, APositionOlderThanTheAllowedGapIsNoMeasurement) {
  auto c = check();
  iad::SensorFrame<1> f;
  f.time = 0.0;
  (void)c.step(f);
  f.time = kT;
  f.position_age[0] = (10 + 1.5) * kT + 1e-4;  // beyond (n_max + 3/2) T
  const auto m = c.step(f);
  EXPECT_TRUE(m.position_invalid.test(0));
  EXPECT_EQ(m.cause[0], iad::Cause::PositionStale);
  EXPECT_FALSE(m.accepted.test(0));
  f.time = 2 * kT;
  f.position_age[0] = std::nan("");  // no age is no sample
  EXPECT_TRUE(c.step(f).position_invalid.test(0));
}

TEST(SampleAge, AForceOlderThanItsAgeMaxIsSilentNotInvalid) {
  auto c = check();
  iad::SensorFrame<1> f;
  f.force[0] = 20.0;
  f.force_age = 0.02;  // at the limit: still a force
  auto m = c.step(f);
  EXPECT_EQ(m.force[0], 20.0);
  EXPECT_FALSE(m.force_silent.any());
  for (double age : {0.0201, std::nan(""), std::numeric_limits<double>::infinity()}) {
    f.time += kT;
    f.force_age = age;
    m = c.step(f);
    EXPECT_TRUE(m.force_silent.test(0)) << age;
    EXPECT_FALSE(m.force_invalid.test(0)) << age;
    EXPECT_TRUE(std::isnan(m.force[0])) << age;
    EXPECT_EQ(m.cause[0], iad::Cause::ForceStale) << age;
  }
  iad::InputLimitsParams<1> bad;
  bad.force_age_max = 0.0;
  EXPECT_FALSE(iad::InputCheck<1>::create(bad, 10, kT));
}

namespace {

/// The paper's controller; the input bounds wide (the pushes travel far on x), and neither the
/// hands-off stop nor the stuck-sensor check (the pushes are constant, without a sensor's
/// noise): these tests stop on the samples' age alone.
iad::ControllerParams<4> params() {
  iad::ControllerParams<4> p = iad::test::paper_params();
  p.input.position_min.setConstant(-10.0);
  p.input.position_max.setConstant(10.0);
  p.safety.hands_off_enabled = false;
  p.safety.force_stuck_time = 0.0;
  return p;
}

/// The ideal device (fixtures.hpp): position and velocity follow the reference; `renew_every`
/// > 1 brings a new drive sample only every that many periods.
struct Rig : iad::test::IdealRig<4> {
  explicit Rig(const iad::ControllerParams<4>& p) : IdealRig(p, Vec<4>(1, 1, 0.2, 0)) {}
  iad::CommandFrame<4> step(double force_x, int renew_every = 1) {
    device.apply_operator_force(Vec<4>(force_x, 0, 0, 0));
    last = c.step(device.read());
    device.advance();
    if (device.periods() % renew_every == 0) {
      device.write(last);
      frame().position_age.setZero();
    } else {
      frame().position_age.array() += kT;
    }
    return last;
  }
};

}  // namespace

TEST(SampleAge, DriveSamplesEveryOtherPeriodStillCarryTheOperatorsPush) {
  Rig each(params()), other(params());
  for (int i = 0; i < 1000; ++i) {
    each.step(60.0);
    const auto o = other.step(60.0, 2);
    ASSERT_GE(static_cast<int>(o.status), 0) << "period " << i << ": a sample not renewed "
                                             << "is no invalid input";
  }
  EXPECT_FALSE(other.last.safety.any_latched());
  EXPECT_GT(each.last.velocity_desired[0], 0.5);
  EXPECT_NEAR(other.last.velocity_desired[0], each.last.velocity_desired[0],
              0.01 * each.last.velocity_desired[0]);
}

TEST(SampleAge, ASilentForceSensorIsItsOwnFaultAndTheDeviceStopsOnItsEncoders) {
  Rig r(params());
  for (int i = 0; i < 500; ++i)
    r.step(100.0);
  ASSERT_GT(r.last.velocity_desired[0], 0.3);
  // the sensor stops: its last sample ages while the drives' samples stay fresh
  for (int i = 0; i < 2000; ++i) {
    r.frame().force_age = (i + 1) * kT;
    r.step(100.0);
    if (i < 9) {
      EXPECT_FALSE(r.last.safety.any_latched()) << "younger than force_age_max, 20 ms";
    }
  }
  EXPECT_TRUE(r.last.safety.latched.has(Fault::ForceSilent));
  EXPECT_FALSE(r.last.safety.latched.has(Fault::ForceInvalid));
  EXPECT_EQ(r.last.safety.mode, iad::SafetyMode::Holding) << "SS2: at rest, position held";
  EXPECT_EQ(r.last.velocity_desired[0], 0.0);
  EXPECT_FALSE(r.c.reset_faults()) << "refused while the sensor is silent";
  r.frame().force_age = 0.0;
  r.step(0.0);
  EXPECT_TRUE(r.c.reset_faults());
}
