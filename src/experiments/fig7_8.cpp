// Paper Figs 7 and 8: PID against computed torque, back-and-forth motion on x and on y with the
// config's gains: velocity error and command noise
// (docs/reproduce.md#figs-7-and-8-error-and-command-noise).
#include "experiments_internal.hpp"
#include "sim_support.hpp"

namespace iad::experiments {

Expected<Result> run_fig7_8(const Context& ctx) {
  Result r;
  struct Axis {
    const char* name;
    const char* scenario;
    const char* figure;
    double paper_error, paper_noise;
  };
  const Axis axes[] = {{"x", "back-and-forth-x", "fig7", 0.50, 0.20},
                       {"y", "back-and-forth-y", "fig8", 0.32, 0.33}};
  const double seconds = ctx.quick ? 8.0 : 12.0;
  const double transient = 2.0;
  for (int axis = 0; axis < 2; ++axis) {
    const Axis& ax = axes[axis];
    const std::string a = ax.name;
    SimRun run;
    run.scenario = ax.scenario;
    run.seconds = seconds;
    run.seed = ctx.seed;
    run.virtual_limits = false;  // as in the paper's experiments
    run.controller = ControllerType::Pid;
    auto pid = track(ctx, "fig7_8", run, axis, transient);
    if (!pid) return unexpected(pid.error());
    run.controller = ControllerType::ComputedTorque;
    run.force_feedforward = false;  // the paper's law
    auto ct = track(ctx, "fig7_8", run, axis, transient);
    if (!ct) return unexpected(ct.error());
    // beside it: computed torque with the measured handle force fed forward (not the paper's)
    run.force_feedforward = true;
    auto ff = track(ctx, "fig7_8", run, axis, transient);
    if (!ff) return unexpected(ff.error());
    r.metrics.set(a + ".ct_ff.error_rms", ff->error_rms);
    r.metrics.set(a + ".ct_ff.noise_rms", ff->noise_rms);
    r.metrics.set(a + ".ct_ff.error_reduction", reduction(pid->error_rms, ff->error_rms));
    r.metrics.set(a + ".ct_ff.noise_reduction", reduction(pid->noise_rms, ff->noise_rms));
    r.metrics.set(a + ".pid.error_rms", pid->error_rms);
    r.metrics.set(a + ".ct.error_rms", ct->error_rms);
    r.metrics.set(a + ".pid.noise_rms", pid->noise_rms);
    r.metrics.set(a + ".ct.noise_rms", ct->noise_rms);
    r.metrics.set(a + ".pid.command_rms", pid->command_rms);
    r.metrics.set(a + ".ct.command_rms", ct->command_rms);
    r.metrics.set(a + ".velocity_peak", ct->velocity_peak);
    r.metrics.set(a + ".error_reduction", reduction(pid->error_rms, ct->error_rms));
    r.metrics.set(a + ".noise_reduction", reduction(pid->noise_rms, ct->noise_rms));
    const Eigen::Index i = axis;
    const double kp = ctx.config.controller.pid.kp[i];
    const double kfb = ctx.config.controller.computed_torque.feedback_gain[i];
    r.metrics.set(a + ".gain_ratio", kfb / kp);
    const std::string A = a == "x" ? "X" : "Y";
    r.comparisons.push_back(
        {a + ".error_reduction", A + ": velocity error reduction, CT vs PID", "fraction",
         ax.paper_error, 0.2,
         std::string(ctx.identified
                         ? "the model is identified on the simulated plant, within a few % of "
                           "its truth (table1), "
                         : "the model is the config's, the paper's identified row, against a "
                           "plant of its measured row, ") +
             "so the 90 % feed-forward leaves little to the feedback; no mass or friction "
             "mismatch within ±20/±30 % brings it to the paper's (experiment mismatch): the "
             "real device's operator arm, payload and varying friction are not simulated "
             "(docs/reproduce.md#figs-7-and-8-error-and-command-noise)"});
    r.comparisons.push_back(
        {a + ".noise_reduction", A + ": command noise reduction, CT vs PID", "fraction",
         ax.paper_noise, 0.2,
         "the noise above 20 Hz is the velocity feedback on the encoder quantum, so its "
         "reduction is about 1 - K_fb/K_P = " +
             std::to_string(1.0 - kfb / kp).substr(0, 4) + " with the paper's gains"});

    io::LogTable t(ax.figure,
                   {"time", "pid_velocity_desired", "pid_velocity", "pid_error", "pid_command",
                    "ct_velocity_desired", "ct_velocity", "ct_error", "ct_command"});
    for (std::size_t k = 0; k < pid->time.size() && k < ct->time.size(); ++k) {
      const double row[] = {
          pid->time[k],    pid->velocity_desired[k], pid->velocity[k], pid->error[k],
          pid->command[k], ct->velocity_desired[k],  ct->velocity[k],  ct->error[k],
          ct->command[k]};
      t.add_row(row);
    }
    r.series.emplace_back(ax.figure, std::move(t));
  }
  r.notes.push_back(
      "Operator force 40 N sin(2π 0.25 t) on one axis "
      "(docs/reproduce.md#figs-7-and-8-error-and-command-noise), " +
      std::string(ctx.quick ? "8" : "12") +
      " s, metrics after 2 s; error = RMS of v_d − v̂ low-passed at 5 Hz (zero phase), noise = "
      "RMS of the command high-passed at 20 Hz; gains from the config (K_P 50/60, K_fb 40 "
      "A·s/m, β 0.9). Virtual limits off, as in the paper's experiments. ct_ff: computed "
      "torque with the measured handle force fed forward (computed_torque.force_feedforward, "
      "not the paper's law), beside it.");
  return r;
}

}  // namespace iad::experiments
