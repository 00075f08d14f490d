// Paper Figs 4, 5 and 6: the saturation curves and the shaping chain's jerk (ALGORITHMS §12.1-2).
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
/// the paper's Figs 5 and 6 (ALGORITHMS §12.1-12.2).
ControllerParams<4> shaping_params(const Context& ctx) {
  ControllerParams<4> p = ctx.config.controller;
  p.force.deadband.setZero();
  p.force.lowpass_hz.setZero();
  p.force.tare_samples = 0;
  p.force.bias.setZero();
  p.saturation.anti_windup = false;
  p.virtual_limits.enabled = false;
  return p;
}

void add_series(io::LogTable& t, const ShapingSeries& s, std::size_t k, std::vector<double>& row,
                std::size_t at) {
  row[at] = s.velocity_desired[k];
  row[at + 1] = s.acceleration_desired[k];
  row[at + 2] = s.jerk[k];
  (void)t;
}

/// The jerk with force-sensor noise through the configured pre-processing: what a measured
/// run adds to the noise-free figure.
Expected<double> noisy_jerk(ControllerParams<4> p, const ShapingInput& in, double sigma,
                            unsigned seed) {
  auto controller = Controller<4>::create(p);
  if (!controller) return unexpected(controller.error());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  SensorFrame<4> f;
  f.has_velocity = true;
  double a_prev = 0.0, jmax = 0.0;
  const auto n = static_cast<int>(std::lround(in.seconds / p.period)) + 1;
  for (int k = 0; k < n; ++k) {
    f.time = k * p.period;
    f.force.setZero();
    f.force[in.axis] = in.amplitude * std::sin(2.0 * M_PI * in.frequency * f.time) + noise(rng);
    const auto c = controller->step(f);
    const double a = c.acceleration_desired[in.axis];
    if (k > 0) jmax = std::max(jmax, std::fabs(a - a_prev) / p.period);
    a_prev = a;
    f.position = c.position_reference;
    f.velocity = c.velocity_desired + p.period * c.acceleration_desired;
  }
  return jmax;
}

}  // namespace

Expected<Result> run_fig5(const Context& ctx) {
  ControllerParams<4> p = shaping_params(ctx);
  p.acceleration.mode = AccelerationLimitMode::Off;
  const ShapingInput in{0, 70.0, 0.4, 2.5};  // ALGORITHMS §12.1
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
  io::LogTable t("fig5", {"time", "force", "basic_velocity", "basic_acceleration", "basic_jerk",
                          "cubic_velocity", "cubic_acceleration", "cubic_jerk"});
  std::vector<double> row(8);
  for (std::size_t k = 0; k < runs[0].time.size(); ++k) {
    row[0] = runs[0].time[k];
    row[1] = runs[0].force[k];
    add_series(t, runs[1], k, row, 2);
    add_series(t, runs[2], k, row, 5);
    t.add_row(row);
  }
  r.series.emplace_back("fig5", std::move(t));
  r.comparisons.push_back(
      {"jerk_basic", "jerk, basic saturation", "m/s³", 270.0, 0.1,
       "the basic figure is θ a_×/T with θ the sub-sample phase of the "
       "crossing of v_sat, so it depends on the exact force (ALGORITHMS §12.1)"});
  r.comparisons.push_back({"jerk_cubic", "jerk, cubic saturation", "m/s³", 40.0, 0.25,
                           "far from the limit the jerk is about (df/dt)/m: the pure 0.4 Hz sine "
                           "changes at most by 176 N/s, a person's push faster (40 m/s³ needs "
                           "about 1.4 kN/s); force-sensor noise does not explain it "
                           "(jerk_cubic_noisy)"});
  r.notes.push_back(
      "The input is f = 70 sin(2π 0.4 t) N on x (ALGORITHMS §12.1), found to match "
      "the paper's plotted velocity range; the paper does not give its force.");
  return r;
}

Expected<Result> run_fig6(const Context& ctx) {
  ControllerParams<4> p = shaping_params(ctx);
  p.saturation.shape = SaturationShape::None;
  const ShapingInput in{0, 140.0, 0.4, 3.0};  // ALGORITHMS §12.2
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
  io::LogTable t("fig6", {"time", "force", "basic_velocity", "basic_acceleration", "basic_jerk",
                          "smooth_velocity", "smooth_acceleration", "smooth_jerk"});
  std::vector<double> row(8);
  for (std::size_t k = 0; k < runs[0].time.size(); ++k) {
    row[0] = runs[0].time[k];
    row[1] = runs[0].force[k];
    add_series(t, runs[1], k, row, 2);
    add_series(t, runs[2], k, row, 5);
    t.add_row(row);
  }
  r.series.emplace_back("fig6", std::move(t));
  r.comparisons.push_back({"jerk_basic", "jerk, basic acceleration limit", "m/s³", 500.0, 0.1,
                           "the basic jump is (a⁻ − a⁺)/T; a⁺ and a⁻ are fitted to the paper's "
                           "plot (ALGORITHMS §12.2)"});
  r.comparisons.push_back({"jerk_smooth", "jerk, exponential transition (eq. 17)", "m/s³", 30.0,
                           0.15, "γ sets the transition jerk γ(a⁻² − a⁺²)/4 (ALGORITHMS (52))"});
  r.notes.push_back(
      "The input is f = 140 sin(2π 0.4 t) N on x with a⁺ = 2, a⁻ = 3 m/s² and "
      "γ = 25 s/m (ALGORITHMS §12.2); the paper gives neither force nor limits.");
  return r;
}

}  // namespace iad::experiments
