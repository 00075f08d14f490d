// Closed-loop runs: the controller drives the simulated IAD through read, step, write, advance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "iad/core/filters.hpp"
#include "iad/sim/scenario.hpp"
#include "no_alloc.hpp"

namespace iad::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Recording run(const std::string& scenario, ControllerType type, double seconds = 0.0,
              std::uint64_t seed = 3, const SimParams& sim = SimParams{}) {
  RunOptions o;
  o.scenario = scenario;
  o.controller = type;
  o.seed = seed;
  if (seconds > 0.0) o.seconds = seconds;
  auto r = run_scenario(sim, matched_controller_params(sim.device, type), o);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().message);
  return r ? *r : Recording{};
}

const std::vector<double>& col(const Recording& r, const std::string& name) {
  const std::vector<double>* c = r.column(name);
  EXPECT_NE(c, nullptr) << name;
  static const std::vector<double> empty;
  return c ? *c : empty;
}

std::vector<double> filter(const Biquad& b, const std::vector<double>& x, bool reverse) {
  std::vector<double> y(x.size());
  double s1 = 0.0, s2 = 0.0;
  const std::size_t n = x.size();
  // start at rest at the first sample's steady state (unit DC gain for a low-pass)
  const double x0 = x[reverse ? n - 1 : 0];
  const double dc = (b.b0 + b.b1 + b.b2) / (1.0 + b.a1 + b.a2);
  s1 = dc * x0 - b.b0 * x0;
  s2 = b.b2 * x0 - b.a2 * dc * x0;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t k = reverse ? n - 1 - j : j;
    const double yk = b.b0 * x[k] + s1;
    s1 = b.b1 * x[k] - b.a1 * yk + s2;
    s2 = b.b2 * x[k] - b.a2 * yk;
    y[k] = yk;
  }
  return y;
}

// zero-phase low-pass (forward and backward)
std::vector<double> filtfilt(const std::vector<double>& x, double cutoff_hz, double period) {
  const Biquad b = butterworth_lowpass(cutoff_hz, period);
  return filter(b, filter(b, x, false), true);
}

double rms_from(const std::vector<double>& x, std::size_t start) {
  double s = 0.0;
  for (std::size_t k = start; k < x.size(); ++k)
    s += x[k] * x[k];
  return std::sqrt(s / static_cast<double>(x.size() - start));
}

// docs/reproduce.md#figs-7-and-8-error-and-command-noise: metrics after a 2 s transient
struct Metrics {
  double error_rms;
  double command_noise;
  double velocity_amplitude;
};

Metrics metrics(const Recording& r, const std::string& axis) {
  const auto& vd = col(r, axis + "_velocity_desired");
  const auto& v = col(r, axis + "_velocity");
  const auto& u = col(r, axis + "_command");
  std::vector<double> e(vd.size());
  for (std::size_t k = 0; k < e.size(); ++k)
    e[k] = vd[k] - v[k];
  const std::size_t start = static_cast<std::size_t>(2.0 / r.period);
  Metrics m{};
  m.error_rms = rms_from(filtfilt(e, 5.0, r.period), start);
  const Biquad hp = butterworth_highpass(20.0, r.period);
  std::vector<double> du(u.size());
  for (std::size_t k = 0; k < u.size(); ++k)
    du[k] = u[k] - u[0];
  m.command_noise = rms_from(filter(hp, du, false), start);
  for (std::size_t k = start; k < vd.size(); ++k) {
    m.velocity_amplitude = std::max(m.velocity_amplitude, std::fabs(vd[k]));
  }
  return m;
}

// -------------------------------------------------------------------------------------------
TEST(RunScenario, RegistryNamesEveryScenario) {
  std::vector<std::string> names;
  for (const ScenarioInfo& s : list_scenarios()) {
    names.emplace_back(s.name);
    EXPECT_FALSE(s.description.empty());
  }
  for (const char* n :
       {"sine", "back-and-forth-x", "back-and-forth-y", "maze", "circles", "rotating-force",
        "replay", "identify-x", "identify-y", "identify-z", "identify-theta"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST(RunScenario, RecordingHasTheLogColumnsOfEveryAxis) {
  const Recording r = run("sine", ControllerType::ComputedTorque, 1.0);
  EXPECT_EQ(r.rows(), 500u);
  EXPECT_EQ(r.names.front(), "time");
  for (const char* axis : {"x", "y", "z", "theta"}) {
    for (const char* c :
         {"force", "position", "velocity", "velocity_desired", "acceleration_desired", "command",
          "drive_position", "structure_position", "current", "operator_force"}) {
      const std::string name = std::string(axis) + "_" + c;
      ASSERT_NE(r.column(name), nullptr) << name;
      EXPECT_EQ(r.column(name)->size(), r.rows()) << name;
    }
  }
  const auto& t = col(r, "time");
  EXPECT_EQ(t[0], 0.0);
  EXPECT_NEAR(t[499], 499 * 0.002, 1e-12);
  // the recorded operator force is the scenario's 70 N sine on x
  const auto& f = col(r, "x_operator_force");
  EXPECT_NEAR(f[125], 70.0 * std::sin(2.0 * kPi * 0.4 * t[125]), 1e-9);
}

TEST(RunScenario, SameSeedGivesIdenticalRecordingAndAnotherSeedDoesNot) {
  const Recording a = run("back-and-forth-y", ControllerType::Pid, 2.0, 11);
  const Recording b = run("back-and-forth-y", ControllerType::Pid, 2.0, 11);
  const Recording c = run("back-and-forth-y", ControllerType::Pid, 2.0, 12);
  ASSERT_EQ(a.names, b.names);
  for (std::size_t i = 0; i < a.columns.size(); ++i) {
    EXPECT_EQ(a.columns[i], b.columns[i]) << a.names[i];  // bit for bit
  }
  EXPECT_NE(a.columns[1], c.columns[1]);  // x_force: other noise
}

TEST(RunScenario, ReportsUnknownScenarioAndMissingReplay) {
  SimParams sim;
  RunOptions o;
  o.scenario = "nope";
  auto r = run_scenario(sim, matched_controller_params(sim.device, ControllerType::Pid), o);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("maze"), std::string::npos);  // lists the known names
  o.scenario = "replay";
  EXPECT_FALSE(
      run_scenario(sim, matched_controller_params(sim.device, ControllerType::Pid), o).has_value());
  o.scenario = "sine";
  o.payload = 500.0;
  auto p = run_scenario(sim, matched_controller_params(sim.device, ControllerType::Pid), o);
  ASSERT_FALSE(p.has_value());
  EXPECT_NE(p.error().message.find("device.plant.payload"), std::string::npos) << p.error().message;
}

TEST(RunScenario, ReplayAppliesTheGivenForcesAndCallsProgress) {
  SimParams sim;
  RunOptions o;
  o.scenario = "replay";
  for (int k = 0; k < 750; ++k)
    o.replay_force.emplace_back(0.1 * k, -0.05 * k, 0.0, 0.01 * k);
  std::vector<double> progress;
  o.progress = [&](double f) { progress.push_back(f); };
  auto r = run_scenario(sim, matched_controller_params(sim.device, ControllerType::Pid), o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->rows(), 750u);
  const auto& fx = col(*r, "x_operator_force");
  const auto& fy = col(*r, "y_operator_force");
  for (std::size_t k = 0; k < 750; ++k) {
    EXPECT_EQ(fx[k], o.replay_force[k][0]);
    EXPECT_EQ(fy[k], o.replay_force[k][1]);
  }
  ASSERT_GE(progress.size(), 50u);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_EQ(progress.back(), 1.0);
}

TEST(RunScenario, EveryScenarioRunsFiniteOnBothControllers) {
  for (const ScenarioInfo& s : list_scenarios()) {
    if (s.name == "replay") continue;
    for (ControllerType type :
         {ControllerType::OpenLoop, ControllerType::Pid, ControllerType::ComputedTorque}) {
      const Recording r = run(std::string(s.name), type, 1.0);
      ASSERT_EQ(r.rows(), 500u) << s.name;
      for (std::size_t i = 0; i < r.columns.size(); ++i) {
        for (double v : r.columns[i])
          ASSERT_TRUE(std::isfinite(v)) << s.name << " " << r.names[i];
      }
    }
  }
}

// -------------------------------------------------------------------------------------------
// P velocity loop on the plant M v̇ + f_v v = K_f K (v_d − v) + F, which the operator's push F
// drives too; the admittance m v̇_d + c v_d = F makes v_d of it. The error of a sinusoidal v_d
// of amplitude V at ω is V |jω(M − m) + f_v − c| / |jωM + f_v + K_f K| (Coulomb friction adds
// to it): the push does part of the work the loop would leave as error
double p_loop_error_rms(double mass, double fv, double kf, double gain, double admittance_mass,
                        double admittance_damping, double amplitude, double freq_hz) {
  const double w = 2.0 * kPi * freq_hz;
  const std::complex<double> plant(fv, w * mass);
  const std::complex<double> push(admittance_damping, w * admittance_mass);
  return amplitude * std::abs(plant - push) / std::abs(plant + kf * gain) / std::sqrt(2.0);
}

struct AxisCase {
  const char* scenario;
  const char* axis;
  int index;
};

class TrackingTest : public ::testing::TestWithParam<AxisCase> {};

TEST_P(TrackingTest, PidAndComputedTorqueFollowTheAdmittanceReference) {
  const AxisCase c = GetParam();
  const SimParams sim;
  const AxisPlantParams& a = sim.device.plant.axes[static_cast<std::size_t>(c.index)];
  const ControllerParams<4> cp = matched_controller_params(sim.device, ControllerType::Pid);
  const Metrics pid = metrics(run(c.scenario, ControllerType::Pid), c.axis);
  const Metrics ct = metrics(run(c.scenario, ControllerType::ComputedTorque), c.axis);
  // the admittance turns 40 N at 0.25 Hz into about ±0.5 m/s
  // (docs/reproduce.md#figs-7-and-8-error-and-command-noise)
  EXPECT_NEAR(pid.velocity_amplitude, 0.5, 0.1);
  const double m = cp.admittance.mass[c.index], d = cp.admittance.damping[c.index];
  const double predicted = p_loop_error_rms(a.mass, a.viscous, a.force_constant, cp.pid.kp[c.index],
                                            m, d, pid.velocity_amplitude, 0.25);
  // Coulomb friction only adds error: at least the linear prediction, at most 1.5 times it
  EXPECT_GT(pid.error_rms, 0.9 * predicted) << c.axis;
  EXPECT_LT(pid.error_rms, 1.5 * predicted) << c.axis;
  // the model part removes most of it; what is left comes from β = 0.9 and the model low-pass
  const double ct_bound = p_loop_error_rms(a.mass, a.viscous, a.force_constant,
                                           cp.computed_torque.feedback_gain[c.index], m, d,
                                           ct.velocity_amplitude, 0.25);
  EXPECT_LT(ct.error_rms, 0.25 * pid.error_rms) << c.axis;
  EXPECT_LT(ct.error_rms, 0.25 * ct_bound) << c.axis;
  RecordProperty("pid_error_rms", std::to_string(pid.error_rms));
  RecordProperty("ct_error_rms", std::to_string(ct.error_rms));
}

TEST_P(TrackingTest, ComputedTorqueCommandNoiseIsLowerByOneMinusKfbOverKp) {
  const AxisCase c = GetParam();
  const SimParams sim;
  const ControllerParams<4> cp = matched_controller_params(sim.device, ControllerType::Pid);
  double pid_noise = 0.0, ct_noise = 0.0;
  for (std::uint64_t seed : {1, 2, 3}) {
    pid_noise += metrics(run(c.scenario, ControllerType::Pid, 0.0, seed), c.axis).command_noise;
    ct_noise +=
        metrics(run(c.scenario, ControllerType::ComputedTorque, 0.0, seed), c.axis).command_noise;
  }
  const double expected = cp.computed_torque.feedback_gain[c.index] / cp.pid.kp[c.index];
  EXPECT_GT(pid_noise, 0.0);
  EXPECT_NEAR(ct_noise / pid_noise, expected, 0.05) << c.axis;
  RecordProperty("noise_ratio", std::to_string(ct_noise / pid_noise));
}

std::string case_name(const ::testing::TestParamInfo<AxisCase>& p) {
  return p.param.axis;
}

INSTANTIATE_TEST_SUITE_P(Axes, TrackingTest,
                         ::testing::Values(AxisCase{"back-and-forth-x", "x", 0},
                                           AxisCase{"back-and-forth-y", "y", 1}),
                         case_name);

// -------------------------------------------------------------------------------------------
// short axis / long axis of the x-y path: sqrt(λ_min / λ_max) of the position covariance
double axis_ratio(const Recording& r, double from, double to) {
  const auto& x = col(r, "x_structure_position");
  const auto& y = col(r, "y_structure_position");
  const auto a = static_cast<std::size_t>(from / r.period),
             b = static_cast<std::size_t>(to / r.period);
  double mx = 0, my = 0;
  for (std::size_t k = a; k < b; ++k) {
    mx += x[k];
    my += y[k];
  }
  const double n = static_cast<double>(b - a);
  mx /= n;
  my /= n;
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t k = a; k < b; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  return std::sqrt((0.5 * tr - disc) / (0.5 * tr + disc));
}

TEST(RunScenario, RotatingForceTracesRounderCirclesWithComputedTorque) {
  // docs/reproduce.md#fig-12-circles: PID distorts the path (x and y lag differently); CT keeps it
  // round
  const double pid = axis_ratio(run("rotating-force", ControllerType::Pid), 6.0, 12.0);
  const double ct = axis_ratio(run("rotating-force", ControllerType::ComputedTorque), 6.0, 12.0);
  EXPECT_GT(ct, 0.9);
  EXPECT_LT(pid, ct - 0.05);
  RecordProperty("pid_ratio", std::to_string(pid));
  RecordProperty("ct_ratio", std::to_string(ct));
}

TEST(RunScenario, IdentificationExcitationTracksTheMultisineWithinItsBounds) {
  const Recording r = run("identify-x", ControllerType::Pid);
  EXPECT_EQ(r.controller, "excitation");
  EXPECT_NEAR(static_cast<double>(r.rows()) * r.period, 40.0, 1e-9);
  const auto& u = col(r, "x_command");
  const auto& vr = col(r, "x_velocity_desired");
  const auto& v = col(r, "x_drive_velocity");
  const auto& ar = col(r, "x_acceleration_desired");
  const auto& x = col(r, "x_position");
  double umax = 0, vmax = 0, amax = 0, xmax = 0;
  int sign_changes = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    umax = std::max(umax, std::fabs(u[k]));
    vmax = std::max(vmax, std::fabs(vr[k]));
    amax = std::max(amax, std::fabs(ar[k]));
    xmax = std::max(xmax, std::fabs(x[k] - x[0]));  // the stroke from the start
    if (k > 0 && v[k] * v[k - 1] < 0.0) ++sign_changes;
  }
  // docs/identification.md#excitation: peak command ≈ 17.5 A on x, |ẋ_r| <= 0.6 m/s, |ẍ_r| <= 1.5
  // m/s², the scale set by the binding bound, >= 20 velocity sign changes
  EXPECT_GT(umax, 12.0);
  EXPECT_LT(umax, 25.0);
  EXPECT_LE(vmax, 0.6 + 1e-9);
  EXPECT_LE(amax, 1.5 + 1e-9);
  EXPECT_GT(std::max(vmax / 0.6, amax / 1.5), 0.99);
  EXPECT_LT(xmax, 1.0);
  EXPECT_GE(sign_changes, 20);
  // the other axes are held where they start
  for (const char* held : {"y", "z", "theta"}) {
    const auto& p = col(r, std::string(held) + "_drive_position");
    for (double pk : p) {
      ASSERT_LT(std::fabs(pk - p[0]), 2e-3) << held;
    }
  }
}

TEST(RunScenario, IdentificationLoopTracksTheReferenceOnEveryAxis) {
  for (std::string axis : {"x", "y", "z", "theta"}) {
    const Recording r = run("identify-" + axis, ControllerType::Pid);
    const auto& xr = col(r, axis + "_position_reference");
    const auto& x = col(r, axis + "_position");
    double err2 = 0.0, stroke = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      err2 += (xr[k] - x[k]) * (xr[k] - x[k]);
      stroke = std::max(stroke, std::fabs(xr[k] - xr[0]));
    }
    const double rms = std::sqrt(err2 / static_cast<double>(x.size()));
    EXPECT_GT(stroke, 0.1) << axis;
    EXPECT_LT(rms, 0.1 * stroke) << axis;
  }
}

TEST(RunScenario, HumanDrawsTheMazeAndStopsAtItsEnd) {
  for (int subject : {0, 1, 2}) {
    SimParams sim;
    RunOptions o;
    o.scenario = "maze";
    o.subject = subject;
    auto r =
        run_scenario(sim, matched_controller_params(sim.device, ControllerType::ComputedTorque), o);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    // the maze is drawn from where the device starts
    const double x0 = sim.device.plant.axes[0].initial_position;
    const double y0 = sim.device.plant.axes[1].initial_position;
    const auto& x = col(*r, "x_structure_position");
    const auto& y = col(*r, "y_structure_position");
    const Point2 end = maze_centreline().back();
    EXPECT_NEAR(x.back() - x0, end[0], 0.005) << "subject " << subject;
    EXPECT_NEAR(y.back() - y0, end[1], 0.005) << "subject " << subject;
    // the pen stays near the drawing (a corridor is 0.9 cm; overshoots are centimetres at most)
    for (std::size_t k = 0; k < x.size(); ++k) {
      ASSERT_GT(x[k] - x0, -0.03);
      ASSERT_LT(x[k] - x0, 0.10);
      ASSERT_GT(y[k] - y0, -0.03);
      ASSERT_LT(y[k] - y0, 0.09);
    }
  }
}

// Paper Fig. 10: every one of its six people, with either controller, left the maze's corridor
// for less than 12 cm of pen path (its axis ends there; the computed-torque mean is a few cm).
// The simulated subjects on the device that renders the admittance (computed torque) must do
// as well, each of them, with the paper's measure (the length of the path outside the
// corridor). The fully delayed hand model before the arm left it at every corner.
TEST(RunScenario, MazeOvershootWithComputedTorqueIsWithinThePapersFig10) {
  const SimParams sim;
  double total = 0.0;
  for (int subject = 0; subject < 6; ++subject) {
    RunOptions o;
    o.scenario = "maze";
    o.subject = subject;
    o.seed = 1 + static_cast<std::uint64_t>(subject);  // as fig10's
    auto r =
        run_scenario(sim, matched_controller_params(sim.device, ControllerType::ComputedTorque), o);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    std::vector<double> x = col(*r, "x_structure_position");
    std::vector<double> y = col(*r, "y_structure_position");
    const double x0 = x.front(), y0 = y.front();
    for (std::size_t k = 0; k < x.size(); ++k) {
      x[k] -= x0;
      y[k] -= y0;
    }
    const double outside = length_outside_corridor(maze_centreline(), kMazeCorridorWidth, x, y);
    EXPECT_LT(outside, 0.12) << "subject " << subject;
    total += outside;
  }
  EXPECT_LT(total / 6.0, 0.06);
}

TEST(RunScenario, HumanTracesCirclesOfTheIntendedSize) {
  const SimParams sim;
  const Recording r = run("circles", ControllerType::ComputedTorque);
  const HumanParams& h = sim.operators.human;
  const double spin = h.circle_spin;
  const double ratio = axis_ratio(r, spin + h.circle_period, spin + 3.0 * h.circle_period);
  EXPECT_GT(ratio, 0.6);
  const auto& x = col(r, "x_structure_position");
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  // the arm keeps the pen near the intended circle (with CT about 4 % wider: the voluntary
  // correction lags the turning error)
  EXPECT_GT(*hi - *lo, 1.9 * h.circle_radius);
  EXPECT_LT(*hi - *lo, 2.3 * h.circle_radius);
}

TEST(ClosedLoop, UnmodelledPayloadMakesZSinkAtTheSpeedItsWeightBuysFromTheFeedbackGain) {
  // the controller's model has zero payload: with no operator force (v_d = 0) the velocity
  // loop and the load feedback beyond its band balance the payload's weight,
  // K_f [K |v| + K_b (|v| − e_0)] = m_p g − f_c − f_v |v|, so
  // |v| = (m_p g − f_c + K_f K_b e_0) / (K_f (K + K_b) + f_v) (while |v| > e_0), K = K_fb (CT)
  // or K_P (PID with gravity feed-forward) (docs/safety.md#a-sudden-load-on-z)
  const SimParams sim;
  const AxisPlantParams& z = sim.device.plant.axes[2];
  const double payload = 20.0;
  for (ControllerType type : {ControllerType::Pid, ControllerType::ComputedTorque}) {
    ControllerParams<4> cp = matched_controller_params(sim.device, type);
    cp.payload_estimation.enabled = false;  // the model keeps zero payload: the sink is the point
    cp.safety.hands_off_enabled = false;    // no hand for 4 s: its stop would brake z
    cp.safety.standstill_window[2] = 0.0;   // z sinking at standstill: that fault would brake it
    RunOptions o;
    o.scenario = "replay";
    o.replay_force.assign(2000, Vec<4>::Zero());  // 4 s without a hand
    o.payload = payload;
    auto r = run_scenario(sim, cp, o);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    const double gain =
        type == ControllerType::Pid ? cp.pid.kp[2] : cp.computed_torque.feedback_gain[2];
    const double kb = cp.load_feedback.gain[2];
    const double e0 = cp.load_feedback.band[2];
    const double expected = -(payload * z.gravity - z.coulomb + z.force_constant * kb * e0) /
                            (z.force_constant * (gain + kb) + z.viscous);
    ASSERT_GT(-expected, e0) << "beyond the band";
    const auto& v = col(*r, "z_drive_velocity");
    double mean = 0.0;
    for (std::size_t k = 1500; k < 2000; ++k)
      mean += v[k] / 500.0;
    EXPECT_NEAR(mean, expected, 0.02 * std::fabs(expected)) << to_string(type);
  }
}

TEST(ClosedLoop, OnePeriodOfControllerDeviceAndOperatorDoesNotAllocate) {
  const SimParams sim;
  auto dev = SimulatedDevice::create(sim.device, 1);
  auto ctl =
      Controller<4>::create(matched_controller_params(sim.device, ControllerType::ComputedTorque));
  auto motion = circle_motion(0.25, 3.0, 2, 1.0, 1.0, sim.device.period);
  ASSERT_TRUE(dev && ctl && motion);
  auto human = PathFollowingHuman::create(SubjectParams{}, *motion, {}, 1);
  ASSERT_TRUE(human.has_value());
  auto period = [&] {
    dev->apply_operator_force(human->force(dev->state()));
    const CommandFrame<4> cmd = ctl->step(dev->read());
    dev->write(cmd);
    dev->advance();
  };
  for (int k = 0; k < 10; ++k)
    period();
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k)
    period();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(std::fabs(dev->state().axes[0].structure_position), 0.01);
}

}  // namespace
}  // namespace iad::sim
