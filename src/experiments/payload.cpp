// Not in the paper: the payload online (include/iad/core/payload_estimator.hpp)
// on the pick and place: 20, 60 and 113 kg attached while the operator holds the device at the
// point, the model not told, then z lifted, the device carried back and z lowered
// (operators.pick_place). For each: how far z moved when it was attached, the estimate's worst
// error from 2 s after z first moved, how long it took to come within 5 % or 3 kg once z moved,
// the faults; and 60 kg with the estimate off, where z sinks and a safety function (following
// error, on this scenario) stops the device (docs/control_law.md#the-payload-online).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "experiments_internal.hpp"
#include "iad/sim/faults.hpp"
#include "iad/sim/operators.hpp"
#include "iad/sim/scenario.hpp"

namespace iad::experiments {

Expected<Result> run_payload(const Context& ctx) {
  if (!ctx.config.simulation) {
    return unexpected(ErrorCode::InvalidArgument, "payload: the config has no simulation section");
  }
  const sim::SimParams& sp = *ctx.config.simulation;
  auto op = sim::PickPlace::create(sp.operators.pick_place, Vec<3>::Ones(), Vec<3>::Ones(),
                                   ctx.config.controller.period);
  if (!op) return unexpected(op.error());
  const double attach = op->hold_start() + 0.5;  // during the hold at the point
  const double lift = op->hold_end();            // z starts to move
  Result r;
  const double kgs[] = {20.0, 60.0, 113.0};
  std::vector<std::vector<double>> estimate, z;
  std::vector<double> time;
  double hand_60 = std::nan("");
  std::vector<double> hand60;
  // the operator's mean |f_z| from the attach to the end: with the estimate off, the hand holds
  // what the model does not know (or a safety function stops the device)
  const auto hand_z = [&](const sim::Recording& rec) {
    const auto& f = *rec.column("z_operator_force");
    const auto k0 = static_cast<std::size_t>(std::llround(attach / rec.period));
    double sum = 0.0;
    for (std::size_t k = k0; k < f.size(); ++k)
      sum += std::fabs(f[k]);
    return f.size() > k0 ? sum / static_cast<double>(f.size() - k0) : std::nan("");
  };
  // the faults latched in a run: the OR of the log's bits
  const auto faults_of = [](const sim::Recording& rec) {
    std::uint32_t bits = 0;
    for (double b : *rec.column("faults_latched"))
      bits |= static_cast<std::uint32_t>(b);
    return static_cast<double>(bits);
  };
  const auto run = [&](double kg, bool on) -> Expected<sim::Recording> {
    sim::RunOptions o;
    o.scenario = "pick-place";
    o.seed = ctx.seed;
    o.engine = ctx.engine;
    auto e = sim::parse_fault("payload-add@" + std::to_string(attach) + "=" + std::to_string(kg));
    if (!e) return unexpected(e.error());
    o.faults.push_back(*e);
    ControllerParams<4> cp = ctx.config.controller;
    cp.payload_estimation.enabled = on;
    return sim::run_scenario(sp, cp, o);
  };
  for (double kg : kgs) {
    auto rec = run(kg, true);
    if (!rec) return unexpected(rec.error());
    const auto& t = *rec->column("time");
    const auto& zd = *rec->column("z_drive_position");
    const auto& est = *rec->column("payload_estimate");
    const double period = rec->period;
    const auto at = [&](double s) {
      return std::min(t.size() - 1, static_cast<std::size_t>(std::llround(s / period)));
    };
    // z's motion when it was attached: until the lift
    double moved = 0.0;
    for (std::size_t k = at(attach); k < at(lift); ++k)
      moved = std::max(moved, std::fabs(zd[k] - zd[at(attach)]));
    const double tolerance = std::max(0.05 * kg, 3.0);
    double worst = 0.0;
    for (std::size_t k = at(lift + 2.0); k < est.size(); ++k)
      worst = std::max(worst, std::fabs(est[k] - kg));
    double within = std::nan("");  // from here on within the tolerance (NaN: not at the end)
    for (std::size_t k = est.size(); k-- > at(lift);) {
      if (std::fabs(est[k] - kg) > tolerance) break;
      within = t[k];
    }
    const double faults = faults_of(*rec);
    const std::string key = std::to_string(static_cast<int>(kg)) + "kg.";
    r.metrics.set(key + "attach_motion_mm", 1e3 * moved);
    r.metrics.set(key + "error_after_2s", worst);
    r.metrics.set(key + "tolerance", tolerance);
    r.metrics.set(key + "within_after_lift_s", within - lift);
    r.metrics.set(key + "estimate_at_lift", est[at(lift)]);
    r.metrics.set(key + "faults_latched", faults);
    if (kg == 60.0) hand_60 = hand_z(*rec);
    if (time.empty()) time = t;
    if (kg == 60.0) hand60 = *rec->column("z_operator_force");
    estimate.push_back(est);
    std::vector<double> zr(zd.size());
    for (std::size_t k = 0; k < zd.size(); ++k)
      zr[k] = 1e3 * (zd[k] - zd.front());
    z.push_back(std::move(zr));
  }
  // the same 60 kg with the estimate off: the standstill function's stop
  auto off = run(60.0, false);
  if (!off) return unexpected(off.error());
  r.metrics.set("off.60kg.faults_latched", faults_of(*off));
  r.metrics.set("off.60kg.hand_z_mean", hand_z(*off));
  r.metrics.set("60kg.hand_z_mean", hand_60);
  const auto& zoff = *off->column("z_drive_position");

  io::LogTable table("payload", {"time", "est_20", "est_60", "est_113", "z_20", "z_60", "z_113",
                                 "z_off_60", "hand_z_60", "hand_z_off_60"});
  const auto& hoff = *off->column("z_operator_force");
  for (std::size_t k = 0; k < time.size() && k < zoff.size(); k += 5) {
    const double row[] = {time[k],   estimate[0][k], estimate[1][k], estimate[2][k],
                          z[0][k],   z[1][k],        z[2][k],        1e3 * (zoff[k] - zoff[0]),
                          hand60[k], hoff[k]};
    table.add_row(row);
  }
  r.series.emplace_back("payload", std::move(table));
  r.notes.push_back(
      "Not in the paper. The pick-place scenario (operators.pick_place): the payload is attached "
      "at " +
      format_number(attach) + " s, during the hold at the point; z is lifted from " +
      format_number(lift) +
      " s. attach_motion_mm: z's largest motion from the attach to the lift; error_after_2s: the "
      "estimate's worst error from 2 s after the lift to the end; within_after_lift_s: from the "
      "lift until the estimate stays within its tolerance (5 % or 3 kg); hand_z_mean: the "
      "operator's mean |f_z| from the attach to the end, with the estimate and without it "
      "(off.60kg: controller.payload_estimation off, the hand holds what the model does not "
      "know).");
  return r;
}

}  // namespace iad::experiments
