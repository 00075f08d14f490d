// Paper Figs 10 and 11: the maze drawing task with six simulated subjects, PID against computed
// torque: completion time and overshoot distance outside the corridor
// (docs/reproduce.md#figs-10-and-11-the-maze).
#include <cmath>

#include "experiments_internal.hpp"
#include "tasks.hpp"

namespace iad::experiments {
namespace {

Expected<MazeRun> maze(const Context& ctx, ControllerType type, int subject) {
  SimRun run;
  run.controller = type;
  run.subject = subject;
  run.seed = ctx.seed + static_cast<std::uint64_t>(subject);
  return maze_run(ctx, "fig10", run);
}

}  // namespace

Expected<Result> run_fig10(const Context& ctx) {
  Result r;
  const int subjects = 6;  // the paper's six; a maze run is short, so quick keeps them all
  double t_pid = 0.0, t_ct = 0.0, o_pid = 0.0, o_ct = 0.0, d_pid = 0.0, d_ct = 0.0;
  io::LogTable t10("fig10",
                   {"subject", "pid_time", "pid_overshoot_cm", "ct_time", "ct_overshoot_cm"});
  std::vector<MazeRun> example;
  for (int s = 0; s < subjects; ++s) {
    auto pid = maze(ctx, ControllerType::Pid, s);
    if (!pid) return unexpected(pid.error());
    auto ct = maze(ctx, ControllerType::ComputedTorque, s);
    if (!ct) return unexpected(ct.error());
    const std::string k = "subject" + std::to_string(s) + ".";
    r.metrics.set(k + "pid.time", pid->completion);
    r.metrics.set(k + "ct.time", ct->completion);
    r.metrics.set(k + "pid.overshoot", pid->overshoot);
    r.metrics.set(k + "ct.overshoot", ct->overshoot);
    r.metrics.set(k + "pid.deviation_max", pid->deviation_max);
    r.metrics.set(k + "ct.deviation_max", ct->deviation_max);
    t_pid += pid->completion / subjects;
    t_ct += ct->completion / subjects;
    o_pid += pid->overshoot / subjects;
    o_ct += ct->overshoot / subjects;
    d_pid += pid->deviation_max / subjects;
    d_ct += ct->deviation_max / subjects;
    const double row[] = {static_cast<double>(s + 1), pid->completion, 100.0 * pid->overshoot,
                          ct->completion, 100.0 * ct->overshoot};
    t10.add_row(row);
    if (s == 0) {
      example.push_back(std::move(*pid));
      example.push_back(std::move(*ct));
    }
  }
  r.metrics.set("subjects", static_cast<double>(subjects));
  r.metrics.set("pid.time_mean", t_pid);
  r.metrics.set("ct.time_mean", t_ct);
  r.metrics.set("pid.overshoot_mean", o_pid);
  r.metrics.set("ct.overshoot_mean", o_ct);
  r.metrics.set("pid.deviation_max_mean", d_pid);
  r.metrics.set("ct.deviation_max_mean", d_ct);
  r.metrics.set("deviation_reduction", reduction(d_pid, d_ct));
  r.metrics.set("time_ratio", t_ct / t_pid);
  r.metrics.set("overshoot_reduction", o_pid > 0.0 ? reduction(o_pid, o_ct) : std::nan(""));
  r.series.emplace_back("fig10", std::move(t10));

  // Fig. 11: the maze and subject 1's drawing (every 5th sample)
  io::LogTable maze_t("fig11_maze", {"x", "y"});
  for (const auto& p : sim::maze_centreline()) {
    const double row[] = {p.x(), p.y()};
    maze_t.add_row(row);
  }
  io::LogTable t11("fig11", {"time", "pid_x", "pid_y", "ct_x", "ct_y"});
  for (std::size_t k = 0; k < example[0].time.size() && k < example[1].time.size(); k += 5) {
    const double row[] = {example[0].time[k], example[0].x[k], example[0].y[k], example[1].x[k],
                          example[1].y[k]};
    t11.add_row(row);
  }
  r.series.emplace_back("fig11", std::move(t11));
  r.series.emplace_back("fig11_maze", std::move(maze_t));

  const std::string humans =
      "the subjects are neuromechanical arm models "
      "(docs/simulator.md#the-simulated-person-pathfollowinghuman) following the "
      "centreline with a minimum-jerk timing, standing in for the paper's six people";
  r.comparisons.push_back(
      {"overshoot_reduction", "maze overshoot reduction, CT vs PID", "fraction", 0.32, 0.25,
       "the simulated PID renders the admittance far worse than the paper's (fig7_8), and at the "
       "maze's 2-4 cm/s it is inside its Coulomb dead zone (fig9.pid.coulomb_error), so the pen "
       "sticks and slips and the stiffer subjects set the lagging loop ringing, where people "
       "would relax their arm; with CT the simulated subjects, who make no errors of plan, keep "
       "to the corridor better than the paper's people"});
  r.comparisons.push_back(
      {"time_ratio", "maze completion time, CT / PID", "-", 1.0, 0.1,
       humans + "; their intended timing is prescribed (minimum jerk), so only the tracking "
                "changes the time"});
  r.notes.push_back(
      "Overshoot = the paper's: the length of the pen (handle) path outside the 0.9 cm corridor "
      "(square corners; a cut through a wall into another lane counts as outside; "
      "sim::length_outside_corridor), up to completion = the first time the pen is within half "
      "a corridor of the maze's end; six subjects drawn by draw_subject(0..5), noise seed = "
      "seed + subject. deviation_max is the largest distance from the centreline.");
  return r;
}

}  // namespace iad::experiments
