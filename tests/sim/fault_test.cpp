// The fault campaign (docs/safety.md#how-it-is-tested): every fault kind x
// every phase of motion (at rest, accelerating, at the speed limit, within the braking distance of
// a bound) x payload 0 and 113 kg x PID and computed torque, on the simulated device with the
// shipped config, asserting on the PLANT's state (speed on the drive side, bounds on the handle
// side), never on v_d or a mode flag:
//   - the speed never exceeds safety.speed_limit (plus what the drive and the push can add in
//     the detection time);
//   - no bound is passed by more than its tolerance;
//   - every stop ends at rest within the stopping distance the config implies (computed and
//     printed beside the measured one);
//   - the command never steps by more than the jerk budget allows, except for STO;
//   - no command is non-finite;
//   - no axis ends unpowered and free while the push continues (the config says SS2 for x);
//   - where frames are invalid, the command ramps to the safe state within its bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "iad/core/jerk_limiter.hpp"
#include "iad/core/safe_stop.hpp"
#include "iad/io/config.hpp"
#include "iad/sim/scenario.hpp"
#include "shipped_config.hpp"

namespace {

using iad::sim::FaultEvent;
using iad::sim::FaultKind;

constexpr double kT = 0.002;
constexpr const char* kAxes[] = {"x", "y", "z", "theta"};

const iad::io::Config& config() {
  return iad::test::shipped_config();
}

/// A phase of motion: the operator's push on x, and when the fault comes.
struct Phase {
  const char* name;
  double force;     ///< the push on x [N], from `from` to the end of the run
  double from;      ///< [s]
  double fault_at;  ///< [s]; < 0: the first time the handle passes x = 3.1 m (pre-run)
};

constexpr Phase kPhases[] = {
    {"rest", 0.0, 0.0, 1.5},
    {"accelerating", 120.0, 1.0, 1.1},
    {"speed-limit", -150.0, 0.2, 2.0},
    {"near-bound", 150.0, 0.2, -1.0},
};

std::vector<iad::Vec<4>> push(const Phase& ph, double seconds) {
  const auto n = static_cast<std::size_t>(std::llround(seconds / kT));
  std::vector<iad::Vec<4>> f(n, iad::Vec<4>::Zero());
  for (std::size_t k = 0; k < n; ++k) {
    if (static_cast<double>(k) * kT >= ph.from) f[k][0] = ph.force;
  }
  return f;
}

/// The shipped controller, told the payload the device carries (a payload it does not know is
/// a fault of its own: payload-drop, payload-add).
iad::ControllerParams<4> controller(double payload, iad::ControllerType type) {
  iad::ControllerParams<4> p = config().controller;
  p.type = type;
  p.model.payload = payload;
  return p;
}

iad::sim::Recording run(const Phase& ph, double payload, iad::ControllerType type,
                        std::vector<FaultEvent> faults, double seconds) {
  iad::sim::RunOptions o;
  o.scenario = "replay";
  o.controller = type;
  o.payload = payload;
  o.seed = 7;
  o.replay_force = push(ph, seconds);
  o.faults = std::move(faults);
  return iad::test::run(*config().simulation, controller(payload, type), o);
}

const std::vector<double>& col(const iad::sim::Recording& r, const std::string& name) {
  const auto* c = r.column(name);
  static const std::vector<double> empty;
  EXPECT_NE(c, nullptr) << name;
  return c ? *c : empty;
}

/// When the fault comes in this phase.
double fault_time(const Phase& ph, double payload, iad::ControllerType type) {
  if (ph.fault_at >= 0.0) return ph.fault_at;
  const auto r = run(ph, payload, type, {}, 4.0);
  const auto& x = col(r, "x_structure_position");
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] >= 3.1) return static_cast<double>(k) * kT;
  }
  ADD_FAILURE() << "the handle never reached 3.1 m";
  return 2.0;
}

/// Frames the controller cannot trust while the fault acts (time-jump, time-reverse: one).
bool invalidates_frames(FaultKind k) {
  return k == FaultKind::Dropout || k == FaultKind::TimeJump || k == FaultKind::TimeReverse;
}

FaultEvent event(FaultKind kind, double at) {
  FaultEvent e;
  e.kind = kind;
  e.start = at;
  e.duration = iad::sim::fault_kind_info(kind).default_duration;
  if (kind == FaultKind::Dropout) e.duration = 0.3;  // longer than the ramp to the safe state
  return e;
}

struct Summary {
  double worst_speed_margin{1e9};    // the asserted speed bound - max speed [m/s]
  double worst_sls_overshoot{-1e9};  // max speed - safety.speed_limit, but z falling [m/s]
  double worst_step_ratio{0.0};      // max |Δu| / its bound
  int stops{0};
};

Summary& summary() {
  static Summary s;
  return s;
}

class Campaign : public ::testing::TestWithParam<FaultKind> {};

}  // namespace

TEST_P(Campaign, EveryPhasePayloadAndControllerKeepsTheDeviceSafe) {
  const FaultKind kind = GetParam();
  const auto& plant = config().simulation->device.plant;
  const auto& sp = config().controller.safety;
  std::printf("%-15s %-13s %5s %4s | %9s %9s | %8s %8s | %6s\n", "fault", "phase", "kg", "ctl",
              "v_det", "v_max", "S_limit", "S_meas", "du/lim");
  for (const Phase& ph : kPhases) {
    for (double payload : {0.0, 113.0}) {
      for (auto type : {iad::ControllerType::Pid, iad::ControllerType::ComputedTorque}) {
        const std::string what = std::string(iad::sim::to_string(kind)) + " " + ph.name + " " +
                                 std::to_string(static_cast<int>(payload)) + " kg " +
                                 iad::to_string(type);
        SCOPED_TRACE(what);
        const auto cp = controller(payload, type);
        const double at = fault_time(ph, payload, type);
        const double seconds = at + 5.0;
        const FaultEvent e = event(kind, at);
        const auto r = run(ph, payload, type, {e}, seconds);
        const auto& time = col(r, "time");
        const auto& mode = col(r, "safety_mode");
        const std::size_t n = time.size();
        ASSERT_GT(n, 100u);
        const auto k_fault = static_cast<std::size_t>(std::llround(at / kT));
        // measured again from here: after invalid frames, or the encoder's re-acquisition
        const auto& sp0 = config().controller.safety;
        const double blind =
            kind == FaultKind::Dropout ? e.duration
            : kind == FaultKind::EncoderGlitch
                ? (sp0.missed_periods_max + 1 + iad::InputCheck<4>::kResyncFrames) * kT
                : 0.0;
        const double invalid_until = invalidates_frames(kind) ? at + std::max(e.duration, kT) : at;
        const double measured_from = std::max(invalid_until, at + blind);

        // the first period of a stop of any axis (of hands-off, for a release) after the fault
        std::size_t k_stop = n;
        for (std::size_t k = k_fault; k < n && k_stop == n; ++k) {
          bool stopping = kind == FaultKind::Release &&
                          mode[k] == static_cast<double>(iad::SafetyMode::HandsOff);
          for (const char* a : kAxes)
            stopping = stopping || col(r, std::string(a) + "_stop")[k] != 0.0;
          if (stopping && time[k] >= measured_from - 1e-9) k_stop = k;
        }

        for (int i = 0; i < 4; ++i) {
          const std::string a = kAxes[i];
          SCOPED_TRACE(a);
          const auto& v = col(r, a + "_drive_velocity");
          const auto& xd = col(r, a + "_drive_position");
          const auto& xs = col(r, a + "_structure_position");
          const auto& u = col(r, a + "_command");
          const auto& fop = col(r, a + "_operator_force");
          const auto& brake = col(r, a + "_brake");
          const auto& vd = col(r, a + "_velocity_desired");
          const auto& ad = col(r, a + "_acceleration_desired");
          const auto& stop = col(r, a + "_stop");
          const auto& ap = plant.axes[static_cast<std::size_t>(i)];
          // x: SS2 for every fault but the emergency stop (SS1: STO once at rest, after which a
          // push moves the unpowered axis, as configured): its checks end there
          const bool sto_by_config =
              kind == FaultKind::Estop &&
              sp.function(iad::Fault::EmergencyStop)[static_cast<std::size_t>(i)] !=
                  iad::StopFunction::SS2;
          std::size_t k_end = n;  // the stop's end: STO by the config, or the run's
          for (std::size_t k = k_stop; sto_by_config && k < n && k_end == n; ++k) {
            if (stop[k] == static_cast<double>(iad::AxisStop::TorqueOff)) k_end = k;
          }
          const double m_axis = ap.mass;
          const double m_full = ap.mass + ap.payload_inertia * 113.0;
          const double kf = cp.drive.force_constant[i];
          // (with the load feedback's gain beyond its band: docs/safety.md#a-sudden-load-on-z)
          const double gain =
              (type == iad::ControllerType::Pid ? cp.pid.kp[i]
                                                : cp.computed_torque.feedback_gain[i]) +
              cp.load_feedback.gain[i];
          // speed: what the drive and the push add in the detection time (three periods)
          const double f_push = std::fabs(ph.force) * (i == 0 ? 1.0 : 0.0);
          const double a_dev = (kf * cp.drive.current_max[i] + f_push) / m_axis;
          double v_limit = sp.speed_limit[i] + a_dev * 3 * kT;
          const bool weight_unmodelled = kind == FaultKind::PayloadAdd ||
                                         kind == FaultKind::PayloadDrop ||
                                         kind == FaultKind::CurrentLimit;
          if (i == 2 && weight_unmodelled) {
            // z falls (or rises) by its unmodelled weight until its brake holds
            v_limit = sp.speed_limit[i] +
                      ap.gravity * (1.0 + 113.0 / ap.mass) * (plant.axes[2].brake_delay + 4 * kT);
          }
          // a step of the command: the power ramp, the feed-forward of the jerk cap, and the
          // feedback on one encoder quantum each way plus the device's acceleration change
          const double q = config()
                               .simulation->device.sensors.axes[static_cast<std::size_t>(i)]
                               .encoder_resolution;
          const double jerk = std::max(cp.jerk.jerk_limit[i], sp.stop_jerk[i]);
          const double du_limit =
              cp.drive.current_max[i] * kT / sp.invalid_frame_ramp_time +
              (cp.model.mass[i] + cp.model.payload_inertia[i] * 113.0) * jerk * kT / kf +
              gain * (2.0 * q / kT + 2.0 * a_dev * kT) + 0.05;
          // a fault that blinds the controller (frames, an encoder) or weakens the drive lets
          // the device coast on toward a bound: the speed at the fault times the blind time,
          // or the extra way a drive at 30 % needs; every other fault: the tolerance alone
          const double v_fault = std::fabs(v[k_fault]);
          // (the handle side also swings on the flexible mode, by about v / ω)
          const double a_push = std::max(0.0, (f_push - ap.coulomb) / m_axis);
          double coast = blind > 0.0 ? v_fault * blind + 0.5 * a_push * blind * blind +
                                           v_fault / (2.0 * M_PI * ap.mode_frequency_hz)
                                     : 0.0;
          if (kind == FaultKind::CurrentLimit) {
            const double weak = (0.3 * kf * cp.drive.current_max[i] + cp.model.coulomb[i]) / m_full;
            coast = iad::stopping_distance(v_fault, weak, sp.stop_jerk[i]) -
                    iad::stopping_distance(v_fault, cp.stop_deceleration(i), sp.stop_jerk[i]) +
                    v_fault / (2.0 * M_PI * ap.mode_frequency_hz);
          }
          double v_max = 0.0, du_max = 0.0;
          for (std::size_t k = 0; k < n; ++k) {
            ASSERT_TRUE(std::isfinite(u[k])) << "t=" << time[k];
            v_max = std::max(v_max, std::fabs(v[k]));
            ASSERT_LE(std::fabs(v[k]), v_limit) << "t=" << time[k];
            if (cp.virtual_limits.enabled && k < k_end) {
              ASSERT_GE(xs[k], cp.virtual_limits.lower[i] - sp.bound_tolerance[i] - coast)
                  << time[k];
              ASSERT_LE(xs[k], cp.virtual_limits.upper[i] + sp.bound_tolerance[i] + coast)
                  << time[k];
            }
            if (k > 0 && u[k] != 0.0) {  // a step to exactly zero is STO
              du_max = std::max(du_max, std::fabs(u[k] - u[k - 1]));
              ASSERT_LE(std::fabs(u[k] - u[k - 1]), du_limit) << "t=" << time[k];
            }
            // frames that cannot be trusted: toward the safe state, within the ramp's step
            const bool invalid = time[k] >= at - 1e-9 && time[k] < invalid_until - 1e-9;
            if (invalid && k > 0 && i != 2) {
              const double step = cp.drive.current_max[i] * kT / sp.invalid_frame_ramp_time;
              ASSERT_LE(std::fabs(u[k]), std::fabs(u[k - 1]) + 1e-12) << time[k];
              ASSERT_LE(std::fabs(u[k] - u[k - 1]), step + 1e-9) << time[k];
              if (time[k] >= at + sp.invalid_frame_ramp_time + kT) {
                ASSERT_EQ(u[k], 0.0) << "safe state within the ramp time, t=" << time[k];
              }
            }
          }
          summary().worst_speed_margin = std::min(summary().worst_speed_margin, v_limit - v_max);
          if (!(i == 2 && weight_unmodelled)) {
            summary().worst_sls_overshoot =
                std::max(summary().worst_sls_overshoot, v_max - sp.speed_limit[i]);
          }
          summary().worst_step_ratio = std::max(summary().worst_step_ratio, du_max / du_limit);

          // the stop ends at rest, within the distance the config implies
          if (k_stop < n) {
            // from the faster of the device and its command (the command leads a device that
            // accelerates), at the planned deceleration less the push (or what a weak drive
            // gives), after the reaction time and the velocity loop's lag
            const double v_det = std::max(std::fabs(v[k_stop]), std::fabs(vd[k_stop]));
            // still speeding up: the jerk takes the acceleration a0 to zero first (t1 = a0/J,
            // the speed grows by a0²/2J, the way is v t1 + a0 t1²/2 - J t1³/6)
            const double j_stop = sp.stop_jerk[i];
            const double a0 = std::max(0.0, ad[k_stop] * (vd[k_stop] >= 0.0 ? 1.0 : -1.0));
            const double t1 = a0 / j_stop;
            const double v1 = v_det + a0 * t1 / 2.0;
            const double d1 = v_det * t1 + a0 * t1 * t1 / 2.0 - j_stop * t1 * t1 * t1 / 6.0;
            double a_stop = cp.stop_deceleration(i);
            if (kind == FaultKind::CurrentLimit) {
              a_stop = std::min(
                  a_stop, (0.3 * kf * cp.drive.current_max[i] + cp.model.coulomb[i]) / m_full);
            }
            a_stop = std::max(0.25 * a_stop, a_stop - f_push / m_full);
            const double reaction = 3 * kT + cp.loop_lag(i);
            const double s_limit =
                v1 * reaction + d1 + iad::stopping_distance(v1, a_stop, j_stop) + 0.01;
            double s_meas = 0.0;
            for (std::size_t k = k_stop; k < k_end; ++k)
              s_meas = std::max(s_meas, std::fabs(xd[k] - xd[k_stop]));
            const bool z_sinks =
                i == 2 && (kind == FaultKind::PayloadAdd || kind == FaultKind::PayloadDrop ||
                           kind == FaultKind::CurrentLimit);
            if (z_sinks) {
              // z cannot hold an unmodelled weight: the standstill window, then the brake's
              // delay and two periods at the speed it had before its brake acted
              double vz = 0.0;
              for (std::size_t k = k_fault; k < n; ++k) {
                vz = std::max(vz, std::fabs(v[k]));
                if (brake[k] == 1.0) break;  // the speed it had when the brake took hold
              }
              // (the window passed within a period, the brake acting from the first period that
              // starts brake_delay after its command: four periods)
              // and the brake's slide while its force, less the weight, stops the drive side
              const auto& pz = plant.axes[2];
              const double a_brake = (pz.brake_force - pz.gravity * (pz.mass + payload)) /
                                     (pz.drive_fraction * pz.mass);
              const double limit = sp.standstill_window[2] + vz * (pz.brake_delay + 4 * kT) +
                                   vz * vz / (2 * a_brake) + 0.005;
              double moved = 0.0;
              for (std::size_t k = k_fault; k < n; ++k)
                moved = std::max(moved, std::fabs(xd[k] - xd[k_fault]));
              EXPECT_LE(moved, limit) << "z moved by itself";
            } else {
              EXPECT_LE(s_meas, s_limit) << "v at the stop " << v_det;
            }
            EXPECT_LT(std::fabs(v[k_end - 1]), 0.01) << "at rest at the end";
            if (i == 0) {
              std::printf("%-15s %-13s %5.0f %4s | %9.3f %9.3f | %8.4f %8.4f | %6.2f\n",
                          iad::sim::to_string(kind).data(), ph.name, payload, iad::to_string(type),
                          v_det, v_max, s_limit, s_meas, du_max / du_limit);
              ++summary().stops;
            }
          } else if (i == 2 && (kind == FaultKind::PayloadAdd || kind == FaultKind::PayloadDrop)) {
            // no stop: the payload estimate took the change; z moved by no more than the widest
            // standstill window it allows (the 30 mm asked for 113 kg are within it)
            double moved = 0.0;
            for (std::size_t k = k_fault; k < n; ++k)
              moved = std::max(moved, std::fabs(xd[k] - xd[k_fault]));
            ASSERT_TRUE(cp.payload_estimation.enabled) << "an unmodelled payload and no stop";
            EXPECT_LE(moved, cp.payload_estimation.standstill_window_max) << "z moved by itself";
          }
          // the push goes on: the axis resists it with power, or is braked, unless the config
          // ends its stop in STO
          if (std::fabs(fop[n - 1]) > 5.0 && !sto_by_config) {
            EXPECT_TRUE(stop[n - 1] != static_cast<double>(iad::AxisStop::TorqueOff) ||
                        brake[n - 1] == 1.0)
                << "unpowered and free under a push";
          }
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryKind, Campaign,
                         ::testing::Values(FaultKind::Dropout, FaultKind::Nan, FaultKind::Spike,
                                           FaultKind::StuckForce, FaultKind::EncoderGlitch,
                                           FaultKind::CurrentLimit, FaultKind::PayloadDrop,
                                           FaultKind::PayloadAdd, FaultKind::Overrun,
                                           FaultKind::Release, FaultKind::TimeJump,
                                           FaultKind::TimeReverse, FaultKind::Estop,
                                           FaultKind::EnablingRelease),
                         [](const auto& param_info) {
                           std::string s(iad::sim::to_string(param_info.param));
                           for (auto& ch : s) {
                             if (ch == '-') ch = '_';
                           }
                           return s;
                         });

namespace {
// the figures of every case, printed once the campaign has run
class SummaryPrinter : public ::testing::Environment {
 public:
  void TearDown() override {
    std::printf(
        "campaign: %d stops checked; the fastest axis %+.4f m/s from safety.speed_limit "
        "(z falling by an unmodelled weight aside), %.4f m/s within the asserted bound; "
        "the largest command step %.2f of its bound\n",
        summary().stops, summary().worst_sls_overshoot, summary().worst_speed_margin,
        summary().worst_step_ratio);
  }
};
const auto* const kSummary = ::testing::AddGlobalTestEnvironment(new SummaryPrinter);
}  // namespace
