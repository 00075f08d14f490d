// The person as a hard pusher and as one who lets go, on the simulated device with the shipped
// config (tests/mujoco builds this file again for the MuJoCo device), asserting on the plant:
//  - a steady push anywhere in the sensor's range (up to 449 N) at v_sat, with 0 and 113 kg:
//    computed torque (the push fed forward, as shipped) holds the drive within 2 % of v_sat on
//    x and triggers no stop; the handle stays within SLS's contract; on y the structure's mode
//    with the payload on the column rings as v_sat is reached: within 2 % once it has rung
//    out, never near SLS;
//  - letting go never speeds the device up beyond what the jerk cap must allow: once the
//    handle force has fallen to zero the drive's speed grows by at most a_d²/(2J) (the command
//    that must turn its acceleration round under the cap J) plus the lag of the loop, at most
//    0.05 m/s, for square pushes of ±200 N released at every phase, the variable admittance
//    off and on;
//  - ratchet pushes toward a wall keep the handle within SLS's contract and inside the bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"
#include "shipped_config.hpp"

namespace {

using iad::Vec;

constexpr double kT = 0.002;
using iad::test::kDevice;

iad::sim::Recording run(const iad::ControllerParams<4>& p, std::vector<Vec<4>> force,
                        double payload = 0.0) {
  const auto& c = iad::test::shipped_config();
  iad::sim::RunOptions o;
  o.scenario = "replay";
  o.seed = 3;
  o.payload = payload;
  o.replay_force = std::move(force);
  return iad::test::run(*c.simulation, p, o);
}

using iad::test::any_stop;
using iad::test::column;

std::size_t at(double t) {
  return static_cast<std::size_t>(std::llround(t / kT));
}

}  // namespace

// SLS's contract: the drive's speed at the limit plus what the drive and the push can add in
// the three periods of detection, 0.77 + 3T (K_f I_max + F)/M = 0.793 m/s on x at 449 N
TEST(HardPush, AnyPushInTheSensorsRangeIsHeldAtVsatWithoutAStop) {
  const auto& c = iad::test::shipped_config();
  const auto& p = c.controller;
  ASSERT_TRUE(p.computed_torque.force_feedforward) << "the shipped law feeds the push forward";
  const auto& plant = c.simulation->device.plant.axes;
  for (int axis : {0, 1}) {
    const char* a = axis == 0 ? "x" : "y";
    for (double payload : {0.0, 113.0}) {
      for (double f : {100.0, 180.0, 300.0, 449.0, -449.0}) {
        // from mid-stroke, 1.3 s: at v_sat for 0.8 s, before the band of the virtual limits
        std::vector<Vec<4>> force(at(1.5), Vec<4>::Zero());
        for (std::size_t k = at(0.2); k < force.size(); ++k)
          force[k][axis] = f;
        const auto r = run(p, force, payload);
        const auto& vd = column(r, std::string(a) + "_drive_velocity");
        const auto& vh = column(r, std::string(a) + "_structure_velocity");
        double drive = 0.0, drive_late = 0.0, handle = 0.0;
        for (std::size_t k = 0; k < vd.size(); ++k) {
          drive = std::max(drive, std::fabs(vd[k]));
          if (k >= at(1.1)) drive_late = std::max(drive_late, std::fabs(vd[k]));
          handle = std::max(handle, std::fabs(vh[k]));
        }
        const double vsat = p.saturation.limit[axis];
        const double m = plant[static_cast<std::size_t>(axis)].mass + payload;
        const double contract =
            p.safety.speed_limit[axis] +
            3.0 * kT * (p.drive.force_constant[axis] * p.drive.current_max[axis] + std::fabs(f)) /
                m;
        EXPECT_FALSE(any_stop(r)) << kDevice << " " << a << " " << f << " N, " << payload << " kg";
        EXPECT_LE(handle, contract) << kDevice << " " << a << " " << f << " N, " << payload;
        EXPECT_LE(drive_late, 1.02 * vsat) << kDevice << " " << a << " " << f << " N, " << payload;
        if (axis == 0) {
          EXPECT_LE(drive, 1.02 * vsat) << kDevice << " " << f << " N, " << payload;
        }
        std::printf(
            "%s %s %+5.0f N %3.0f kg: drive %.4f (late %.4f), handle %.4f m/s; SLS "
            "contract %.3f\n",
            kDevice, a, f, payload, drive, drive_late, handle, contract);
      }
    }
  }
}

// square pushes of ±200 N on x (period 2 s) let go at every phase: every 10 ms from 60 ms to
// 0.15 s into the first push from rest (the command behind its target under the jerk cap), and
// every 0.1 s of the second period. (Within 60 ms of a force step the command's acceleration is
// still rising toward the admittance's: a release there lets the command deliver what the push
// has already given the admittance, up to 0.08 m/s at 40 ms; docs/safety.md#letting-go.) Once the
// sensor reads no force the command v_d grows by at most what the jerk cap must allow, a_d²/(2J),
// plus what the force filter still passes, |a_d| τ_f (τ_f = √2/(2π f_f), its group delay), plus
// 0.01 m/s; the drive's speed by that plus the loop's lag behind the command, |a_d| (M − β_m
// M̂)/(K_f K_fb + f_v). Before the admittance stopped running ahead of the jerk limiter the command
// grew 0.094 m/s where this allows 0.083.
TEST(LettingGo, NeverSpeedsTheDeviceUpBeyondWhatTheJerkCapMustAllow) {
  const auto& c = iad::test::shipped_config();
  const auto& plant = c.simulation->device.plant.axes[0];
  std::vector<double> releases;
  for (int j = 6; j <= 15; ++j)
    releases.push_back(0.2 + 0.01 * j);
  for (int j = 0; j < 20; ++j)
    releases.push_back(2.2 + 0.1 * j);
  for (bool variable : {false, true}) {
    auto p = c.controller;
    p.variable_admittance.enabled = variable;
    const double jerk = p.jerk.jerk_limit[0];
    const double filter = std::sqrt(2.0) / (2.0 * M_PI * p.force.lowpass_hz[0]);
    const double lag =
        (plant.mass - p.computed_torque.beta_inertia[0] * p.model.mass[0]) /
        (p.drive.force_constant[0] * p.computed_torque.feedback_gain[0] + p.model.viscous[0]);
    double worst_command = -1.0, worst_drive = -1.0;
    for (double release : releases) {
      std::vector<Vec<4>> force(at(release + 1.5), Vec<4>::Zero());
      for (std::size_t k = at(0.2); k < at(release); ++k) {
        const double t = static_cast<double>(k) * kT - 0.2;
        force[k][0] = std::fmod(t, 2.0) < 1.0 ? 200.0 : -200.0;
      }
      const auto r = run(p, force);
      const auto& v = column(r, "x_drive_velocity");
      const auto& vd = column(r, "x_velocity_desired");
      const auto& ad = column(r, "x_acceleration_desired");
      const auto& fx = column(r, "x_force");
      // the release: the first period whose reading is within the dead band (and the noise)
      std::size_t k0 = at(release);
      while (k0 < fx.size() && std::fabs(fx[k0]) > p.force.deadband[0] + 1.0)
        ++k0;
      ASSERT_LT(k0, v.size());
      double drive = 0.0, command = 0.0;
      for (std::size_t k = k0; k < v.size(); ++k) {
        drive = std::max(drive, std::fabs(v[k]) - std::fabs(v[k0]));
        command = std::max(command, std::fabs(vd[k]) - std::fabs(vd[k0]));
      }
      const double a = std::fabs(ad[k0]);
      const double allowed = a * a / (2.0 * jerk) + a * filter + 0.01;
      EXPECT_LE(command, allowed) << kDevice << " release at " << release << " s, variable "
                                  << variable;
      EXPECT_LE(drive, allowed + a * lag)
          << kDevice << " release at " << release << " s, variable " << variable;
      EXPECT_FALSE(any_stop(r)) << kDevice << " release at " << release;
      worst_command = std::max(worst_command, command - (allowed - 0.01));
      worst_drive = std::max(worst_drive, drive - (allowed - 0.01 + a * lag));
    }
    std::printf(
        "%s, variable admittance %s: after a release the command grows at most %.4f m/s "
        "beyond a²/(2J) + a τ_f, the drive %.4f beyond that and the loop's lag\n",
        kDevice, variable ? "on" : "off", worst_command, worst_drive);
  }
}

// pushes of 300 N for 0.5 s toward +x, let go for 0.3 s, again and again from mid-stroke into
// the wall: the handle stays within SLS's contract and never past the bound's tolerance
TEST(LettingGo, RatchetPushesTowardAWallKeepTheHandleWithinSlsAndTheBound) {
  const auto& c = iad::test::shipped_config();
  const auto& p = c.controller;
  std::vector<Vec<4>> force(at(8.0), Vec<4>::Zero());
  for (std::size_t k = 0; k < force.size(); ++k)
    force[k][0] = std::fmod(static_cast<double>(k) * kT, 0.8) < 0.5 ? 300.0 : 0.0;
  const auto r = run(p, force);
  const auto& vh = column(r, "x_structure_velocity");
  const auto& xh = column(r, "x_structure_position");
  const double contract = p.safety.speed_limit[0] +
                          3.0 * kT * (p.drive.force_constant[0] * p.drive.current_max[0] + 300.0) /
                              c.simulation->device.plant.axes[0].mass;
  const double fastest = *std::max_element(vh.begin(), vh.end());
  const double farthest = *std::max_element(xh.begin(), xh.end());
  EXPECT_LE(fastest, contract) << kDevice;
  EXPECT_LE(farthest, p.virtual_limits.upper[0] + p.safety.bound_tolerance[0]) << kDevice;
  std::printf("%s ratchet: handle at most %.4f m/s (contract %.3f), %.4f m (bound %.2f)\n", kDevice,
              fastest, contract, farthest, p.virtual_limits.upper[0]);
}
