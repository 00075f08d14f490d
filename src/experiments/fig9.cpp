// Paper Fig. 9: low-velocity tracking on y, PID against computed torque
// (docs/reproduce.md#fig-9-low-velocity).
#include "experiments_internal.hpp"
#include "sim_support.hpp"

namespace iad::experiments {

Expected<Result> run_fig9(const Context& ctx) {
  Result r;
  SimRun run;
  run.scenario = "back-and-forth-y";
  run.seconds = ctx.quick ? 40.0 : 80.0;  // paper Fig. 9: 80 s
  run.seed = ctx.seed;
  sim::BackAndForthParams slow;  // 5 N at 0.05 Hz: |v_d| <= 0.082 m/s
  slow.amplitude = 5.0;
  slow.frequency_hz = 0.05;
  run.back_and_forth = slow;
  run.controller = ControllerType::Pid;
  auto pid = track(ctx, "fig9", run, 1, 2.0);
  if (!pid) return unexpected(pid.error());
  run.controller = ControllerType::ComputedTorque;
  auto ct = track(ctx, "fig9", run, 1, 2.0);
  if (!ct) return unexpected(ct.error());
  r.metrics.set("pid.error_rms", pid->error_rms);
  r.metrics.set("ct.error_rms", ct->error_rms);
  r.metrics.set("error_reduction", reduction(pid->error_rms, ct->error_rms));
  r.metrics.set("pid.stuck_fraction", pid->stuck_fraction);
  r.metrics.set("ct.stuck_fraction", ct->stuck_fraction);
  r.metrics.set("velocity_peak", ct->velocity_peak);
  const Eigen::Index y = 1;
  // the error PID needs to overcome Coulomb friction: f_c / (K_f K_P)
  r.metrics.set("pid.coulomb_error", ctx.config.controller.model.coulomb[y] /
                                         (ctx.config.controller.drive.force_constant[y] *
                                          ctx.config.controller.pid.kp[y]));
  io::LogTable t("fig9", {"time", "pid_velocity_desired", "pid_velocity", "pid_error",
                          "ct_velocity_desired", "ct_velocity", "ct_error"});
  for (std::size_t k = 0; k < pid->time.size() && k < ct->time.size(); k += 5) {
    const double row[] = {pid->time[k],  pid->velocity_desired[k], pid->velocity[k],
                          pid->error[k], ct->velocity_desired[k],  ct->velocity[k],
                          ct->error[k]};
    t.add_row(row);
  }
  r.series.emplace_back("fig9", std::move(t));
  r.notes.push_back(
      "Operator force 5 N sin(2π 0.05 t) on y (docs/reproduce.md#fig-9-low-velocity), " +
      std::string(ctx.quick ? "40" : "80") +
      " s; the paper gives no figure, only \"much better with computed torque\"; stuck = "
      "|true drive velocity| < 2 mm/s. The CSV keeps every 5th sample.");
  return r;
}

}  // namespace iad::experiments
