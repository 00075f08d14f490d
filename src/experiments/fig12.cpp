// Paper Fig. 12: circles traced in mid air, short-to-long axis ratio per subject, PID against
// computed torque (docs/reproduce.md#fig-12-circles).
#include <cmath>

#include "experiments_internal.hpp"
#include "tasks.hpp"

namespace iad::experiments {
namespace {

Expected<CirclesRun> circles(const Context& ctx, const SimRun& run, double t0, double t1) {
  return circles_run(ctx, "fig12", run, t0, t1);
}

}  // namespace

Expected<Result> run_fig12(const Context& ctx) {
  auto s = simulation_params(ctx, "fig12");
  if (!s) return unexpected(s.error());
  const sim::HumanParams& h = (*s)->operators.human;
  // steady turns: skip the spin-up and the first revolution, keep whole revolutions
  const double t0 = h.circle_spin + h.circle_period;
  const double t1 = h.circle_spin + h.circle_revolutions * h.circle_period;
  Result r;
  const int subjects = 6;
  double pid_mean = 0.0, ct_mean = 0.0;
  io::LogTable t12("fig12", {"subject", "pid_ratio", "ct_ratio"});
  std::vector<CirclesRun> example;
  for (int subject = 0; subject < subjects; ++subject) {
    SimRun run;
    run.scenario = "circles";
    run.subject = subject;
    run.seed = ctx.seed + static_cast<std::uint64_t>(subject);
    run.controller = ControllerType::Pid;
    auto pid = circles(ctx, run, t0, t1);
    if (!pid) return unexpected(pid.error());
    run.controller = ControllerType::ComputedTorque;
    auto ct = circles(ctx, run, t0, t1);
    if (!ct) return unexpected(ct.error());
    const std::string k = "subject" + std::to_string(subject) + ".";
    r.metrics.set(k + "ratio_pid", pid->ratio);
    r.metrics.set(k + "ratio_ct", ct->ratio);
    pid_mean += pid->ratio / subjects;
    ct_mean += ct->ratio / subjects;
    const double row[] = {static_cast<double>(subject + 1), pid->ratio, ct->ratio};
    t12.add_row(row);
    if (subject == 0) {
      example.push_back(std::move(*pid));
      example.push_back(std::move(*ct));
    }
  }
  r.metrics.set("subjects", static_cast<double>(subjects));
  r.metrics.set("ratio_pid", pid_mean);
  r.metrics.set("ratio_ct", ct_mean);
  r.metrics.set("improvement", ct_mean / pid_mean - 1.0);

  // the open-loop intention of docs/reproduce.md#fig-12-circles: a rotating force, no human loop
  const sim::RotatingForceParams& rot = (*s)->operators.rotating;
  const double seconds = 4.0 * rot.period;
  SimRun open;
  open.scenario = "rotating-force";
  open.seconds = seconds;
  open.seed = ctx.seed;
  open.controller = ControllerType::Pid;
  auto opid = circles(ctx, open, rot.period, seconds);
  if (!opid) return unexpected(opid.error());
  open.controller = ControllerType::ComputedTorque;
  auto oct = circles(ctx, open, rot.period, seconds);
  if (!oct) return unexpected(oct.error());
  r.metrics.set("open_loop.ratio_pid", opid->ratio);
  r.metrics.set("open_loop.ratio_ct", oct->ratio);
  r.series.emplace_back("fig12", std::move(t12));

  io::LogTable path("fig12_paths", {"time", "pid_x", "pid_y", "ct_x", "ct_y", "open_pid_x",
                                    "open_pid_y", "open_ct_x", "open_ct_y"});
  const double nan = std::nan("");
  for (std::size_t k = 0; k < example[0].time.size(); k += 5) {
    const bool o = k < opid->time.size() && k < oct->time.size();
    const double row[] = {example[0].time[k],   example[0].x[k],     example[0].y[k],
                          example[1].x[k],      example[1].y[k],     o ? opid->x[k] : nan,
                          o ? opid->y[k] : nan, o ? oct->x[k] : nan, o ? oct->y[k] : nan};
    path.add_row(row);
  }
  r.series.emplace_back("fig12_paths", std::move(path));

  const std::string humans =
      "the subjects are neuromechanical arm models tracing an intended circle "
      "(docs/simulator.md#the-simulated-person-pathfollowinghuman), standing in for the paper's "
      "six people; their arm and visual correction pull the "
      "pen back onto the circle, and the paper's ratios are a human-subject result the "
      "simulator cannot reproduce";
  r.comparisons.push_back(
      {"ratio_pid", "circles: short/long axis ratio, PID", "-", 0.78, 0.1, humans});
  r.comparisons.push_back(
      {"ratio_ct", "circles: short/long axis ratio, CT", "-", 0.89, 0.1, humans});
  r.comparisons.push_back({"open_loop.ratio_pid", "rotating force (no human loop): ratio, PID", "-",
                           0.78, 0.1,
                           "an open-loop rotating force replaces the person, so only the "
                           "controller's distortion of the admittance's circle remains"});
  r.comparisons.push_back({"open_loop.ratio_ct", "rotating force (no human loop): ratio, CT", "-",
                           0.89, 0.1,
                           "an open-loop rotating force replaces the person, so only the "
                           "controller's distortion of the admittance's circle remains"});
  r.notes.push_back(
      "ratio = sqrt(λ_min/λ_max) of the covariance of the measured x-y position over whole "
      "steady revolutions (revolutions 2.." +
      std::to_string(h.circle_revolutions) +
      " of the subjects' circles; revolutions 2-4 of the rotating force), "
      "docs/reproduce.md#fig-12-circles.");
  return r;
}

}  // namespace iad::experiments
