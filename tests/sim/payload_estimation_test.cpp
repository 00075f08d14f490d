// The payload estimate in the closed loop (docs/control_law.md#the-payload-online), on the
// simulated IAD and, built again in tests/mujoco, on the MuJoCo device: payloads the model is not
// told are attached at rest, while x moves and while y moves, and in a pick and place; every
// assertion is on the plant's state (z's drive side, its speed), the faults latched and the
// estimate:
//   - 20, 60 and 113 kg cause no stop and no fault; z moves at most 5, 15 and 30 mm and comes
//     to rest; at rest the estimate is within z's stiction (f_s / g) of the truth;
//   - once z has moved (the pick and place lifts it), the estimate is within 5 % of the truth or
//     3 kg, whichever is larger, 2 s later and to the end;
//   - x's velocity tracking with the payload is as good as without it (RMS within 20 %);
//   - without the estimate, the standstill function stops the device.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/operators.hpp"
#include "iad/sim/scenario.hpp"
#include "shipped_config.hpp"

namespace {

const iad::io::Config& config() {
  return iad::test::shipped_config();
}

using Outcome = iad::test::Trace;

Outcome run(const std::string& scenario, double kg, double at, bool estimate = true,
            double payload = 0.0, double seconds = 0.0) {
  iad::sim::RunOptions o;
  o.scenario = scenario;
  o.seed = 3;
  o.payload = payload;
  if (seconds > 0.0) o.seconds = seconds;
  if (kg > 0.0) {
    auto e = iad::sim::parse_fault("payload-add@" + std::to_string(at) + "=" + std::to_string(kg));
    EXPECT_TRUE(e) << e.error().message;
    o.faults.push_back(*e);
  }
  o.engine = iad::test::engine();
  iad::ControllerParams<4> cp = config().controller;
  cp.payload_estimation.enabled = estimate;
  auto r = iad::sim::run_scenario(*config().simulation, cp, o);
  EXPECT_TRUE(r) << r.error().message;
  return Outcome{r ? *r : iad::sim::Recording{}};
}

double latched(const Outcome& r) {
  const auto& f = r["faults_latched"];
  return f.empty() ? -1.0 : *std::max_element(f.begin(), f.end());
}

// f_s / g of the plant's z: how close the estimate can be at rest [kg]
double stiction_kg() {
  const auto& z = config().simulation->device.plant.axes[2];
  return z.stiction_ratio * z.coulomb / z.gravity;
}

struct Case {
  const char* motion;  // the scenario: at rest ("replay" of no force), x or y moving
  double kg;
  double sink_max;  // [m], the bound asked for
};

class Attach : public ::testing::TestWithParam<Case> {};

TEST_P(Attach, CausesNoStopAndZComesToRestWithinItsBound) {
  const Case c = GetParam();
  const std::string scenario = std::string(c.motion) == "rest" ? "rest" : c.motion;
  constexpr double kAt = 2.0;
  Outcome r;
  if (scenario == "rest") {
    // no operator: the replay of a silent hand
    iad::sim::RunOptions o;
    o.scenario = "replay";
    o.seed = 3;
    o.replay_force.assign(4000, iad::Vec<4>::Zero());  // 8 s
    auto e = iad::sim::parse_fault("payload-add@2=" + std::to_string(c.kg));
    ASSERT_TRUE(e);
    o.faults.push_back(*e);
    o.engine = iad::test::engine();
    auto rec = iad::sim::run_scenario(*config().simulation, config().controller, o);
    ASSERT_TRUE(rec) << rec.error().message;
    r.rec = *rec;
  } else {
    r = run(scenario, c.kg, kAt);
  }
  ASSERT_GT(r.rec.rows(), 0u);
  const auto& z = r["z_drive_position"];
  const auto& vz = r["z_drive_velocity"];
  const auto& est = r["payload_estimate"];
  const auto& payload = r["payload"];
  const std::size_t k0 = r.at(kAt);
  EXPECT_EQ(payload.back(), c.kg) << "the plant carries it";
  double moved = 0.0;
  for (std::size_t k = k0; k < z.size(); ++k)
    moved = std::max(moved, std::fabs(z[k] - z[k0]));
  const double error = std::fabs(est.back() - c.kg);
  std::printf(
      "%-16s %5.0f kg: z moved %5.1f mm (bound %2.0f), |v_z| at the end %.1e m/s, "
      "estimate %6.2f kg (error %.2f, z's stiction allows %.1f)\n",
      c.motion, c.kg, 1e3 * moved, 1e3 * c.sink_max, std::fabs(vz.back()), est.back(), error,
      stiction_kg());
  EXPECT_EQ(latched(r), 0.0) << "no fault";
  EXPECT_TRUE(r.rec.safety.events().empty()) << "not even a warning";
  EXPECT_LE(moved, c.sink_max);
  EXPECT_LT(std::fabs(vz.back()), 1e-3) << "z at rest";
  EXPECT_LE(error, stiction_kg()) << "at rest, within z's stiction";
}

INSTANTIATE_TEST_SUITE_P(
    PayloadEstimation, Attach,
    ::testing::Values(Case{"rest", 20, 0.005}, Case{"rest", 60, 0.015}, Case{"rest", 113, 0.030},
                      Case{"back-and-forth-x", 20, 0.005}, Case{"back-and-forth-x", 60, 0.015},
                      Case{"back-and-forth-x", 113, 0.030}, Case{"back-and-forth-y", 20, 0.005},
                      Case{"back-and-forth-y", 60, 0.015}, Case{"back-and-forth-y", 113, 0.030}),
    [](const auto& p) {
      std::string n =
          std::string(p.param.motion) + "_" + std::to_string(static_cast<int>(p.param.kg)) + "kg";
      std::replace(n.begin(), n.end(), '-', '_');
      return n;
    });

// the pick and place: attached during the hold at the point, then z lifted and lowered
class PickPlace : public ::testing::TestWithParam<double> {};

TEST_P(PickPlace, OnceZHasMovedTheEstimateIsWithinItsToleranceIn2s) {
  const double kg = GetParam();
  auto op = iad::sim::PickPlace::create(config().simulation->operators.pick_place,
                                        iad::Vec<3>::Ones(), iad::Vec<3>::Ones(), 0.002);
  ASSERT_TRUE(op);
  const double attach = op->hold_start() + 0.5;
  const double lift = op->hold_end();  // z starts to move
  const Outcome r = run("pick-place", kg, attach);
  ASSERT_GT(r.rec.rows(), 0u);
  const auto& est = r["payload_estimate"];
  const auto& z = r["z_drive_position"];
  const auto& time = r["time"];
  const double tolerance = std::max(0.05 * kg, 3.0);
  double worst = 0.0, z_top = z.front();
  for (std::size_t k = r.at(lift + 2.0); k < est.size(); ++k)
    worst = std::max(worst, std::fabs(est[k] - kg));
  for (double v : z)
    z_top = std::max(z_top, v);
  // the first time, after z started to move, from which the estimate stays within tolerance
  double settled = time.back();
  for (std::size_t k = est.size(); k-- > r.at(lift);) {
    if (std::fabs(est[k] - kg) > tolerance) break;
    settled = time[k];
  }
  std::printf(
      "pick-place %5.0f kg: z lifted %.0f mm; the estimate within %.2f kg from %.2f s "
      "after z moved; worst from 2 s on %.2f kg\n",
      kg, 1e3 * (z_top - z.front()), tolerance, settled - lift, worst);
  EXPECT_EQ(latched(r), 0.0) << "no fault";
  EXPECT_GT(z_top - z.front(), 0.1) << "z was lifted";
  EXPECT_LE(worst, tolerance);
}

INSTANTIATE_TEST_SUITE_P(PayloadEstimation, PickPlace, ::testing::Values(20.0, 60.0, 113.0),
                         [](const auto& p) {
                           return std::to_string(static_cast<int>(p.param)) + "kg";
                         });

// x's velocity error (v_d against the plant's drive velocity), CT carrying a payload: with the
// estimate (the model not told) as good as with the model told the truth (RMS within 20 %)
double x_error_rms(const Outcome& r, double from, double to) {
  const auto& vd = r["x_velocity_desired"];
  const auto& v = r["x_drive_velocity"];
  double s = 0.0;
  std::size_t n = 0;
  for (std::size_t k = r.at(from); k < r.at(to); ++k, ++n)
    s += (vd[k] - v[k]) * (vd[k] - v[k]);
  return n > 0 ? std::sqrt(s / static_cast<double>(n)) : std::nan("");
}

TEST(PayloadEstimation, TrackingWithTheEstimateIsAsGoodAsWithTheModelTold) {
  for (double kg : {0.0, 20.0, 60.0, 113.0}) {
    // told: the estimate off, the model's payload the plant's
    iad::sim::RunOptions o;
    o.scenario = "back-and-forth-x";
    o.seed = 3;
    o.payload = kg;
    o.engine = iad::test::engine();
    iad::ControllerParams<4> told = config().controller;
    told.payload_estimation.enabled = false;
    told.model.payload = kg;
    auto a = iad::sim::run_scenario(*config().simulation, told, o);
    ASSERT_TRUE(a) << a.error().message;
    // estimated: the model starts at 0 kg and finds it
    auto b = iad::sim::run_scenario(*config().simulation, config().controller, o);
    ASSERT_TRUE(b) << b.error().message;
    const Outcome ra{*a}, rb{*b};
    const double with_told = x_error_rms(ra, 2.0, 12.0), estimated = x_error_rms(rb, 2.0, 12.0);
    std::printf(
        "x's velocity error RMS with %3.0f kg: model told %.4f m/s, estimated %.4f m/s "
        "(ratio %.3f; estimate %.1f kg)\n",
        kg, with_told, estimated, estimated / with_told, rb["payload_estimate"].back());
    EXPECT_EQ(latched(ra), 0.0);
    EXPECT_EQ(latched(rb), 0.0);
    EXPECT_LE(estimated, 1.2 * with_told);
  }
}

// the same device before and after a payload is attached, for the record: under partial
// compensation (β_m 0.9) the error grows with the mass moved, so no bound is asserted
TEST(PayloadEstimation, TrackingBeforeAndAfterAnAttachIsMeasured) {
  for (double kg : {60.0, 113.0}) {
    const Outcome r = run("back-and-forth-x", kg, 4.5);
    const double before = x_error_rms(r, 0.5, 4.5), after = x_error_rms(r, 6.5, 10.5);
    std::printf(
        "x's velocity error RMS, %3.0f kg attached at 4.5 s: a push period before "
        "%.4f m/s, one after %.4f m/s (ratio %.3f)\n",
        kg, before, after, after / before);
    EXPECT_EQ(latched(r), 0.0);
    // x's mass grows by 60 or 113 kg on 507 (x1.12, x1.22): the 10 % of inertia left to the
    // feedback grows with it, and no more than half again
    EXPECT_LE(after, 1.5 * before);
  }
}

// a standstill window the config turned off stays off: the estimate never switches it on
TEST(PayloadEstimation, AStandstillWindowTurnedOffStaysOff) {
  iad::sim::RunOptions o;
  o.scenario = "back-and-forth-x";
  o.seed = 3;
  auto e = iad::sim::parse_fault("payload-add@2=113");
  ASSERT_TRUE(e);
  o.faults.push_back(*e);
  o.engine = iad::test::engine();
  iad::ControllerParams<4> cp = config().controller;
  cp.safety.standstill_window.setZero();
  auto rec = iad::sim::run_scenario(*config().simulation, cp, o);
  ASSERT_TRUE(rec) << rec.error().message;
  for (const auto& ev : rec->safety.events())
    EXPECT_NE(ev.fault, iad::Fault::Standstill);
}

TEST(PayloadEstimation, WithoutTheEstimateTheStandstillFunctionStopsTheDevice) {
  const Outcome r = run("back-and-forth-x", 60.0, 2.0, false);
  ASSERT_GT(r.rec.rows(), 0u);
  bool standstill = false;
  for (const auto& e : r.rec.safety.events())
    standstill = standstill || (e.fault == iad::Fault::Standstill && e.latched);
  EXPECT_TRUE(standstill);
  EXPECT_EQ(r["payload_estimate"].back(), 0.0) << "the model keeps its payload";
}

}  // namespace
