// Paper Fig. 2: the identification command, measured and reconstructed from the identified
// model, both through the 10 Hz zero-phase FIR (docs/identification.md#fit-metric).
#include <algorithm>
#include <cmath>

#include "experiments_internal.hpp"
#include "sim_support.hpp"

namespace iad::experiments {

Expected<Result> run_fig2(const Context& ctx) {
  Result r;
  std::vector<ident::AxisFit> fits;
  for (int axis = 0; axis < 2; ++axis) {
    auto f = identify_simulated(ctx, "fig2", axis);
    if (!f) return unexpected(f.error());
    fits.push_back(std::move(f->fit));
  }
  const char* names[] = {"x", "y"};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& f = fits[i];
    const std::string a = names[i];
    std::vector<double> residual(f.command_filtered.size());
    for (std::size_t k = 0; k < residual.size(); ++k)
      residual[k] = f.command_filtered[k] - f.command_model[k];
    r.metrics.set(a + ".fit_percent", f.fit_percent);
    r.metrics.set(a + ".command_rms", rms(f.command_filtered));
    r.metrics.set(a + ".residual_rms", rms(residual));
    double peak = 0.0;
    for (double v : f.command_filtered)
      peak = std::max(peak, std::fabs(v));
    r.metrics.set(a + ".command_peak", peak);
  }
  // one CSV, every 5th sample (10 ms): time, then per axis the measured and model command
  io::LogTable t("fig2", {"time", "x_measured", "x_model", "y_measured", "y_model"});
  const std::size_t n = std::max(fits[0].time.size(), fits[1].time.size());
  const double nan = std::nan("");
  for (std::size_t k = 0; k < n; k += 5) {
    const double time = k < fits[0].time.size() ? fits[0].time[k] : fits[1].time[k];
    const double row[] = {time, k < fits[0].time.size() ? fits[0].command_filtered[k] : nan,
                          k < fits[0].time.size() ? fits[0].command_model[k] : nan,
                          k < fits[1].time.size() ? fits[1].command_filtered[k] : nan,
                          k < fits[1].time.size() ? fits[1].command_model[k] : nan};
    t.add_row(row);
  }
  r.series.emplace_back("fig2", std::move(t));
  r.comparisons.push_back(
      {"x.command_peak", "X: peak filtered command", "A", 15.0, 0.2,
       "the excitation is the multisine of docs/identification.md#excitation scaled to its "
       "velocity and acceleration bounds, not the paper's trajectory"});
  r.notes.push_back(
      "The paper gives no fit figure for Fig. 2 (\"fairly accurate\"); fit_percent is (I20) of "
      "docs/identification.md#fit-metric and the peak (≈ 15 A on X) is read from the paper's "
      "plot.");
  return r;
}

}  // namespace iad::experiments
