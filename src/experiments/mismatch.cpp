// Not in the paper, beside Figs 7 and 8: how the velocity-error reduction of computed torque
// against PID depends on the model's mismatch with the plant (mass and friction), so that a
// reader sees which mismatch gives the paper's 0.50 (x) and 0.32 (y).
#include <cmath>
#include <cstdio>
#include <limits>

#include "experiments_internal.hpp"
#include "iad/core/controller.hpp"
#include "sim_support.hpp"

namespace iad::experiments {

Expected<Result> run_mismatch(const Context& ctx) {
  auto s = simulation_params(ctx, "mismatch");
  if (!s) return unexpected(s.error());
  Result r;
  struct Axis {
    const char* name;
    const char* scenario;
    double paper_error;
  };
  const Axis axes[] = {{"x", "back-and-forth-x", 0.50}, {"y", "back-and-forth-y", 0.32}};
  // model / plant: mass ±20 %, friction (viscous and Coulomb alike) ±30 %
  const std::vector<double> mass_factors =
      ctx.quick ? std::vector<double>{0.8, 1.0, 1.2} : std::vector<double>{0.8, 0.9, 1.0, 1.1, 1.2};
  const std::vector<double> friction_factors = ctx.quick
                                                   ? std::vector<double>{0.7, 1.0, 1.3}
                                                   : std::vector<double>{0.7, 0.85, 1.0, 1.15, 1.3};
  const double seconds = ctx.quick ? 8.0 : 12.0;
  const double transient = 2.0;
  io::LogTable t("mismatch", {"axis", "mass_factor", "friction_factor", "error_reduction",
                              "noise_reduction", "pid_error_rms", "ct_error_rms"});
  const auto text = [](double v) {
    char b[16];
    std::snprintf(b, sizeof b, "%.2f", v);
    return std::string(b);
  };
  std::vector<std::string> refused;
  for (int axis = 0; axis < 2; ++axis) {
    const Axis& ax = axes[axis];
    const std::string a = ax.name;
    SimRun run;
    run.scenario = ax.scenario;
    run.seconds = seconds;
    run.seed = ctx.seed;
    run.virtual_limits = false;  // as Figs 7/8
    run.controller = ControllerType::Pid;
    auto pid = track(ctx, "mismatch", run, axis, transient);
    if (!pid) return unexpected(pid.error());
    run.controller = ControllerType::ComputedTorque;
    run.force_feedforward = false;  // the paper's law
    const auto& plant = (*s)->device.plant.axes[static_cast<std::size_t>(axis)];
    double best_gap = std::numeric_limits<double>::infinity();
    double lowest = std::numeric_limits<double>::infinity();
    double highest = -std::numeric_limits<double>::infinity();
    for (double fm : mass_factors) {
      for (double ff : friction_factors) {
        // this sweep sets the model from the plant's truth on purpose: it is the mismatch
        Context c = ctx;
        auto& model = c.config.controller.model;
        model.mass[axis] = fm * plant.mass;
        model.viscous[axis] = ff * plant.viscous;
        model.coulomb[axis] = ff * plant.coulomb;
        // a model heavier than the drive can stop at the configured deceleration is refused
        // by the controller's validation: that grid point has no run
        if (auto valid = Controller<4>::create(c.config.controller); !valid) {
          const double row[] = {static_cast<double>(axis),
                                fm,
                                ff,
                                std::nan(""),
                                std::nan(""),
                                pid->error_rms,
                                std::nan("")};
          t.add_row(row);
          refused.push_back(a + " mass " + text(fm) + ", friction " + text(ff) + ": " +
                            valid.error().message);
          continue;
        }
        auto ct = track(c, "mismatch", run, axis, transient);
        if (!ct) return unexpected(ct.error());
        const double er = reduction(pid->error_rms, ct->error_rms);
        const double nr = reduction(pid->noise_rms, ct->noise_rms);
        const double row[] = {
            static_cast<double>(axis), fm, ff, er, nr, pid->error_rms, ct->error_rms};
        t.add_row(row);
        lowest = std::min(lowest, er);
        highest = std::max(highest, er);
        if (fm == 1.0 && ff == 1.0) r.metrics.set(a + ".matched.error_reduction", er);
        if (std::fabs(er - ax.paper_error) < best_gap) {
          best_gap = std::fabs(er - ax.paper_error);
          r.metrics.set(a + ".closest.mass_factor", fm);
          r.metrics.set(a + ".closest.friction_factor", ff);
          r.metrics.set(a + ".closest.error_reduction", er);
        }
      }
    }
    r.metrics.set(a + ".lowest.error_reduction", lowest);
    r.metrics.set(a + ".highest.error_reduction", highest);
    const std::string A = a == "x" ? "X" : "Y";
    r.comparisons.push_back(
        {a + ".closest.error_reduction",
         A + ": error reduction at the grid's closest mismatch to the paper", "fraction",
         ax.paper_error, 0.2,
         "over model/plant mass 0.8-1.2 and friction 0.7-1.3 the reduction spans " + text(lowest) +
             " to " + text(highest) +
             ": a mismatch of the rigid model alone does not bring computed torque down to the "
             "paper's figure; what the simulated device lacks "
             "(docs/reproduce.md#figs-7-and-8-error-and-command-noise) would: the "
             "operator's arm on the handle (mass and stiffness the model does not carry), "
             "a payload, friction that varies along the stroke and with temperature, and "
             "the drive's torque ripple and cogging"});
  }
  r.series.emplace_back("mismatch", std::move(t));
  r.metrics.set("refused", static_cast<double>(refused.size()));
  for (const auto& why : refused)
    r.notes.push_back("No run at " + why);
  r.notes.push_back(
      "Figs 7/8's back-and-forth runs (40 N at 0.25 Hz, " + std::string(ctx.quick ? "8" : "12") +
      " s, metrics after 2 s, virtual limits off) with the computed-torque model set to the "
      "plant's truth times a mass factor and a friction factor (viscous and Coulomb alike); "
      "PID does not use the model and runs once per axis. error_reduction = 1 − CT/PID "
      "velocity-error RMS (keys x.closest.*: the grid point nearest the paper's figure).");
  return r;
}

}  // namespace iad::experiments
