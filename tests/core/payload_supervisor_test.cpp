// PayloadSupervisor alone on the gravity axis of one axis (z: M 150 kg, K_f 200 N/A, f_c 60 N),
// fed the force balance of a payload at rest: the model's payload follows the estimate no faster
// than rate_max, the standstill window widens while the estimate is uncertain and narrows, with a
// re-armed travel, once it has settled; a held axis (brake, power ramp), a latched fault, a
// saturated current and a repeated sample are not used. The balance is the closed form
// K_f i = (M + m_p) g at rest, not the estimator's own model.
#include "iad/core/payload_supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "no_alloc.hpp"

using iad::Vec;

namespace {

constexpr double kT = 0.002;
constexpr double kG = 9.81;

iad::PayloadSupervisorParams<1> z_axis() {
  iad::PayloadSupervisorParams<1> p;
  p.estimation.enabled = true;
  p.model.mass.setConstant(150.0);
  p.model.gravity.setConstant(kG);
  p.model.coulomb.setConstant(60.0);
  p.model.payload_max = 113.0;
  p.drive.force_constant.setConstant(200.0);
  p.drive.current_max.setConstant(30.0);
  p.standstill_window.setConstant(0.02);
  return p;
}

struct Rig {
  iad::PayloadSupervisor<1> sup;
  iad::DecoupledAxesModel<1> model;
  iad::PayloadSupervisor<1>::Input in;
  explicit Rig(const iad::PayloadSupervisorParams<1>& p)
      : sup(*iad::PayloadSupervisor<1>::create(p, kT)),
        model(*iad::DecoupledAxesModel<1>::create(p.model)) {
    in.new_sample.set(0);
    in.dt = kT;
  }
  // a period at rest carrying `payload` kg: the current that holds it
  iad::PayloadSupervisor<1>::Output hold(double payload) { return lift(payload, 0.0); }
  // a period lifting `payload` kg at the constant speed v > 0: K_f i = (M + m_p) g + f_c (1 -
  // e^{-α v}) (the model's friction law, paper eq. 16, with α = 100 s/m and no viscous term)
  iad::PayloadSupervisor<1>::Output lift(double payload, double v) {
    in.velocity[0] = v;
    const double friction = v > 0.0 ? 60.0 * (1.0 - std::exp(-100.0 * v)) : 0.0;
    in.last_current[0] = ((150.0 + payload) * kG + friction) / 200.0;
    const auto out = sup.step(in, model);
    if (out.updated) model.set_payload(out.payload);
    return out;
  }
};

}  // namespace

TEST(PayloadSupervisor, TheModelFollowsTheEstimateNoFasterThanItsRate) {
  Rig r(z_axis());
  double last = r.sup.model_payload();
  EXPECT_EQ(last, 0.0);
  double fastest = 0.0;
  for (int k = 0; k < 1500; ++k) {  // 3 s
    const auto out = r.hold(60.0);
    ASSERT_TRUE(out.updated);
    EXPECT_EQ(out.axis, 0);
    fastest = std::max(fastest, std::fabs(out.payload - last));
    last = out.payload;
  }
  EXPECT_LE(fastest, 3000.0 * kT + 1e-12);    // rate_max 3000 kg/s: 6 kg per period
  EXPECT_NEAR(last, 60.0, 60.0 / kG / 10.0);  // f_c / g is the rest's ambiguity; much closer
}

// At rest the friction is anywhere in ±f_c: once the residual is within it the estimate stops
// updating and keeps its spread, so the window stays wide; it settles once z moves.
TEST(PayloadSupervisor, TheWindowWidensWhileUncertainAndNarrowsWithARearmOnceSettled) {
  Rig r(z_axis());
  double widest = 0.0;
  int rearms = 0;
  double window = 0.0;
  for (int k = 0; k < 2500; ++k) {
    const auto out = k < 500 ? r.hold(100.0) : r.lift(100.0, 0.05);
    ASSERT_GT(out.standstill_window, 0.0);
    window = out.standstill_window;
    widest = std::max(widest, window);
    rearms += out.rearm ? 1 : 0;
  }
  EXPECT_GT(widest, 0.02);   // widened: κ σ_peak on top of the base
  EXPECT_LE(widest, 0.035);  // never beyond w_max
  EXPECT_EQ(window, 0.02);   // settled: the base again
  EXPECT_EQ(rearms, 1);      // the travel measured anew once, where it settled
}

TEST(PayloadSupervisor, AHeldAxisALatchedFaultOrARepeatedSampleLeaveTheModelAsItIs) {
  Rig r(z_axis());
  r.in.held.set(0);  // a brake holds: the balance lacks its force
  for (int k = 0; k < 500; ++k)
    EXPECT_FALSE(r.hold(80.0).updated);
  r.in.held = iad::AxisMask{};
  r.in.latched = true;
  for (int k = 0; k < 500; ++k)
    EXPECT_EQ(r.hold(80.0).payload, 0.0);
  r.in.latched = false;
  r.in.new_sample = iad::AxisMask{};
  for (int k = 0; k < 500; ++k)
    EXPECT_EQ(r.hold(80.0).payload, 0.0);
  r.in.new_sample.set(0);
  r.in.last_current[0] = 29.0;  // beyond 0.95 I_max: saturated
  const auto out = r.sup.step(r.in, r.model);
  EXPECT_EQ(out.payload, 0.0);
  EXPECT_EQ(r.hold(80.0).updated, true);
}

TEST(PayloadSupervisor, OffOrWithoutAWeightItDoesNothing) {
  auto p = z_axis();
  p.estimation.enabled = false;
  Rig off(p);
  EXPECT_EQ(off.hold(50.0).axis, -1);
  p = z_axis();
  p.model.gravity.setConstant(0.0);
  Rig flat(p);
  const auto out = flat.hold(50.0);
  EXPECT_EQ(out.axis, -1);
  EXPECT_FALSE(out.updated);
}

TEST(PayloadSupervisor, AWindowTurnedOffStaysOff) {
  auto p = z_axis();
  p.standstill_window.setConstant(0.0);
  Rig r(p);
  for (int k = 0; k < 300; ++k)
    EXPECT_EQ(r.hold(100.0).standstill_window, 0.0);
}

TEST(PayloadSupervisor, AReleaseHoldsCurrentSeedsTheEstimateAndTheModelAtOnce) {
  Rig r(z_axis());
  (void)r.hold(0.0);
  // the hold carried the load with 10 A: K_f i / g - M = 2000 / 9.81 - 150 = 53.87 kg
  r.in.seed[0] = 10.0;
  const auto out = r.hold(60.0);
  EXPECT_TRUE(out.updated);
  EXPECT_NEAR(out.payload, 2000.0 / kG - 150.0, 1e-9);
  EXPECT_NEAR(r.sup.model_payload(), out.payload, 1e-12);
  EXPECT_NEAR(r.sup.estimator().estimate(), out.payload, 1e-9);
  EXPECT_FALSE(r.sup.estimator().updated()) << "a seed, not a sample: no window widens";
  // a current beyond what the range explains: the range's end
  r.in.seed[0] = 20.0;
  EXPECT_EQ(r.hold(60.0).payload, 113.0);
  r.in.seed[0] = 1.0;
  EXPECT_EQ(r.hold(60.0).payload, 0.0);
  // the handle pushed down 100 N while the hold carried 10 A: the load is what the drive and
  // the push hold together, (2000 - 100) / 9.81 - 150 = 43.68 kg
  r.in.seed[0] = 10.0;
  r.in.force[0] = -100.0;
  EXPECT_NEAR(r.hold(60.0).payload, 1900.0 / kG - 150.0, 1e-9);
  r.in.force[0] = std::nan("");  // no push known: the current alone
  EXPECT_NEAR(r.hold(60.0).payload, 2000.0 / kG - 150.0, 1e-9);
}

TEST(PayloadSupervisor, StepDoesNotAllocate) {
  Rig r(z_axis());
  (void)r.hold(20.0);
  iad::test::AllocationCounter c;
  for (int k = 0; k < 200; ++k)
    (void)r.hold(20.0);
  EXPECT_EQ(c.count(), 0u);
}
