// The input check against hand-computed periods (docs/safety.md#frames-that-cannot-be-trusted):
// an encoder sample judged by the motion it implies, w(Δ) = ½ a_max (Δ + t_j)(Δ + t_j + T + 2τ_v)
// + |v̂| t_j (1 + 2Δ/T); a rejected sample counted and predicted over, encoder-jump after
// rejections_max of them in rejection_window; a new track taken after three consistent
// samples; a force beyond force_max clamped, force-invalid only when it lasts.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "iad/core/input_check.hpp"
#include "iad/core/safety_monitor.hpp"

namespace {

constexpr double kT = 0.002;

iad::InputLimitsParams<1> limits() {
  iad::InputLimitsParams<1> p;
  p.position_min.setConstant(-10.0);
  p.position_max.setConstant(10.0);
  p.velocity_max.setConstant(5.0);       // v_max T = 10 mm
  p.acceleration_max.setConstant(10.0);  // w(T) = ½ 10 (T)(2T) = 40 µm
  p.force_max.setConstant(500.0);
  return p;
}

/// 0.5 m/s from x = 0, sampled at each period (the velocity a difference), for k periods.
struct Track {
  iad::InputCheck<1> c;
  iad::SensorFrame<1> f;
  int k{0};
  explicit Track(const iad::InputLimitsParams<1>& p) : c(*iad::InputCheck<1>::create(p, 10, kT)) {}
  iad::Measurement<1> step(double offset = 0.0) {
    f.time = k * kT;
    f.position[0] = 0.5 * k * kT + offset;
    ++k;
    return c.step(f);
  }
};

TEST(InputMotion, ASampleWithinTheAccelerationWindowIsTakenOneBeyondItIsPredictedOver) {
  for (const double off : {39e-6, 41e-6}) {  // w(T) = 40 µm
    SCOPED_TRACE(off);
    Track r(limits());
    for (int i = 0; i < 10; ++i)
      ASSERT_TRUE(r.step().accepted.test(0));
    const auto m = r.step(off);
    const bool inside = off < 40e-6;
    EXPECT_EQ(m.accepted.test(0), inside);
    EXPECT_EQ(m.rejected.test(0), !inside);
    EXPECT_FALSE(m.encoder_jump.test(0)) << "one rejection is no fault";
    EXPECT_TRUE(m.measured.test(0));
    const double truth = 0.5 * 10 * kT;
    EXPECT_NEAR(m.position[0], inside ? truth + off : truth, 1e-12)
        << "a rejected sample is predicted over";
    if (inside) {
      // v̂ moves by the difference, within a_max T = 0.02 m/s
      EXPECT_NEAR(m.velocity[0], 0.5 + off / kT, 1e-9);
    } else {
      EXPECT_NEAR(m.velocity[0], 0.5, 1e-9);
    }
  }
}

TEST(InputMotion, AFourMillimetreGlitchUnderTheOldThresholdIsRejectedAndLeavesTheVelocity) {
  Track r(limits());
  for (int i = 0; i < 10; ++i)
    (void)r.step();
  const auto m = r.step(0.004);  // 4 mm: within v_max T = 10 mm, far beyond w(T) = 40 µm
  EXPECT_TRUE(m.rejected.test(0));
  EXPECT_EQ(m.cause[0], iad::Cause::PositionJump);
  EXPECT_NEAR(m.velocity[0], 0.5, 1e-9) << "the glitch enters no velocity";
  const auto n = r.step();  // right again
  EXPECT_TRUE(n.accepted.test(0));
  EXPECT_NEAR(n.velocity[0], 0.5, 1e-9);
}

TEST(InputMotion, TheWindowWidensWithTheSampleTimeJitter) {
  auto p = limits();
  p.sample_time_jitter = 0.001;  // w(T) = ½ 10 (3 ms)(5 ms) + 0.5 (1 ms)(1 + 2) = 1.575 mm
  for (const double off : {1.57e-3, 1.58e-3}) {
    SCOPED_TRACE(off);
    Track r(p);
    for (int i = 0; i < 10; ++i)
      (void)r.step();
    EXPECT_EQ(r.step(off).accepted.test(0), off < 1.575e-3);
  }
}

TEST(InputMotion, RejectionsMaxWithinTheWindowIsEncoderJumpFewerOrSlowerAreNot) {
  auto p = limits();
  p.rejections_max = 3;
  p.rejection_window = 0.1;  // 50 periods
  {
    Track r(p);  // every 10th sample 4 mm off: the 3rd within 0.1 s (at 40 ms) is the fault
    int jumps = 0, rejected = 0;
    for (int i = 0; i < 40; ++i) {
      const auto m = r.step(i >= 10 && i % 10 == 0 ? 0.004 : 0.0);
      rejected += m.rejected.test(0);
      if (m.encoder_jump.test(0)) {
        ++jumps;
        EXPECT_EQ(rejected, 3);
      }
    }
    EXPECT_EQ(jumps, 1);
  }
  {
    Track r(p);  // every 30th (60 ms): never three within 0.1 s
    int jumps = 0, rejected = 0;
    for (int i = 0; i < 200; ++i) {
      const auto m = r.step(i >= 10 && i % 30 == 0 ? 0.004 : 0.0);
      rejected += m.rejected.test(0);
      jumps += m.encoder_jump.test(0);
    }
    EXPECT_EQ(rejected, 6);  // at 60, 120, ..., 360 ms
    EXPECT_EQ(jumps, 0);
  }
}

TEST(InputMotion, AnOffsetThatLastsIsANewTrackAFaultOnlyBeyondTheJumpThreshold) {
  // the jump threshold v_max T + w(T) = 10.04 mm
  for (const double off : {0.005, 0.02}) {
    SCOPED_TRACE(off);
    Track r(limits());
    for (int i = 0; i < 10; ++i)
      (void)r.step();
    for (int n = 1; n < iad::InputCheck<1>::kResyncFrames; ++n) {
      const auto m = r.step(off);
      EXPECT_TRUE(m.rejected.test(0));
      EXPECT_FALSE(m.shifted.test(0));
    }
    const auto m = r.step(off);  // the third consistent sample: the new track
    EXPECT_TRUE(m.accepted.test(0));
    EXPECT_TRUE(m.shifted.test(0));
    EXPECT_TRUE(m.reacquired.test(0));
    EXPECT_NEAR(m.shift[0], off, 1e-9) << "its offset from the prediction";
    EXPECT_NEAR(m.position[0], 0.5 * 12 * kT + off, 1e-12);
    EXPECT_EQ(m.encoder_jump.test(0), off > 0.01004);
    const auto n = r.step(off);
    EXPECT_TRUE(n.accepted.test(0)) << "the new track goes on";
    EXPECT_FALSE(n.encoder_jump.test(0));
  }
}

TEST(InputMotion, AReadingBeyondTheTravelIsJudgedLikeAnyOtherAndFlagged) {
  auto p = limits();
  p.position_max.setConstant(0.01);  // the track passes it at 40 ms
  Track r(p);
  iad::Measurement<1> m;
  for (int i = 0; i < 25; ++i)
    m = r.step();
  EXPECT_TRUE(m.accepted.test(0)) << "taken: the device is there";
  EXPECT_TRUE(m.position_invalid.test(0));
  EXPECT_NEAR(m.position[0], 0.5 * 24 * kT, 1e-12);
}

TEST(InputMotion, AForceBeyondItsRangeIsClampedANonFiniteOneIsNone) {
  Track r(limits());
  r.f.force[0] = 620.0;
  auto m = r.step();
  EXPECT_TRUE(m.force_clamped.test(0));
  EXPECT_FALSE(m.force_invalid.test(0));
  EXPECT_EQ(m.force[0], 500.0);
  EXPECT_EQ(m.cause[0], iad::Cause::ForceOutOfRange);
  r.f.force[0] = -620.0;
  EXPECT_EQ(r.step().force[0], -500.0);
  r.f.force[0] = std::numeric_limits<double>::quiet_NaN();
  m = r.step();
  EXPECT_TRUE(m.force_invalid.test(0));
  EXPECT_FALSE(m.force_clamped.test(0));
  EXPECT_TRUE(std::isnan(m.force[0]));
}

// force_saturation_time 10 ms = 5 fresh periods of a clamped reading: force-invalid on the 5th
TEST(InputMotion, AClampedForceIsForceInvalidOnlyOnceItLastsForceSaturationTime) {
  iad::SafetyParams<1> sp;
  sp.force_saturation_time = 0.01;
  auto monitor = *iad::SafetyMonitor<1>::create(sp, kT);
  iad::SafetyObservation<1> obs;
  obs.fresh = true;
  obs.force_clamped.set(0);
  for (int k = 1; k <= 4; ++k) {
    const auto d = monitor.observe(obs, kT);
    EXPECT_FALSE(d.active.has(iad::Fault::ForceInvalid)) << k;
  }
  obs.force_clamped = iad::AxisMask{};  // one reading within the range: the time restarts
  (void)monitor.observe(obs, kT);
  obs.force_clamped.set(0);
  for (int k = 1; k <= 5; ++k) {
    const auto d = monitor.observe(obs, kT);
    EXPECT_EQ(d.active.has(iad::Fault::ForceInvalid), k == 5) << k;
  }
  EXPECT_TRUE(monitor.latched().has(iad::Fault::ForceInvalid));
}

}  // namespace
