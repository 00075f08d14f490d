// Paper Table 1: identification of x and y on the simulated device (ALGORITHMS §2, §2.8).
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
    auto f = identify_simulated(ctx, "table1", axis);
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

    const std::string truth =
        "the plant's truth is the paper's identified row; the gap is the identification error: "
        "the drive's 0.5 ms current loop delays the force beyond the one-period alignment of "
        "eq. 12, which lowers f_v by about M τ_i mean(ẍ²)/mean(ẋ²), a few N·s/m, large against "
        "y's 32 (docs/identification.md; least squares on the same record: keys " +
        a + ".ls.*)";
    const std::string A = a == "x" ? "X" : "Y";
    r.comparisons.push_back(
        {a + ".mass", "M_" + A + " identified (AML)", "kg", paper[axis].mass, 0.01, truth});
    r.comparisons.push_back({a + ".viscous", "f_v" + A + " identified (AML)", "N·s/m",
                             paper[axis].viscous, 0.05, truth});
    r.comparisons.push_back(
        {a + ".coulomb", "f_c" + A + " identified (AML)", "N", paper[axis].coulomb, 0.03, truth});
    r.comparisons.push_back(
        {a + ".condition_number", "κ(Φ_n) " + A, "-", paper[axis].condition, 0.15,
         "the excitation is the multisine of ALGORITHMS §2.7, not the paper's (unpublished) "
         "trajectory, and the regressor is normalised (eq. 15)"});
  }
  r.notes.push_back(
      std::string("AML (recursive extended least squares, ALGORITHMS §2.5c) on 40 s") +
      " multisine excitations of x and y (ALGORITHMS §2.7), K_f from "
      "controller.drive.force_constant; truth = simulation.device.plant.");
  r.notes.push_back(
      "Batch least squares on the same records is reported beside AML (keys *.ls.*), "
      "for comparison; ALGORITHMS §2.8 gives the prototype's figures for both.");
  r.notes.push_back(
      "The paper's measured row (x: 507 kg, 88 N; y: 328 kg, 51 N) came from weighing and "
      "pushing the real device; the simulated plant uses the identified row as truth.");
  return r;
}

}  // namespace iad::experiments
