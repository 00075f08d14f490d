// LoadFeedback alone, on hand-built inputs (docs/safety.md#a-sudden-load-on-z): nothing within
// the band, K_b (|e| - e_0) beyond it, the error with the correction v_c, the unheld condition
// (at the clamp against the weight and behind the command) timed over t_u, and a non-finite
// velocity. Hand-computed: K_b 150 A·s/m, e_0 0.01 m/s, t_u 1/16 s at dt = 1/64 s, I_max 30 A,
// on axis 1 of two (axis 0 has no gain).
#include "iad/core/load_feedback.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "no_alloc.hpp"

using iad::Vec;

namespace {

constexpr double kDt = 1.0 / 64.0;

iad::LoadFeedbackParams<2> params() {
  iad::LoadFeedbackParams<2> p;
  p.gain = Vec<2>(0.0, 150.0);
  p.band = Vec<2>(0.01, 0.01);
  p.unheld_time = 1.0 / 16.0;
  p.gravity = Vec<2>(0.0, 9.81);
  p.current_max.setConstant(30.0);
  return p;
}

iad::LoadFeedback<2>::Input at(double vd, double v, double u = 10.0) {
  iad::LoadFeedback<2>::Input in;
  in.velocity = Vec<2>(v, v);
  in.velocity_desired = Vec<2>(vd, vd);
  in.current = Vec<2>(u, u);
  in.dt = kDt;
  return in;
}

}  // namespace

TEST(LoadFeedback, NothingWithinTheBandTheGainBeyondIt) {
  auto lf = *iad::LoadFeedback<2>::create(params());
  auto out = lf.step(at(0.3, 0.295));  // 5 mm/s: one velocity quantum
  EXPECT_EQ(out.current, Vec<2>::Zero());
  EXPECT_FALSE(out.boosted.any());
  // a payload dropped in a lift: z 0.05 m/s faster than v_d, 150 (0.05 - 0.01) = 6 A less
  out = lf.step(at(0.3, 0.35));
  EXPECT_EQ(out.current[0], 0.0);  // no gain on axis 0
  EXPECT_NEAR(out.current[1], -6.0, 1e-12);
  EXPECT_TRUE(out.boosted.test(1));
  EXPECT_FALSE(out.boosted.test(0));
  // attached while lowering: z 0.03 m/s faster downward, 3 A more
  out = lf.step(at(-0.3, -0.33));
  EXPECT_NEAR(out.current[1], 3.0, 1e-12);
}

TEST(LoadFeedback, AnAxisAtItsClampAgainstTheWeightAndBehindIsUnheldAfterItsTime) {
  auto lf = *iad::LoadFeedback<2>::create(params());
  // a weak drive: the controller asks 25 A and z rises 0.1 m/s slower than v_d: 25 + 13.5 A is
  // beyond the clamp: unheld once it has lasted 1/16 s (4 periods)
  for (int k = 1; k <= 5; ++k) {
    (void)lf.step(at(0.3, 0.2, 25.0));
    EXPECT_EQ(lf.unheld().test(1), k >= 4) << k;
    EXPECT_FALSE(lf.unheld().test(0));
  }
  (void)lf.step(at(0.3, 0.3, 25.0));  // caught up: not behind
  EXPECT_FALSE(lf.unheld().any());
  // behind, but the drive has current left: a heavier payload, not a weak drive
  for (int k = 0; k < 8; ++k)
    (void)lf.step(at(0.0, -0.05, 12.0));
  EXPECT_FALSE(lf.unheld().any());
  // at the clamp but with the weight (z pushed down, ahead of v_d downward): not unheld
  for (int k = 0; k < 8; ++k)
    (void)lf.step(at(0.0, -0.2, -30.0));
  EXPECT_FALSE(lf.unheld().any());
  for (int k = 0; k < 4; ++k)
    (void)lf.step(at(0.0, -0.2, 30.0));
  EXPECT_TRUE(lf.unheld().test(1));
  lf.reset();
  EXPECT_FALSE(lf.unheld().any());
}

// beyond what the payload range explains, before the clamp: M + m_max = 263 kg over K_f 200 N/A
// is 1.315 A·s²/m, f_c 60 N 0.3 A, f_v 300 N·s/m 1.5 A·s/m; at rest I_w = 1.315 · 9.81 + 0.3 =
// 13.20 A, with c_w 0.5 the limit 19.80 A
TEST(LoadFeedback, ACurrentBeyondWhatThePayloadRangeExplainsAndBehindIsUnheld) {
  auto p = params();
  p.inertia = Vec<2>(0.0, 263.0 / 200.0);
  p.coulomb = Vec<2>(0.0, 0.3);
  p.viscous = Vec<2>(0.0, 1.5);
  p.current_margin = 0.5;
  auto lf = *iad::LoadFeedback<2>::create(p);
  // at rest, v_d 0, z sinking 0.02 m/s: 18 A + 150 · 0.01 = 19.5 A, below (13.20 + 1.5 · 0.02)
  // · 1.5 = 19.85 A: held
  for (int k = 0; k < 8; ++k)
    (void)lf.step(at(0.0, -0.02, 18.0));
  EXPECT_FALSE(lf.unheld().any());
  // 18.5 + 1.5 = 20.0 A >= 19.85 A: unheld after 4 periods
  for (int k = 1; k <= 4; ++k) {
    (void)lf.step(at(0.0, -0.02, 18.5));
    EXPECT_EQ(lf.unheld().test(1), k >= 4) << k;
  }
  // lifting at a_d 2 m/s²: I_w = 1.315 · 11.81 + 0.3 + 1.5 · 0.28 = 16.25 A, limit 24.37 A:
  // 22 + 1.5 = 23.5 A is a heavy lift, not unheld
  auto lifting = at(0.3, 0.28, 22.0);
  lifting.acceleration_desired = Vec<2>(2.0, 2.0);
  for (int k = 0; k < 8; ++k)
    (void)lf.step(lifting);
  EXPECT_FALSE(lf.unheld().any());
  // lowering at a_d -2 m/s²: no acceleration term, (13.20 + 1.5 · 0.28) · 1.5 = 20.43 A: unheld
  lifting.acceleration_desired = Vec<2>(-2.0, -2.0);
  for (int k = 0; k < 8; ++k)
    (void)lf.step(lifting);
  EXPECT_TRUE(lf.unheld().test(1));
}

TEST(LoadFeedback, ANonFiniteVelocityGivesNoFeedbackAndRestartsTheTimer) {
  auto lf = *iad::LoadFeedback<2>::create(params());
  for (int k = 0; k < 3; ++k)
    (void)lf.step(at(0.3, 0.0, 30.0));
  const auto out = lf.step(at(0.3, std::numeric_limits<double>::quiet_NaN(), 30.0));
  EXPECT_EQ(out.current, Vec<2>::Zero());
  EXPECT_FALSE(lf.unheld().any());
  (void)lf.step(at(0.3, 0.0, 30.0));
  EXPECT_FALSE(lf.unheld().any()) << "the timer started again";
}

TEST(LoadFeedback, RefusesBadParams) {
  auto p = params();
  p.gain[1] = -1.0;
  EXPECT_FALSE(iad::LoadFeedback<2>::create(p));
  p = params();
  p.band[0] = -0.01;
  EXPECT_FALSE(iad::LoadFeedback<2>::create(p));
  p = params();
  p.unheld_time = 2.0;
  EXPECT_FALSE(iad::LoadFeedback<2>::create(p));
  p = params();
  p.current_max[1] = 0.0;
  EXPECT_FALSE(iad::LoadFeedback<2>::create(p));
  p = params();
  p.current_margin = -0.1;
  EXPECT_FALSE(iad::LoadFeedback<2>::create(p));
  p = params();
  p.inertia[1] = -1.0;
  EXPECT_FALSE(iad::LoadFeedback<2>::create(p));
}

TEST(LoadFeedback, StepDoesNotAllocate) {
  auto lf = *iad::LoadFeedback<2>::create(params());
  (void)lf.step(at(0.3, 0.2, 25.0));
  iad::test::AllocationCounter c;
  for (int k = 0; k < 100; ++k)
    (void)lf.step(at(0.3, 0.2 + 0.001 * k, 25.0));
  EXPECT_EQ(c.count(), 0u);
}
