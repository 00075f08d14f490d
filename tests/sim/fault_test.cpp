// Issue 6 item 3: each injected fault gets its reaction, and the device stays within the
// velocity limit, the deceleration limit and the virtual bounds, and comes to rest within the
// stopping distance the limits imply.
#include <gtest/gtest.h>

#include <cmath>

#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"

namespace {

using iad::SafetyMode;
using iad::sim::FaultKind;

struct Case {
  FaultKind kind;
  const char* scenario;
  double payload;
  SafetyMode expected;    ///< the mode at the end of the run (at least this severe)
  double detection_time;  ///< how long the monitor may take to react [s]
  /// z carries a weight the controller does not know (payload change, weak drive): it moves
  /// by itself until the standstill monitor latches a stop and its brake holds it
  bool z_unmodelled_weight{false};
};

iad::io::Config config() {
  auto c = iad::io::load_config(std::string(IAD_SOURCE_DIR) + "/configs/iad4.yaml");
  EXPECT_TRUE(c) << c.error().message;
  c->controller.virtual_limits.enabled = true;  // the bounds are part of what is checked
  return *c;
}

int severity(SafetyMode m) {
  switch (m) {
    case SafetyMode::Normal:
      return 0;
    case SafetyMode::HandsOff:
      return 1;
    case SafetyMode::Holding:
      return 2;
    case SafetyMode::Stopping:
      return 3;
    case SafetyMode::Stopped:
      return 3;  // stopping and stopped are the same reaction
  }
  return 0;
}

}  // namespace

class Faults : public ::testing::TestWithParam<Case> {};

TEST_P(Faults, ReactionAndLimitsHold) {
  const Case c = GetParam();
  const auto cfg = config();
  const auto& p = cfg.controller;
  const double fault_at = 3.0;
  iad::sim::RunOptions o;
  o.scenario = c.scenario;
  o.seconds = 9.0;
  o.payload = c.payload;
  o.faults.push_back({c.kind, fault_at, c.kind == FaultKind::Nan ? 0.02 : -1.0});
  if (c.kind == FaultKind::Dropout) o.faults.back().duration = 0.1;
  if (c.kind == FaultKind::Spike) o.faults.back().duration = 0.01;
  if (c.kind == FaultKind::Overrun) o.faults.back().duration = 0.05;
  const auto rec = iad::sim::run_scenario(*cfg.simulation, p, o);
  ASSERT_TRUE(rec) << rec.error().message;
  const auto& time = *rec->column("time");
  const auto& mode = *rec->column("safety_mode");
  const std::size_t n = time.size();
  double speed_at_fault = 0.0;
  for (int i = 0; i < 4; ++i) {
    const std::string a(iad::kIadAxisNames[static_cast<std::size_t>(i)]);
    const auto& vd = *rec->column(a + "_velocity_desired");
    const auto& ad = *rec->column(a + "_acceleration_desired");
    const auto& xr = *rec->column(a + "_position_reference");
    const auto& x = *rec->column(a + "_structure_position");
    const double lo = p.virtual_limits.lower[i], hi = p.virtual_limits.upper[i];
    const double tol = p.safety.bound_tolerance[i];
    double s_fault = 0.0, v_fault = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      ASSERT_LE(std::fabs(vd[k]), p.saturation.limit[i] + 1e-12) << a << " t=" << time[k];
      ASSERT_LE(std::fabs(ad[k]), p.acceleration.decel[i] + 1e-9) << a << " t=" << time[k];
      ASSERT_GE(xr[k], lo + p.virtual_limits.margin[i] - 1e-9) << a;
      ASSERT_LE(xr[k], hi - p.virtual_limits.margin[i] + 1e-9) << a;
      ASSERT_GE(x[k], lo - tol) << a << " t=" << time[k];
      ASSERT_LE(x[k], hi + tol) << a << " t=" << time[k];
      if (std::fabs(time[k] - fault_at) < 1e-9) {
        s_fault = xr[k];
        v_fault = std::fabs(vd[k]);
      }
    }
    speed_at_fault = std::max(speed_at_fault, v_fault);
    if (severity(c.expected) >= 1 && !(i == 2 && c.z_unmodelled_weight)) {  // z: below
      // at rest, within the distance of detection (speeding up at a⁺ until the monitor
      // reacts) plus braking at the smallest deceleration the interval allows (a⁺ near zero)
      EXPECT_EQ(vd[n - 1], 0.0) << a;
      const double a_plus = p.acceleration.accel[i];
      const double v_max = std::min(p.saturation.limit[i], v_fault + a_plus * c.detection_time);
      const double allowed = v_max * c.detection_time + v_max * v_max / (2.0 * a_plus) + 0.01;
      double travelled = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (time[k] >= fault_at) travelled = std::max(travelled, std::fabs(xr[k] - s_fault));
      }
      EXPECT_LE(travelled, allowed) << a << " v at fault " << v_fault;
    }
  }
  if (c.kind != FaultKind::PayloadDrop) {  // with 113 kg unmodelled on z, z latches first
    EXPECT_GT(speed_at_fault, 0.1) << "the device was moving when the fault came";
  }
  if (c.z_unmodelled_weight) {
    // z moves by itself: the standstill monitor stops the device and z is braked at once; its
    // drive side (where the brake acts) moves the standstill window plus, at the speed it had
    // when the stop latched, the brake's delay and two periods (the monitor's and the drive's),
    // and stays there, stopped (the structure side swings on the flexible mode, then settles)
    const auto& z = *rec->column("z_drive_position");
    const auto& vz = *rec->column("z_drive_velocity");
    const auto& brake = *rec->column("z_brake");
    const auto& plant_z = cfg.simulation->device.plant.axes[2];
    const double start = c.kind == FaultKind::PayloadDrop ? 0.0 : fault_at;
    double z0 = 0.0, travelled = 0.0, v_max = 0.0;
    bool latched = false, braked = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (time[k] <= start) z0 = z[k];
      if (time[k] >= start) travelled = std::max(travelled, std::fabs(z[k] - z0));
      latched = latched || (time[k] >= start && mode[k] >= 2.0);
      braked = braked || brake[k] == 1.0;
      if (latched && !braked) v_max = std::max(v_max, std::fabs(vz[k]));  // until it acts
    }
    ASSERT_TRUE(latched && braked);
    const double allowed =
        p.safety.standstill_window[2] + v_max * (plant_z.brake_delay + 2 * p.period) + 0.005;
    EXPECT_LE(travelled, allowed) << "z moved by itself; fastest before the brake " << v_max;
    EXPECT_EQ(static_cast<SafetyMode>(static_cast<int>(mode[n - 1])), SafetyMode::Stopped);
    EXPECT_EQ(brake[n - 1], 1.0) << "z's brake holds it";
    // the structure side still rings on its lightly damped flexible mode
    EXPECT_LT(std::fabs((*rec->column("z_structure_velocity"))[n - 1]), 0.01);
    EXPECT_NEAR(z[n - 1], z[n - 500], 1e-3) << "z does not creep in the last second";
  }
  const auto end_mode = static_cast<SafetyMode>(static_cast<int>(mode[n - 1]));
  EXPECT_GE(severity(end_mode), severity(c.expected))
      << iad::sim::to_string(c.kind) << ": ends " << iad::to_string(end_mode);
  // the plant comes to rest too (the structure's speed)
  if (severity(c.expected) >= 1) {
    for (const char* a : {"x", "y"}) {
      EXPECT_LT(std::fabs((*rec->column(std::string(a) + "_structure_velocity"))[n - 1]), 0.02)
          << a;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, Faults,
    ::testing::Values(
        Case{FaultKind::Dropout, "back-and-forth-x", 0, SafetyMode::Stopping, 0.12},  // blind 0.1 s
        Case{FaultKind::Nan, "back-and-forth-x", 0, SafetyMode::Stopping, 0.01},
        Case{FaultKind::Spike, "back-and-forth-x", 0, SafetyMode::Holding, 0.01},
        Case{FaultKind::StuckForce, "back-and-forth-x", 0, SafetyMode::Holding, 0.25},
        Case{FaultKind::EncoderGlitch, "back-and-forth-x", 0, SafetyMode::Stopping, 0.01},
        Case{FaultKind::CurrentLimit, "back-and-forth-x", 0, SafetyMode::Stopping, 0.15, true},
        Case{FaultKind::PayloadDrop, "back-and-forth-x", 113, SafetyMode::Stopping, 0.15,
             true},  // z from the start
        Case{FaultKind::PayloadAdd, "back-and-forth-x", 0, SafetyMode::Stopping, 0.15, true},
        Case{FaultKind::Overrun, "back-and-forth-x", 0, SafetyMode::Holding, 0.06},
        Case{FaultKind::Release, "back-and-forth-x", 0, SafetyMode::HandsOff, 0.55}),
    [](const auto& param_info) {
      std::string s(iad::sim::to_string(param_info.param.kind));
      for (auto& ch : s) {
        if (ch == '-') ch = '_';
      }
      return s;
    });

TEST(FaultSpec, ParsesKindsStartsAndDurations) {
  auto f = iad::sim::parse_fault("nan@2.5:0.1");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->kind, FaultKind::Nan);
  EXPECT_EQ(f->start, 2.5);
  EXPECT_EQ(f->duration, 0.1);
  f = iad::sim::parse_fault("release@4");
  ASSERT_TRUE(f);
  EXPECT_LT(f->duration, 0.0);  // until the end
  for (const char* bad : {"nan", "nan@", "nan@x", "bogus@1", "nan@1:0", "nan@-1", "nan@1:abc"}) {
    EXPECT_FALSE(iad::sim::parse_fault(bad)) << bad;
  }
  EXPECT_NE(iad::sim::parse_fault("bogus@1").error().message.find("stuck-force"),
            std::string::npos);
}
