// Paper Figs 4, 5 and 6: the saturation curves and the shaping chain's jerk
// (docs/reproduce.md#fig-5-velocity-saturation, docs/reproduce.md#fig-6-acceleration-limits).
#include <cmath>
#include <random>

#include "experiments_internal.hpp"
#include "iad/core/velocity_saturation.hpp"
#include "iad/experiments/shaping.hpp"

namespace iad::experiments {
namespace {

constexpr SaturationShape kShapes[] = {SaturationShape::None, SaturationShape::Clamp,
                                       SaturationShape::Cubic, SaturationShape::Quintic};
constexpr const char* kShapeNames[] = {"none", "basic", "cubic", "quintic"};

}  // namespace

Expected<Result> run_fig4(const Context& ctx) {
  const double vs = ctx.config.controller.saturation.limit[0];
  const double d = ctx.config.controller.saturation.delta[0];
  io::LogTable t("fig4", {"velocity_in", "none", "basic", "cubic", "quintic"});
  const int n = 2401;
  double row[5];
  for (int k = 0; k < n; ++k) {
    const double v = -1.2 + 2.4 * k / (n - 1);
    row[0] = v;
    for (int s = 0; s < 4; ++s)
      row[s + 1] = shape_velocity(kShapes[s], v, vs, d).value;
    t.add_row(row);
  }
  Result r;
  const double v1 = vs - d / std::sqrt(2.0);
  const double v2 = v1 + (1.0 + 1.0 / std::sqrt(2.0)) * d;
  r.metrics.set("v_sat", vs);
  r.metrics.set("delta", d);
  r.metrics.set("v1", v1);
  r.metrics.set("v2", v2);
  // the curves' properties, measured on a fine grid around the junctions
  for (int s = 2; s < 4; ++s) {
    double vmax = 0.0, slope_jump = 0.0, curvature_jump = 0.0;
    for (double v = 0.0; v <= 1.5; v += 1e-4) {
      vmax = std::max(vmax, shape_velocity(kShapes[s], v, vs, d).value);
    }
    const double h = 1e-6;
    for (double vj : {v1, v2}) {
      const auto lo = shape_velocity(kShapes[s], vj - h, vs, d);
      const auto hi = shape_velocity(kShapes[s], vj + h, vs, d);
      slope_jump = std::max(slope_jump, std::fabs(hi.slope - lo.slope));
      const auto lo2 = shape_velocity(kShapes[s], vj - 2 * h, vs, d);
      const auto hi2 = shape_velocity(kShapes[s], vj + 2 * h, vs, d);
      curvature_jump = std::max(curvature_jump,
                                std::fabs((hi2.slope - hi.slope) / h - (lo.slope - lo2.slope) / h));
    }
    const std::string name = kShapeNames[s];
    r.metrics.set(name + ".max_output", vmax);
    r.metrics.set(name + ".slope_jump", slope_jump);
    r.metrics.set(name + ".curvature_jump", curvature_jump);
  }
  r.comparisons.push_back(
      {"cubic.max_output", "cubic: highest output velocity (v_sat)", "m/s", 0.7, 0.01, ""});
  r.comparisons.push_back(
      {"quintic.max_output", "quintic: highest output velocity (v_sat)", "m/s", 0.7, 0.01, ""});
  r.series.emplace_back("fig4", std::move(t));
  return r;
}

namespace {

/// The shaping chain of the config with the force pre-processing and anti-windup off, as in
/// the paper's Figs 5 and 6 (docs/reproduce.md#how-each-experiment-is-reproduced).
ControllerParams<4> shaping_params(const Context& ctx) {
  ControllerParams<4> p = ctx.config.controller;
  p.force.deadband.setZero();
  p.force.lowpass_hz.setZero();
  p.force.tare_samples = 0;
  p.force.bias.setZero();
  p.saturation.anti_windup = false;
  // the basic curves show on purpose what shaping prevents (jerks of 270 to 500 m/s³, speeds
  // beyond any limit): the jerk cap, the virtual limits and the safety functions are off
  p.virtual_limits.enabled = false;
  p.jerk.jerk_limit.setZero();
  p.safety.enabled = false;
  return p;
}

/// fig5/fig6's CSV: time, force, and v, a, j of the basic run and of the smooth one.
io::LogTable shaping_table(const std::string& name, const ShapingSeries& basic,
                           const std::string& smooth_name, const ShapingSeries& smooth) {
  io::LogTable t(name,
                 {"time", "force", "basic_velocity", "basic_acceleration", "basic_jerk",
                  smooth_name + "_velocity", smooth_name + "_acceleration", smooth_name + "_jerk"});
  for (std::size_t k = 0; k < basic.time.size(); ++k) {
    const double row[] = {basic.time[k],
                          basic.force[k],
                          basic.velocity_desired[k],
                          basic.acceleration_desired[k],
                          basic.jerk[k],
                          smooth.velocity_desired[k],
                          smooth.acceleration_desired[k],
                          smooth.jerk[k]};
    t.add_row(row);
  }
  return t;
}

/// The jerk with force-sensor noise through the configured pre-processing: what a measured
/// run adds to the noise-free figure.
Expected<double> noisy_jerk(const ControllerParams<4>& p, ShapingInput in, double sigma,
                            unsigned seed) {
  in.noise_sigma = sigma;
  in.seed = seed;
  auto run = run_shaping(p, in);
  if (!run) return unexpected(run.error());
  return run->jerk_max;
}

}  // namespace

Expected<Result> run_fig5(const Context& ctx) {
  ControllerParams<4> p = shaping_params(ctx);
  p.acceleration.mode = AccelerationLimitMode::Off;
  const ShapingInput in{0, 70.0, 0.4, 2.5};  // docs/reproduce.md#fig-5-velocity-saturation
  Result r;
  std::vector<ShapingSeries> runs;
  for (int s = 0; s < 4; ++s) {
    p.saturation.shape = kShapes[s];
    auto run = run_shaping(p, in);
    if (!run) return unexpected(run.error());
    r.metrics.set(std::string("jerk_") + kShapeNames[s], run->jerk_max);
    r.metrics.set(std::string("velocity_max_") + kShapeNames[s], run->velocity_max);
    runs.push_back(std::move(*run));
  }
  // with force-sensor noise through the configured pre-processing (dead band, low-pass)
  {
    ControllerParams<4> noisy = p;
    noisy.saturation.shape = SaturationShape::Cubic;
    noisy.force = ctx.config.controller.force;
    auto j = noisy_jerk(noisy, in, 0.4, ctx.seed);
    if (!j) return unexpected(j.error());
    r.metrics.set("jerk_cubic_noisy", *j);
  }
  r.series.emplace_back("fig5", shaping_table("fig5", runs[1], "cubic", runs[2]));
  r.comparisons.push_back({"jerk_basic", "jerk, basic saturation", "m/s³", 270.0, 0.1,
                           "the basic figure is θ a_×/T with θ the sub-sample phase of the "
                           "crossing of v_sat, so it depends on the exact force "
                           "(docs/reproduce.md#fig-5-velocity-saturation)"});
  r.comparisons.push_back({"jerk_cubic", "jerk, cubic saturation", "m/s³", 40.0, 0.25,
                           "far from the limit the jerk is about (df/dt)/m: the pure 0.4 Hz sine "
                           "changes at most by 176 N/s, a person's push faster (40 m/s³ needs "
                           "about 1.4 kN/s); force-sensor noise does not explain it "
                           "(jerk_cubic_noisy)"});
  r.notes.push_back(
      "The input is f = 70 sin(2π 0.4 t) N on x (docs/reproduce.md#fig-5-velocity-saturation), "
      "found to match "
      "the paper's plotted velocity range; the paper does not give its force. The basic curves "
      "show on purpose what shaping prevents: the jerk cap, the virtual limits and the safety "
      "functions are off in this experiment.");
  return r;
}

Expected<Result> run_fig6(const Context& ctx) {
  ControllerParams<4> p = shaping_params(ctx);
  p.saturation.shape = SaturationShape::None;
  const ShapingInput in{0, 140.0, 0.4, 3.0};  // docs/reproduce.md#fig-6-acceleration-limits
  const AccelerationLimitMode modes[] = {AccelerationLimitMode::Off, AccelerationLimitMode::Basic,
                                         AccelerationLimitMode::Smooth};
  const char* names[] = {"none", "basic", "smooth"};
  Result r;
  std::vector<ShapingSeries> runs;
  for (int m = 0; m < 3; ++m) {
    p.acceleration.mode = modes[m];
    auto run = run_shaping(p, in);
    if (!run) return unexpected(run.error());
    r.metrics.set(std::string("jerk_") + names[m], run->jerk_max);
    r.metrics.set(std::string("acceleration_max_") + names[m], run->acceleration_max);
    runs.push_back(std::move(*run));
  }
  {
    ControllerParams<4> noisy = p;
    noisy.acceleration.mode = AccelerationLimitMode::Smooth;
    noisy.force = ctx.config.controller.force;
    auto j = noisy_jerk(noisy, in, 0.4, ctx.seed);
    if (!j) return unexpected(j.error());
    r.metrics.set("jerk_smooth_noisy", *j);
  }
  r.metrics.set("accel", p.acceleration.accel[0]);
  r.metrics.set("decel", p.acceleration.decel[0]);
  r.metrics.set("gamma", p.acceleration.gamma[0]);
  r.series.emplace_back("fig6", shaping_table("fig6", runs[1], "smooth", runs[2]));
  r.comparisons.push_back({"jerk_basic", "jerk, basic acceleration limit", "m/s³", 500.0, 0.1,
                           "the basic jump is (a⁻ − a⁺)/T; a⁺ and a⁻ are fitted to the paper's "
                           "plot (docs/reproduce.md#fig-6-acceleration-limits)"});
  r.comparisons.push_back({"jerk_smooth", "jerk, exponential transition (eq. 17)", "m/s³", 30.0,
                           0.15,
                           "γ sets the transition jerk γ(a⁻² − a⁺²)/4 "
                           "(docs/control_law.md#acceleration-limits (C19))"});
  r.notes.push_back(
      "The input is f = 140 sin(2π 0.4 t) N on x with a⁺ = 2, a⁻ = 3 m/s² and "
      "γ = 25 s/m (docs/reproduce.md#fig-6-acceleration-limits); the paper gives neither force nor "
      "limits. The jerk cap, "
      "the virtual limits and the safety functions are off (without saturation the admittance "
      "runs at 2.3 m/s, beyond any speed limit).");
  return r;
}

}  // namespace iad::experiments
