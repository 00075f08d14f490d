// Not in the paper: constant against variable admittance damping
// (include/iad/core/variable_admittance.hpp) on the maze and the circles of Figs 10 and 12,
// with their simulated subjects and the config's controller: the operator's effort ∫|f| dt,
// the maze's overshoot and completion time, the circles' axis ratio; and one push on x of the
// ideal device, the law at work (docs/control_law.md#variable-admittance).
#include <algorithm>
#include <cmath>
#include <random>

#include "experiments_internal.hpp"
#include "iad/sim/ideal_device.hpp"
#include "tasks.hpp"

namespace iad::experiments {
namespace {

/// A push of `force` on x for `push_s`, then hands off, on an ideal device (x = x_ref,
/// v = v_d): the chain's own response, without the plant.
struct Push {
  std::vector<double> time, force, velocity, damping;
  double peak_speed{0.0};      ///< max |v_d| [m/s]
  double release_travel{0.0};  ///< x from the release to rest (|v_d| <= 5 mm/s) [m]
  double rest_time{0.0};       ///< from the release to rest [s]
};

Expected<Push> push(const Context& ctx, bool variable, double force, double push_s,
                    double seconds) {
  ControllerParams<4> p = ctx.config.controller;
  p.variable_admittance.enabled = variable;
  p.force.tare_samples = 0;  // the admittance alone, on the ideal device: pushed from the start
  auto c = Controller<4>::create(p);
  if (!c) return unexpected(c.error());
  std::mt19937_64 rng(ctx.seed);
  std::normal_distribution<double> noise(0.0, 0.2);  // [N] (theta 0.02 N·m): no push
  Vec<4> start(0.5 * (p.virtual_limits.lower + p.virtual_limits.upper));
  start[0] = p.virtual_limits.lower[0] + 0.6;  // room ahead on x
  sim::IdealDevice<4> device(p.period, start);
  const SensorFrame<4>& f = device.frame();
  Push r;
  const int n = static_cast<int>(std::lround(seconds / p.period));
  double x_release = 0.0;
  bool released = false, rest = false;
  for (int k = 0; k < n; ++k) {
    // the push, and the sensor's noise (a reading without noise is a stuck sensor)
    Vec<4> hand;
    for (int i = 0; i < 4; ++i)
      hand[i] = (i == 3 ? 0.1 : 1.0) * noise(rng);
    if (f.time < push_s) hand[0] += force;
    device.apply_operator_force(hand);
    const auto out = c->step(device.read());
    const double v = out.velocity_desired[0];
    r.time.push_back(f.time);
    r.force.push_back(f.force[0]);
    r.velocity.push_back(v);
    r.damping.push_back(variable ? c->variable_damping()[0] : p.admittance.damping[0]);
    r.peak_speed = std::max(r.peak_speed, std::fabs(v));
    if (!released && f.time >= push_s) {
      released = true;
      x_release = out.position_reference[0];
    }
    if (released && !rest && std::fabs(v) <= 0.005) {
      rest = true;
      r.release_travel = out.position_reference[0] - x_release;
      r.rest_time = f.time - push_s;
    }
    device.write(out);
    device.advance();
  }
  if (!rest) {
    r.rest_time = std::nan("");
    r.release_travel = std::nan("");
  }
  return r;
}

struct Means {
  double effort{0.0}, overshoot{0.0}, time{0.0}, peak{0.0}, ratio{0.0}, circle_effort{0.0},
      radius{0.0};
};

}  // namespace

Expected<Result> run_variable_admittance(const Context& ctx) {
  auto s = simulation_params(ctx, "variable_admittance");
  if (!s) return unexpected(s.error());
  const sim::HumanParams& h = (*s)->operators.human;
  const double t0 = h.circle_spin + h.circle_period;
  const double t1 = h.circle_spin + h.circle_revolutions * h.circle_period;
  Result r;
  const int subjects = 6;  // fig10's and fig12's six
  Means mean[2];           // [0] constant, [1] variable
  io::LogTable table(
      "variable_admittance",
      {"subject", "maze_const_effort", "maze_var_effort", "maze_const_overshoot_cm",
       "maze_var_overshoot_cm", "maze_const_time", "maze_var_time", "circles_const_effort",
       "circles_var_effort", "circles_const_ratio", "circles_var_ratio"});
  const char* names[2] = {"constant", "variable"};
  for (int subject = 0; subject < subjects; ++subject) {
    MazeRun maze[2];
    CirclesRun circ[2];
    for (int v = 0; v < 2; ++v) {
      SimRun run;
      run.subject = subject;
      run.seed = ctx.seed + static_cast<std::uint64_t>(subject);
      run.variable_admittance = v == 1;
      auto m = maze_run(ctx, "variable_admittance", run);
      if (!m) return unexpected(m.error());
      maze[v] = std::move(*m);
      run.scenario = "circles";
      auto c = circles_run(ctx, "variable_admittance", run, t0, t1);
      if (!c) return unexpected(c.error());
      circ[v] = std::move(*c);
      const std::string k = "subject" + std::to_string(subject) + "." + names[v] + ".";
      r.metrics.set(k + "maze.effort", maze[v].effort);
      r.metrics.set(k + "maze.overshoot", maze[v].overshoot);
      r.metrics.set(k + "maze.time", maze[v].completion);
      r.metrics.set(k + "maze.peak_speed", maze[v].peak_speed);
      r.metrics.set(k + "circles.effort", circ[v].effort);
      r.metrics.set(k + "circles.ratio", circ[v].ratio);
      r.metrics.set(k + "circles.radius_rms", circ[v].radius_rms);
      mean[v].effort += maze[v].effort / subjects;
      mean[v].overshoot += maze[v].overshoot / subjects;
      mean[v].time += maze[v].completion / subjects;
      mean[v].peak += maze[v].peak_speed / subjects;
      mean[v].circle_effort += circ[v].effort / subjects;
      mean[v].ratio += circ[v].ratio / subjects;
      mean[v].radius += circ[v].radius_rms / subjects;
    }
    const double row[] = {static_cast<double>(subject + 1),
                          maze[0].effort,
                          maze[1].effort,
                          100.0 * maze[0].overshoot,
                          100.0 * maze[1].overshoot,
                          maze[0].completion,
                          maze[1].completion,
                          circ[0].effort,
                          circ[1].effort,
                          circ[0].ratio,
                          circ[1].ratio};
    table.add_row(row);
  }
  r.metrics.set("subjects", static_cast<double>(subjects));
  for (int v = 0; v < 2; ++v) {
    const std::string k = std::string(names[v]) + ".";
    r.metrics.set(k + "maze.effort_mean", mean[v].effort);
    r.metrics.set(k + "maze.overshoot_mean", mean[v].overshoot);
    r.metrics.set(k + "maze.time_mean", mean[v].time);
    r.metrics.set(k + "maze.peak_speed_mean", mean[v].peak);
    r.metrics.set(k + "circles.effort_mean", mean[v].circle_effort);
    r.metrics.set(k + "circles.ratio_mean", mean[v].ratio);
    r.metrics.set(k + "circles.radius_rms_mean", mean[v].radius);
  }
  r.metrics.set("maze.effort_reduction", 1.0 - mean[1].effort / mean[0].effort);
  r.metrics.set("maze.overshoot_reduction", mean[0].overshoot > 0.0
                                                ? 1.0 - mean[1].overshoot / mean[0].overshoot
                                                : std::nan(""));
  r.metrics.set("maze.time_ratio", mean[1].time / mean[0].time);
  r.metrics.set("circles.effort_reduction", 1.0 - mean[1].circle_effort / mean[0].circle_effort);
  r.metrics.set("circles.ratio_change", mean[1].ratio - mean[0].ratio);
  r.series.emplace_back("variable_admittance", std::move(table));

  // one push on x of the ideal device: 30 N for 1 s, then let go
  const double force = 30.0, push_s = 1.0, seconds = 6.0;
  auto pc = push(ctx, false, force, push_s, seconds);
  if (!pc) return unexpected(pc.error());
  auto pv = push(ctx, true, force, push_s, seconds);
  if (!pv) return unexpected(pv.error());
  r.metrics.set("push.constant.peak_speed", pc->peak_speed);
  r.metrics.set("push.variable.peak_speed", pv->peak_speed);
  r.metrics.set("push.constant.release_travel", pc->release_travel);
  r.metrics.set("push.variable.release_travel", pv->release_travel);
  r.metrics.set("push.constant.rest_time", pc->rest_time);
  r.metrics.set("push.variable.rest_time", pv->rest_time);
  io::LogTable pt("variable_admittance_push",
                  {"time", "force", "const_velocity", "var_velocity", "var_damping"});
  for (std::size_t k = 0; k < pc->time.size() && k < pv->time.size(); k += 2) {
    const double row[] = {pc->time[k], pc->force[k], pc->velocity[k], pv->velocity[k],
                          pv->damping[k]};
    pt.add_row(row);
  }
  r.series.emplace_back("variable_admittance_push", std::move(pt));

  r.notes.push_back(
      "Not in the paper. This project's law (docs/control_law.md \"Variable admittance\"), with "
      "controller.variable_admittance's settings, against the constant damping c_0, on the "
      "config's controller; the maze and circles are fig10's and fig12's scenarios, subjects "
      "0..5, seed + subject. effort = ∫ |(f_x, f_y)| dt of the operator's force on the handle, "
      "up to completion (maze) or over the steady revolutions (circles); overshoot = fig10's; "
      "ratio = fig12's. The simulated subjects' feedforward is their internal model of the "
      "constant admittance (docs/simulator.md#the-simulated-person-pathfollowinghuman): they do "
      "not learn the variable one.");
  r.notes.push_back(
      "push: 30 N (plus normal sensor noise of 0.2 N, 0.02 N·m on theta) on x for 1 s from 0.6 m "
      "inside "
      "the lower bound, then hands off, on an ideal "
      "device (x = x_ref, v = v_d); release_travel and rest_time: from the release until "
      "|v_d| <= 5 mm/s.");
  return r;
}

}  // namespace iad::experiments
