// z, the axis that carries the weight, under loads its model does not know, in the closed loop on
// the simulated IAD and, built again in tests/mujoco, on the MuJoCo device; every assertion is on
// the plant's z (its drive side: the encoder, the motor and the brake act there) and the faults.
// Where each bound comes from:
//   - the brake opens on a load the model does not know
//     (docs/safety.md#the-brake-on-a-carried-load): 0 to 113 kg (the payload range, model
//     0 kg) present at power-up, added while braked, removed while braked: z moves at most 2 mm
//     from where its brake opened, over the second after, with no fault. 2 mm is the
//     requirement on the release (the model's error is up to 113 kg, 5.5 A on z; the hold's
//     K_p = 6000 A/m gives that current back within 1 mm, its integral the rest);
//   - a sudden load before any brake (docs/safety.md#a-sudden-load-on-z): 113 kg dropped while z
//     is lifted, attached while it is lowered (pick and place, at the lift's and the lowering's
//     fastest and 0.15 s before): z within 20 mm of the same run without the change (the
//     requirement: a payload that leaves or lands must not throw z), the drive under
//     safety.speed_limit on z (0.385 m/s, SLS: a faster z is a stop, which this is not), no
//     fault;
//   - a drive at 30 % of I_max during the lift (at its start, halfway to its fastest, at its
//     fastest) and with z at rest (x pushed 150 N, every drive weak): z moves at most 20 mm
//     before the brake holds (the same requirement as a sudden load). 30 % of 30 A is 9 A,
//     1800 N: 60 kg (10.3 A) and 113 kg (12.9 A) are not held, and 150 kg (7.4 A) only by a
//     command of 24.5 A; either is beyond 1.5 times what the payload range explains (19.8 A at
//     rest), so LoadFeedback's unheld condition (20 ms) stops z and its brake holds, the
//     plant's brake_delay (0.03 s) after the command: every weak drive is braked.
// `build/tests/sim/sim_fault_tests --gtest_filter='WeightAxis*'` and
// `build/tests/mujoco/mujoco_weight_tests` print every figure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"
#include "shipped_config.hpp"
using iad::test::kDevice;

namespace {

const iad::io::Config& config() {
  return iad::test::shipped_config();
}

using Trace = iad::test::Trace;

Trace run(const std::string& scenario, double payload, const std::vector<std::string>& faults,
          double seconds = 0.0, iad::ControllerType type = iad::ControllerType::ComputedTorque) {
  iad::sim::RunOptions o;
  o.scenario = scenario;
  o.seed = 3;
  o.payload = payload;
  o.controller = type;
  o.record_pre_roll = true;  // z's brake opens at power-up, in the tare
  if (seconds > 0.0) o.seconds = seconds;
  if (scenario == "replay")
    o.replay_force.assign(std::llround(seconds / 0.002), iad::Vec<4>::Zero());
  for (const auto& f : faults) {
    auto e = iad::sim::parse_fault(f);
    EXPECT_TRUE(e) << f << ": " << e.error().message;
    if (e) o.faults.push_back(*e);
  }
  return Trace{iad::test::run(*config().simulation, config().controller, o)};
}

// the periods where z's brake command falls: the brake opens there
std::vector<std::size_t> releases(const Trace& r) {
  const auto& b = r["z_brake_command"];
  std::vector<std::size_t> out;
  for (std::size_t k = 1; k < b.size(); ++k) {
    if (b[k - 1] == 1.0 && b[k] == 0.0) out.push_back(k);
  }
  return out;
}

// z's largest distance from where it was at period k0, over [k0, k1) [m]
double moved(const Trace& r, std::size_t k0, std::size_t k1) {
  const auto& z = r["z_drive_position"];
  double d = 0.0;
  for (std::size_t k = k0; k < std::min(k1, z.size()); ++k)
    d = std::max(d, std::fabs(z[k] - z[k0]));
  return d;
}

double fastest(const Trace& r, const std::string& column, std::size_t k0, std::size_t k1) {
  const auto& v = r[column];
  double m = 0.0;
  for (std::size_t k = k0; k < std::min(k1, v.size()); ++k)
    m = std::max(m, std::fabs(v[k]));
  return m;
}

constexpr std::size_t kSecond = 500;  // periods: 1 s at 2 ms

}  // namespace

TEST(WeightAxis, TheBrakeOpensOnAPayloadTheModelDoesNotKnowAtPowerUp) {
  for (auto type : {iad::ControllerType::ComputedTorque, iad::ControllerType::Pid}) {
    for (double kg : {0.0, 30.0, 60.0, 90.0, 113.0}) {
      SCOPED_TRACE(std::to_string(kg) + " kg " + iad::to_string(type));
      const Trace r = run("replay", kg, {}, 1.5, type);
      const auto rel = releases(r);
      ASSERT_EQ(rel.size(), 1u);
      const double d = moved(r, rel[0], rel[0] + kSecond);
      std::printf(
          "%s power-up %3.0f kg %-3s: z moved %.2f mm from its release at %.3f s; the "
          "estimate %.1f kg at the end\n",
          kDevice, kg, iad::to_string(type), 1e3 * d, r["time"][rel[0]],
          r["payload_estimate"].back());
      EXPECT_LE(d, 0.002);
      EXPECT_EQ(r.latched(), 0.0);
    }
  }
}

TEST(WeightAxis, TheBrakeOpensOnAPayloadAddedOrRemovedWhileItHeld) {
  // the enabling input let go at 1 s: z stops and is braked (SS1); the payload changes at `at`,
  // the input is held again at 2 s: the brake opens at 2.02 s, the structure still swinging on
  // its mode from the change (0.07 to 0.5 s before)
  double worst = 0.0;
  for (double at : {1.5, 1.6, 1.7, 1.8, 1.9, 1.95}) {
    for (double kg : {60.0, 113.0, -113.0}) {
      const bool drop = kg < 0.0;
      const std::string change =
          drop ? "payload-drop@" + std::to_string(at)
               : "payload-add@" + std::to_string(at) + "=" + std::to_string(kg);
      SCOPED_TRACE(change);
      const Trace r = run("replay", drop ? 113.0 : 0.0, {"enabling-release@1:1", change}, 3.5);
      const auto rel = releases(r);
      ASSERT_EQ(rel.size(), 2u);  // at power-up, and after the change
      ASSERT_GT(r["time"][rel[1]], 2.0);
      const double d = moved(r, rel[1], rel[1] + kSecond);
      worst = std::max(worst, d);
      std::printf(
          "%s %-22s while braked: z moved %.2f mm from its release; the estimate %.1f kg "
          "at the end (the plant %.0f)\n",
          kDevice, change.c_str(), 1e3 * d, r["payload_estimate"].back(), r["payload"].back());
      EXPECT_LE(d, 0.002);
      EXPECT_EQ(r.latched(), 0.0);
    }
  }
  std::printf("%s: the largest motion at a release %.2f mm\n", kDevice, 1e3 * worst);
}

TEST(WeightAxis, APayloadDroppedInALiftOrAttachedWhileLoweringStaysWithinTwentyMillimetres) {
  const auto& sp = config().controller.safety;
  for (bool drop : {true, false}) {
    const double kg = drop ? 113.0 : 0.0;
    const Trace ref = run("pick-place", kg, {});
    // the lift's (the lowering's) fastest period, and 0.15 s before it
    const auto& v = ref["z_drive_velocity"];
    std::size_t k_peak = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (drop ? v[k] > v[k_peak] : v[k] < v[k_peak]) k_peak = k;
    }
    for (double lead : {0.0, 0.15}) {
      const double at = ref["time"][k_peak] - lead;
      const std::string change =
          drop ? "payload-drop@" + std::to_string(at) : "payload-add@" + std::to_string(at);
      SCOPED_TRACE(change);
      const Trace r = run("pick-place", kg, {change});
      const std::size_t k0 = r.at(at), k1 = k0 + kSecond;
      const auto& z = r["z_drive_position"];
      const auto& zr = ref["z_drive_position"];
      double dev = 0.0;
      for (std::size_t k = k0; k < k1; ++k)
        dev = std::max(dev, std::fabs(z[k] - zr[k]));
      const double vz = fastest(r, "z_drive_velocity", k0, k1);
      std::printf(
          "%s %-24s at %.3f m/s: z within %.1f mm of the run without it, %.3f m/s at "
          "the most (the handle %.3f m/s)\n",
          kDevice, change.c_str(), ref["z_drive_velocity"][k0], 1e3 * dev, vz,
          fastest(r, "z_structure_velocity", k0, k1));
      EXPECT_LE(dev, 0.020);
      EXPECT_LT(vz, sp.speed_limit[2]);
      EXPECT_EQ(r.latched(), 0.0);
    }
  }
}

TEST(WeightAxis, AWeakDriveInALiftIsBrakedBeforeZFallsTwentyMillimetres) {
  const Trace ref = run("pick-place", 113.0, {});
  const auto& v = ref["z_drive_velocity"];
  const std::size_t k_peak =
      static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
  std::size_t k_start = k_peak;  // the lift's start: the last period before it below 5 mm/s
  while (k_start > 0 && v[k_start - 1] > 0.005)
    --k_start;
  const auto& pz = config().simulation->device.plant.axes[2];
  double worst = 0.0;
  for (std::size_t k_at : {k_start, (k_start + k_peak) / 2, k_peak}) {
    for (double kg : {0.0, 60.0, 113.0}) {
      for (const char* axes : {"/z", ""}) {
        const double at = ref["time"][k_at];
        const std::string weak = "current-limit@" + std::to_string(at) + axes + "=0.3";
        SCOPED_TRACE(weak + " " + std::to_string(kg) + " kg");
        const Trace r = run("pick-place", kg, {weak});
        const auto& z = r["z_drive_position"];
        const auto& brake = r["z_brake"];
        const std::size_t k0 = r.at(at);
        double top = z[k0], fall = 0.0;
        std::size_t k_brake = z.size();
        for (std::size_t k = k0; k < std::min(z.size(), k0 + 2 * std::size_t{500}); ++k) {
          top = std::max(top, z[k]);
          fall = std::max(fall, top - z[k]);
          if (k_brake == z.size() && brake[k] == 1.0) k_brake = k;
        }
        std::printf(
            "%s %-30s %3.0f kg: z falls %.1f mm from its highest; the brake holds %s "
            "(its delay %.3f s)\n",
            kDevice, weak.c_str(), kg, 1e3 * fall,
            k_brake < z.size()
                ? (std::to_string(r["time"][k_brake] - at).substr(0, 5) + " s after").c_str()
                : "never: the drive holds",
            pz.brake_delay);
        worst = std::max(worst, fall);
        EXPECT_LE(fall, 0.020);
        // 30 % of I_max (1800 N) holds no load of the range within 1.5 I_w: stopped, braked
        EXPECT_LT(k_brake, z.size());
        EXPECT_NE(r.latched(), 0.0);
      }
    }
  }
  std::printf("%s: the largest fall with a weak drive %.1f mm\n", kDevice, 1e3 * worst);
}

TEST(WeightAxis, AWeakDriveWithZAtRestIsBrakedBeforeZFallsTwentyMillimetres) {
  // z holding still while x is pushed 150 N (the safety experiment's weak drive), every drive at
  // 30 % from 1.5 s: the same 20 mm, measured to the end of the run (z braked)
  double worst = 0.0;
  for (double kg : {0.0, 60.0, 113.0}) {
    SCOPED_TRACE(std::to_string(kg) + " kg");
    iad::sim::RunOptions o;
    o.scenario = "replay";
    o.seed = 3;
    o.payload = kg;
    o.controller = iad::ControllerType::ComputedTorque;
    o.seconds = 4.0;
    o.replay_force.assign(2000, iad::Vec<4>::Zero());
    for (std::size_t k = 100; k < o.replay_force.size(); ++k)
      o.replay_force[k][0] = 150.0;
    o.faults.push_back(*iad::sim::parse_fault("current-limit@1.5"));
    o.engine = iad::test::engine();
    auto rec = iad::sim::run_scenario(*config().simulation, config().controller, o);
    ASSERT_TRUE(rec) << rec.error().message;
    const Trace r{*rec};
    const std::size_t k0 = r.at(1.5);
    const double d = moved(r, k0, r.rec.rows());
    worst = std::max(worst, d);
    std::printf("%s current-limit@1.5 at rest %3.0f kg: z moved %.1f mm\n", kDevice, kg, 1e3 * d);
    EXPECT_LE(d, 0.020);
    EXPECT_EQ(r["z_brake"].back(), 1.0);
    EXPECT_NE(r.latched(), 0.0);
  }
  std::printf("%s: the largest motion with a weak drive at rest %.1f mm\n", kDevice, 1e3 * worst);
}
