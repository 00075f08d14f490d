// An axis the controller cannot measure is handed to its drive's quick stop
// (docs/safety.md#the-drives-quick-stop), on the simulated device with the shipped config
// (also built for MuJoCo: tests/mujoco), asserting on the PLANT: where the drive side stops,
// its speed, its current, never on v_d or a mode flag.
//   - a 5 s sensor dropout under a 300 N push (unpowered, the push alone drove x at
//     (300 - 88) / 369 = 0.57 m/s to 5.93 m) ends at rest inside the travel;
//   - at v_sat, the drive stops within its own ramp's distance from where the controller lost
//     the axis, and holds there while the push goes on;
//   - the drive keeps the axis until the controller's own stop is over (the fault reset); the
//     controller then takes it back without a step in the plant's current beyond its power-up
//     ramp's, and the operator drives it again.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "iad/core/controller.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"
#include "shipped_config.hpp"

namespace {

using iad::ControllerType;
using iad::Vec;

constexpr double kT = 0.002;

const iad::io::Config& config() {
  return iad::test::shipped_config();
}

std::vector<Vec<4>> push_x(double force, double from, double seconds) {
  return iad::test::push(0, force, from, seconds, kT);
}

iad::sim::Recording run(ControllerType type, double payload, std::vector<Vec<4>> force,
                        const std::string& fault) {
  iad::sim::RunOptions o;
  o.scenario = "replay";
  o.controller = type;
  o.payload = payload;
  o.seed = 5;
  o.replay_force = std::move(force);
  o.faults.push_back(*iad::sim::parse_fault(fault));
  o.engine = iad::test::engine();
  auto p = config().controller;
  p.model.payload = payload;
  auto r = iad::sim::run_scenario(*config().simulation, p, o);
  EXPECT_TRUE(r) << r.error().message;
  return r ? *r : iad::sim::Recording{};
}

using iad::test::column;

bool quick(const iad::sim::Recording& r, std::size_t k, int axis) {
  return (static_cast<unsigned>(column(r, "quick_stop")[k]) >> axis) & 1u;
}

using iad::test::kDevice;

}  // namespace

// 300 N on x, the frames frozen from 1 s for 5 s (unpowered, the push drove x to 5.93 m at
// 0.57 m/s). The drive takes x after quick_stop_time and holds it; the device ends at rest
// inside the travel, for both controllers and both payloads; measured again, the controller
// leaves it with the drive (its stop, SS2, holds until a reset)
TEST(QuickStop, AFiveSecondDropoutUnderA300NPushEndsAtRestInsideTheTravel) {
  const auto& cp = config().controller;
  for (auto type : {ControllerType::Pid, ControllerType::ComputedTorque}) {
    for (double payload : {0.0, 113.0}) {
      SCOPED_TRACE(std::string(iad::to_string(type)) + " " + std::to_string(payload) + " kg");
      const auto r = run(type, payload, push_x(300.0, 0.2, 10.0), "dropout@1:5");
      const auto& x = column(r, "x_drive_position");
      const auto& xs = column(r, "x_structure_position");
      const auto& v = column(r, "x_drive_velocity");
      const auto& i = column(r, "x_current");
      const auto& time = column(r, "time");
      const std::size_t n = x.size();
      ASSERT_GT(n, 4000u);
      // inside the travel, with the bound's tolerance, all the way
      const double upper = cp.virtual_limits.upper[0] + cp.safety.bound_tolerance[0];
      EXPECT_LE(*std::max_element(xs.begin(), xs.end()), upper);
      EXPECT_LE(*std::max_element(x.begin(), x.end()), upper);
      // handed over within quick_stop_time of the dropout (and the period it takes to see it)
      const auto k0 = static_cast<std::size_t>(1.0 / kT);
      std::size_t k_qs = n;
      for (std::size_t k = k0; k < n && k_qs == n; ++k) {
        if (quick(r, k, 0)) k_qs = k;
      }
      ASSERT_LT(k_qs, n) << "x handed to its drive";
      EXPECT_LE(time[k_qs] - time[k0], cp.safety.quick_stop_time[0] + 2 * kT);
      // at rest a second after the dropout (its ramp from v_sat is 0.4 s), to the end, the push
      // held by the drive's own current
      for (std::size_t k = static_cast<std::size_t>(2.0 / kT); k < n; ++k) {
        ASSERT_LT(std::fabs(v[k]), 0.005) << "t=" << time[k];
        ASSERT_TRUE(quick(r, k, 0)) << "the drive keeps x until a reset, t=" << time[k];
      }
      EXPECT_LT(i[n - 1], -1.0) << "the drive holds the push";
      EXPECT_LT(std::fabs(x[n - 1] - x[static_cast<std::size_t>(2.0 / kT)]), 0.005);
      std::printf(
          "%s %s %3.0f kg: x %.3f m at the hand-over, %.3f m at the end (%.4f m/s), the "
          "drive's hold %.2f A\n",
          kDevice, iad::to_string(type), payload, x[k_qs], x[n - 1], v[n - 1], i[n - 1]);
    }
  }
}

// near v_sat (150 N): the drive stops x within the distance of its own ramp from the speed it
// had when the controller lost it (what it coasted for quick_stop_time, then v² / 2 a_qs, and
// what the loop lags), and holds it there while the push goes on
TEST(QuickStop, AtVsatTheDriveStopsOnItsOwnRamp) {
  const auto& cp = config().controller;
  const auto& ax = config().simulation->device.plant.axes[0];
  for (auto type : {ControllerType::Pid, ControllerType::ComputedTorque}) {
    SCOPED_TRACE(iad::to_string(type));
    const auto r = run(type, 0.0, push_x(150.0, 0.2, 5.0), "dropout@1.5:1");
    const auto& x = column(r, "x_drive_position");
    const auto& v = column(r, "x_drive_velocity");
    const std::size_t n = x.size();
    const auto k0 = static_cast<std::size_t>(1.5 / kT);
    const double v0 = v[k0];
    ASSERT_GT(v0, 0.6) << "near v_sat";
    double x_max = x[k0];
    for (std::size_t k = k0; k < n; ++k)
      x_max = std::max(x_max, x[k]);
    const double coast = v0 * (cp.safety.quick_stop_time[0] + 2 * kT);
    const double ramp = v0 * v0 / (2.0 * ax.quick_stop_deceleration);
    EXPECT_LE(x_max - x[k0], coast + ramp + 0.02) << "v at the loss " << v0;
    EXPECT_LT(std::fabs(v[n - 1]), 0.005);
    EXPECT_LT(x_max - x[n - 1], 0.005) << "held where it stopped, no way back";
    std::printf("%s %s: lost at %.3f m/s, stopped %.3f m on (ramp %.3f + coast %.3f)\n", kDevice,
                iad::to_string(type), v0, x_max - x[k0], ramp, coast);
  }
}

// the hand-back: a 150 N push, the frames frozen for 1 s (the last frame again, as a dropout),
// then the operator's reset, asked every period from 3 s until granted. The drive keeps x up to
// the reset; then the controller takes it back: the plant's current moves by no more than the
// power-up ramp's step per period, and the push drives the device again
TEST(QuickStop, TheControllerTakesTheAxisBackAtTheResetWithoutACurrentStep) {
  const auto& cp = config().controller;
  const auto pp = cp.power();
  for (auto type : {ControllerType::Pid, ControllerType::ComputedTorque}) {
    SCOPED_TRACE(iad::to_string(type));
    auto p = cp;
    p.type = type;
    auto ctl = iad::Controller<4>::create(p);
    ASSERT_TRUE(ctl) << ctl.error().message;
    auto dev =
        iad::sim::SimulatedDevice::create(config().simulation->device, 3, iad::test::engine());
    ASSERT_TRUE(dev) << dev.error().message;
    iad::SensorFrame<4> last;
    std::vector<double> current, velocity;
    int k_reset = -1, k_back = -1;
    bool held = true;
    // 1 s after the reset: short of the +x bound; t = 0 at the end of the tare
    for (int k = 0; k < 2000 + p.force.tare_samples; ++k) {
      const double t = k * kT - iad::test::tare_time(p);
      dev->apply_operator_force(Vec<4>(t >= 0.2 ? 150.0 : 0.0, 0.0, 0.0, 0.0));
      iad::SensorFrame<4> frame = dev->read();
      if (t >= 1.5 && t < 2.5) frame = last;  // frozen
      const auto out = ctl->step(frame);
      last = frame;
      if (t >= 3.0 && k_reset < 0 && ctl->reset_faults()) k_reset = k;
      if (t >= 2.0 && k_reset < 0) held = held && out.quick_stop.test(0);
      if (k_back < 0 && k_reset >= 0 && !out.quick_stop.test(0)) k_back = k;
      dev->write(out);
      dev->advance();
      current.push_back(dev->state().axes[0].current);
      velocity.push_back(dev->state().axes[0].drive_velocity);
    }
    EXPECT_TRUE(held) << "the drive keeps x until the reset";
    ASSERT_GE(k_reset, 0) << "the reset is granted";
    ASSERT_GE(k_back, 0) << "taken back";
    EXPECT_LE(k_back - k_reset, 5) << "at the reset";
    const auto kb = static_cast<std::size_t>(k_back);
    EXPECT_LT(std::fabs(velocity[kb - 1]), 0.005) << "at rest when taken back";
    double di = 0.0;
    for (std::size_t k = kb - 20; k < kb + 100; ++k)
      di = std::max(di, std::fabs(current[k + 1] - current[k]));
    EXPECT_LE(di, pp.resume_step[0] + 0.1) << "no current step at the hand-back";
    EXPECT_GT(velocity.back(), 0.3) << "the push drives the device again";
    std::printf(
        "%s %s: reset at %.3f s, taken back at %.3f s, largest current change %.2f A per "
        "period (the ramp's step %.2f), %.3f m/s at the end\n",
        kDevice, iad::to_string(type), k_reset * kT, k_back * kT, di, pp.resume_step[0],
        velocity.back());
  }
}
