// Paper Table 1: identification of x and y on the simulated device (docs/identification.md,
// docs/identification.md#reference-values-paper-table-1).
#include <cmath>

#include "experiments_internal.hpp"
#include "sim_support.hpp"

namespace iad::experiments {

Expected<Result> run_table1(const Context& ctx) {
  Result r;
  // paper Table 1 (identified row) and the condition numbers of paper §3.1
  struct Paper {
    const char* axis;
    double mass, viscous, coulomb, condition;
  };
  const Paper paper[] = {{"x", 507.0, 369.0, 92.0, 4.2}, {"y", 356.0, 32.0, 71.0, 4.1}};
  for (int axis = 0; axis < 2; ++axis) {
    // the identification at the start of the run, when there was one: the model the other
    // experiments use is this very fit
    Expected<AxisIdentification> f =
        ctx.identified && ctx.identified->axes[static_cast<std::size_t>(axis)]
            ? Expected<AxisIdentification>(*ctx.identified->axes[static_cast<std::size_t>(axis)])
            : identify_simulated(ctx, "table1", axis);
    if (!f) return unexpected(f.error());
    const ident::AxisFit& fit = f->fit;
    const std::string a = paper[axis].axis;
    const double m = fit.mass.value_or(std::nan(""));
    const double fv = fit.viscous.value_or(std::nan(""));
    const double fc = fit.coulomb.value_or(std::nan(""));
    r.metrics.set(a + ".mass", m);
    r.metrics.set(a + ".viscous", fv);
    r.metrics.set(a + ".coulomb", fc);
    r.metrics.set(a + ".inertia_A", fit.inertia_A);
    r.metrics.set(a + ".viscous_A", fit.viscous_A);
    r.metrics.set(a + ".coulomb_A", fit.coulomb_A);
    r.metrics.set(a + ".condition_number", fit.condition_number);
    r.metrics.set(a + ".condition_number_raw", fit.condition_number_raw);
    r.metrics.set(a + ".fit_percent", fit.fit_percent);
    r.metrics.set(a + ".samples", static_cast<double>(fit.samples_used));
    r.metrics.set(a + ".true_mass", f->true_mass);
    r.metrics.set(a + ".true_viscous", f->true_viscous);
    r.metrics.set(a + ".true_coulomb", f->true_coulomb);
    r.metrics.set(a + ".mass_error", m / f->true_mass - 1.0);
    r.metrics.set(a + ".viscous_error", fv / f->true_viscous - 1.0);
    r.metrics.set(a + ".coulomb_error", fc / f->true_coulomb - 1.0);
    const ident::AxisFit& ls = f->fit_ls;
    r.metrics.set(a + ".ls.mass", ls.mass.value_or(std::nan("")));
    r.metrics.set(a + ".ls.viscous", ls.viscous.value_or(std::nan("")));
    r.metrics.set(a + ".ls.coulomb", ls.coulomb.value_or(std::nan("")));
    r.metrics.set(a + ".ls.mass_error", ls.mass.value_or(std::nan("")) / f->true_mass - 1.0);
    r.metrics.set(a + ".ls.viscous_error",
                  ls.viscous.value_or(std::nan("")) / f->true_viscous - 1.0);
    r.metrics.set(a + ".ls.coulomb_error",
                  ls.coulomb.value_or(std::nan("")) / f->true_coulomb - 1.0);
    r.metrics.set(a + ".paper_mass", paper[axis].mass);
    r.metrics.set(a + ".paper_viscous", paper[axis].viscous);
    r.metrics.set(a + ".paper_coulomb", paper[axis].coulomb);

    // the sentence: how far the identification is from the plant's truth, and why the
    // plant's truth is not the paper's identified row
    const auto pct = [](double e) { return std::to_string(std::lround(100.0 * e)) + " %"; };
    const auto num = [](double v) { return std::to_string(std::lround(v)); };
    const std::string against =
        "the simulated plant's truth is the paper's measured row where it has one (M, f_c; "
        "f_v as identified), so the identified value is compared with it: ";
    const std::string why_mass = against + num(m) + " kg is " + pct(m / f->true_mass - 1.0) +
                                 " from the plant's " + num(f->true_mass) +
                                 " kg; on the real device the paper identified " +
                                 num(paper[axis].mass) + " kg";
    const std::string why_viscous =
        "the drive's 0.5 ms current loop delays the force beyond the one-period alignment of "
        "eq. 12 (told to the identification, docs/identification.md); " +
        num(fv) + " N·s/m is " + pct(fv / f->true_viscous - 1.0) + " from the plant's " +
        num(f->true_viscous);
    const std::string why_coulomb =
        against + num(fc) + " N is " + pct(fc / f->true_coulomb - 1.0) + " from the plant's " +
        num(f->true_coulomb) + " N; the paper identified " + num(paper[axis].coulomb) +
        " N where it measured " + num(f->true_coulomb) +
        " N: unmodelled effects of the real device (cable carrier, bearing preload) that the "
        "simulated plant does not have";
    const std::string A = a == "x" ? "X" : "Y";
    r.comparisons.push_back(
        {a + ".mass", "M_" + A + " identified (AML)", "kg", paper[axis].mass, 0.01, why_mass});
    r.comparisons.push_back({a + ".viscous", "f_v" + A + " identified (AML)", "N·s/m",
                             paper[axis].viscous, 0.05, why_viscous,
                             "in MuJoCo's serial chain the column's flexible mode carries z and "
                             "theta (150 kg and more) where the project plant's y mode carries "
                             "0.3 M_y; the identification's rigid model takes part of the mode "
                             "for viscous friction (with a 40 Hz column the two agree within "
                             "5 %, docs/simulator.md)"});
    r.comparisons.push_back({a + ".coulomb", "f_c" + A + " identified (AML)", "N",
                             paper[axis].coulomb, 0.03, why_coulomb});
    r.comparisons.push_back(
        {a + ".condition_number", "κ(Φ_n) " + A, "-", paper[axis].condition, 0.15,
         "the excitation is the multisine of docs/identification.md#excitation, not the paper's "
         "(unpublished) trajectory, and the regressor is normalised (I6)"});
  }
  r.notes.push_back(
      std::string("AML (recursive extended least squares, docs/identification.md#estimators) on ") +
      "40 s"
      " multisine excitations of x and y (docs/identification.md#excitation), K_f from "
      "controller.drive.force_constant; truth = simulation.device.plant.");
  r.notes.push_back(
      "Batch least squares on the same records is reported beside AML (keys *.ls.*), "
      "for comparison (docs/identification.md#estimators).");
  r.notes.push_back(
      "The paper's measured row (x: 507 kg, 88 N; y: 328 kg, 51 N) came from weighing and "
      "pushing the real device; the simulated plant's truth is that row (f_v: the identified "
      "row, the paper measured none), so the identification is judged against it (keys "
      "*.mass_error, *.viscous_error, *.coulomb_error).");
  if (ctx.identified) {
    r.notes.push_back(
        "These fits are the model of every other experiment: reproduce identified x, y and "
        "theta on this device before running them (controller.model's z stays the config's: "
        "the regressor has no gravity term).");
  }
  return r;
}

}  // namespace iad::experiments
