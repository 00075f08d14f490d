// Paper Fig. 3: open-loop velocity tracking (eq. 9: the inverse dynamics fed to the drives, no
// feedback) under an operator pushing back and forth on x, then on y.
#include "experiments_internal.hpp"
#include "sim_support.hpp"

namespace iad::experiments {

Expected<Result> run_fig3(const Context& ctx) {
  Result r;
  const double seconds = ctx.quick ? 8.0 : 30.0;  // paper Fig. 3: 30 s
  const char* names[] = {"x", "y"};
  const char* scenarios[] = {"back-and-forth-x", "back-and-forth-y"};
  std::vector<Tracking> runs;
  for (int axis = 0; axis < 2; ++axis) {
    SimRun run;
    run.scenario = scenarios[axis];
    run.seconds = seconds;
    run.seed = ctx.seed;
    run.virtual_limits = false;  // as in the paper's experiment
    run.controller = ControllerType::OpenLoop;
    auto open = track(ctx, "fig3", run, axis, 2.0);
    if (!open) return unexpected(open.error());
    run.controller = ControllerType::ComputedTorque;
    auto ct = track(ctx, "fig3", run, axis, 2.0);
    if (!ct) return unexpected(ct.error());
    const std::string a = names[axis];
    r.metrics.set(a + ".error_rms", open->error_rms);
    r.metrics.set(a + ".velocity_peak", open->velocity_peak);
    r.metrics.set(a + ".relative_error",
                  open->error_rms / rms(open->velocity_desired, open->begin));
    r.metrics.set(a + ".ct_error_rms", ct->error_rms);
    runs.push_back(std::move(*open));
  }
  io::LogTable t("fig3", {"time", "x_velocity_desired", "x_velocity", "x_error",
                          "y_velocity_desired", "y_velocity", "y_error"});
  for (std::size_t k = 0; k < runs[0].time.size() && k < runs[1].time.size(); ++k) {
    const double row[] = {runs[0].time[k],  runs[0].velocity_desired[k], runs[0].velocity[k],
                          runs[0].error[k], runs[1].velocity_desired[k], runs[1].velocity[k],
                          runs[1].error[k]};
    t.add_row(row);
  }
  r.series.emplace_back("fig3", std::move(t));
  r.notes.push_back(
      "Controller type openloop (eq. 9, u = m_I a_d + f_vI v_d + f_cI sign(v_d) from the "
      "config's model, no feedback), operator force 40 N sin(2π 0.25 t) on one axis; error = "
      "RMS of v_d − v̂ low-passed at 5 Hz after 2 s. The paper shows the plot only (no figure "
      "to compare); ct_error_rms is the same run with computed torque, for scale. Virtual "
      "limits off, as in the paper's experiments (y drifts into the band of its bound within "
      "30 s).");
  return r;
}

}  // namespace iad::experiments
