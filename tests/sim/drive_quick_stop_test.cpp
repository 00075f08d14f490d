// The simulated drive's quick stop (include/iad/sim/drive_quick_stop.hpp): alone against
// hand-computed periods (M 100 kg, K_f 50 N/A, I_max 30 A, a_qs 2 m/s², T 2 ms: the loop's gain
// (M/K_f) ω_v = 100 A per m/s, its integral 1 A per m/s a period, its window e = 0.03 m), then
// on the simulated device (the project's plant) judged on the plant: a drive handed its quick
// stop at 0.7 m/s under a 300 N push stops on its ramp with its own encoder and holds.
#include "iad/sim/drive_quick_stop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "iad/sim/simulated_device.hpp"

namespace {

iad::sim::DriveQuickStop make() {
  iad::sim::DriveQuickStopParams p;
  p.deceleration = 2.0;
  p.mass = 100.0;
  p.force_constant = 50.0;
  p.current_max = 30.0;
  p.period = 0.002;
  auto d = iad::sim::DriveQuickStop::create(p);
  EXPECT_TRUE(d) << d.error().message;
  return *d;
}

iad::sim::DriveQuickStop::Input at(double x, double v, double i) {
  iad::sim::DriveQuickStop::Input in;
  in.engage = true;
  in.position = x;
  in.velocity = v;
  in.current = i;
  return in;
}

}  // namespace

// entry at the state the drive has: its current first (no step), then the loop on the ramp
TEST(DriveQuickStop, EntersAtItsOwnCurrentAndFollowsItsRamp) {
  auto d = make();
  auto out = d.step(at(0.0, 1.0, 2.0));
  EXPECT_TRUE(out.active);
  EXPECT_FALSE(out.holding);
  EXPECT_DOUBLE_EQ(out.current, 2.0);  // e_v = 0: the integral, the current it had
  // v_r 0.996, x_r = 0.001 (1 + 0.996) = 0.001996; at x 0.002, v 1:
  // e_v = 0.996 + 10 (0.001996 - 0.002) - 1 = -0.00404; u = 2 - 0.404
  out = d.step(at(0.002, 1.0, 2.0));
  EXPECT_NEAR(out.current, 1.596, 1e-12);
  EXPECT_NEAR(d.position_reference(), 0.001996 + 0.001 * (0.996 + 0.992), 1e-15);
  // the integral took 1 A per m/s of e_v: 2 - 0.00404; the next period at e_v = -0.008
  // (x on x_r, v 0.992 + 0.008): u = 1.99596 - 0.8
  const double xr = d.position_reference();
  out = d.step(at(xr, 1.0, 2.0));
  EXPECT_NEAR(out.current, 1.99596 - 0.8, 1e-12);
}

// the ramp ends at rest (then it holds); a current beyond ±I_max is clamped and not integrated;
// the reference never lags the axis by more than e
TEST(DriveQuickStop, SaturatesWithoutWindingUpHoldsAtTheRampsEndAndKeepsWithinItsWindow) {
  auto d = make();
  (void)d.step(at(0.0, 0.01, 0.0));
  auto out = d.step(at(0.0, 0.01, 0.0));  // v_r: 0.01 - 2 (0.004) = 0.002
  EXPECT_FALSE(out.holding);
  out = d.step(at(0.0, 0.01, 0.0));
  out = d.step(at(0.0, 0.01, 0.0));
  EXPECT_TRUE(out.holding) << "0.01 m/s at 2 m/s² is three periods";
  EXPECT_TRUE(d.holding());
  // far off: the reference is within e = 0.03 m of the axis, the current at -I_max
  out = d.step(at(1.0, 3.0, 0.0));
  EXPECT_DOUBLE_EQ(out.current, -30.0);
  EXPECT_NEAR(d.position_reference(), 1.0 - 0.03, 1e-12);
  const double before = out.current;
  for (int k = 0; k < 50; ++k)
    out = d.step(at(1.0, 3.0, 0.0));
  EXPECT_EQ(out.current, before);
  // back on the reference at rest: the integral did not wind up while saturated, so the
  // current is the position error's alone, within the limit
  out = d.step(at(d.position_reference(), 0.0, 0.0));
  EXPECT_GT(out.current, -30.0);
  // released: no current of its own; engaged again: a new entry at the new state
  out = d.step({});
  EXPECT_FALSE(out.active);
  EXPECT_FALSE(d.active());
  out = d.step(at(0.5, 0.0, 7.0));
  EXPECT_DOUBLE_EQ(out.current, 7.0);
  EXPECT_DOUBLE_EQ(d.position_reference(), 0.5);
  // a non-finite reading is none: the reference and the speed 0 stand in
  out = d.step(at(std::numeric_limits<double>::quiet_NaN(), std::nan(""), 0.0));
  EXPECT_TRUE(std::isfinite(out.current));
}

TEST(DriveQuickStop, RefusesBadParameters) {
  iad::sim::DriveQuickStopParams p;
  EXPECT_TRUE(iad::sim::DriveQuickStop::create(p));
  p.deceleration = 0.0;
  EXPECT_FALSE(iad::sim::DriveQuickStop::create(p));
  p.deceleration = 1.0;
  p.velocity_bandwidth = 0.0;
  EXPECT_FALSE(iad::sim::DriveQuickStop::create(p));
  p.velocity_bandwidth = 50.0;
  p.mass = -1.0;
  EXPECT_FALSE(iad::sim::DriveQuickStop::create(p));
}

// on the simulated device (no controller: the command is written by hand): x at 0.7 m/s under
// a 300 N push is handed to its drive's quick stop; the plant stops within v²/(2 a_qs) plus the
// loop's lag, stays within a few mm of where it stopped while the push goes on, and the
// command's current (0 A) is not what drives it
TEST(DriveQuickStop, OnTheSimulatedDeviceAPushedAxisStopsOnTheRampAndHolds) {
  iad::sim::SimulatedDeviceParams p;
  auto dev = iad::sim::SimulatedDevice::create(p, 1);
  ASSERT_TRUE(dev) << dev.error().message;
  // bring x to about 0.7 m/s by hand: 20 A for a while
  iad::CommandFrame<4> cmd;
  cmd.current = iad::Vec<4>(20.0, 0.0, dev->axis(2).hold_current(), 0.0);
  cmd.brake.set(2);
  int k = 0;
  for (; k < 2000 && dev->state().axes[0].drive_velocity < 0.7; ++k) {
    dev->write(cmd);
    dev->advance(iad::Vec<4>(300.0, 0.0, 0.0, 0.0));
  }
  const double v0 = dev->state().axes[0].drive_velocity;
  ASSERT_GE(v0, 0.7);
  const double x0 = dev->state().axes[0].drive_position;
  cmd.current[0] = 0.0;
  cmd.quick_stop.set(0);
  double x_stop = 0.0;
  bool stopped = false;
  for (int j = 0; j < 3000; ++j) {
    dev->write(cmd);
    dev->advance(iad::Vec<4>(300.0, 0.0, 0.0, 0.0));
    const auto s = dev->state();
    EXPECT_TRUE(s.quick_stop.test(0) || j == 0) << j;  // one period of command delay
    if (!stopped && std::fabs(s.axes[0].drive_velocity) < 1e-3 && j > 10) {
      stopped = true;
      x_stop = s.axes[0].drive_position;
    }
  }
  ASSERT_TRUE(stopped);
  const auto& a = p.plant.axes[0];
  const double ramp = v0 * v0 / (2.0 * a.quick_stop_deceleration);
  EXPECT_LT(x_stop - x0, ramp + 0.02) << "on its ramp, and the loop's lag";
  const auto s = dev->state();
  EXPECT_LT(std::fabs(s.axes[0].drive_velocity), 1e-3) << "at rest under the push";
  EXPECT_LT(std::fabs(s.axes[0].drive_position - x_stop), 0.005) << "held where it stopped";
  EXPECT_LT(s.axes[0].current, -2.0) << "the drive's own current holds the push";
  const auto f = dev->read();
  EXPECT_TRUE(f.has_current);
  EXPECT_DOUBLE_EQ(f.current[0], s.axes[0].current);
  std::printf("drive quick stop at %.3f m/s under 300 N: %.3f m (ramp %.3f), holds %.2f A\n", v0,
              x_stop - x0, ramp, s.axes[0].current);
}
