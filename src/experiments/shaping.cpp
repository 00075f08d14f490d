#include "iad/experiments/shaping.hpp"

#include "iad/sim/ideal_device.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace iad::experiments {

Expected<ShapingSeries> run_shaping(const ControllerParams<4>& params, const ShapingInput& in) {
  if (in.axis < 0 || in.axis >= 4)
    return unexpected(ErrorCode::InvalidArgument, "axis out of range");
  if (!(in.seconds > 0.0) || !(in.frequency >= 0.0) || !std::isfinite(in.amplitude)) {
    return unexpected(ErrorCode::InvalidArgument,
                      "shaping input: bad amplitude, frequency or duration");
  }
  // the shaping chain alone (paper Figs 5 and 6): its force from the first period, no tare
  ControllerParams<4> p = params;
  p.force.tare_samples = 0;
  auto controller = Controller<4>::create(p);
  if (!controller) return unexpected(controller.error());
  const double T = params.period;
  const auto n = static_cast<std::size_t>(std::llround(in.seconds / T)) + 1;
  ShapingSeries s;
  for (auto* v : {&s.time, &s.force, &s.velocity_desired, &s.acceleration_desired, &s.jerk}) {
    v->reserve(n);
  }
  std::mt19937_64 rng(in.seed);
  std::normal_distribution<double> noise(0.0, in.noise_sigma > 0.0 ? in.noise_sigma : 1.0);
  // the ideal device is where the reference is, moving as the reference moves
  sim::IdealDevice<4> device(T, Vec<4>::Zero(), sim::IdealVelocity::Planned);
  double a_prev = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = device.frame().time;
    Vec<4> force = Vec<4>::Zero();
    force[in.axis] = in.amplitude * std::sin(2.0 * std::numbers::pi * in.frequency * t);
    if (in.noise_sigma > 0.0) force[in.axis] += noise(rng);
    device.apply_operator_force(force);
    const CommandFrame<4> c = controller->step(device.read());
    const double v = c.velocity_desired[in.axis];
    const double a = c.acceleration_desired[in.axis];
    const double j = k == 0 ? 0.0 : (a - a_prev) / T;
    a_prev = a;
    s.time.push_back(t);
    s.force.push_back(force[in.axis]);
    s.velocity_desired.push_back(v);
    s.acceleration_desired.push_back(a);
    s.jerk.push_back(j);
    s.jerk_max = std::max(s.jerk_max, std::fabs(j));
    s.velocity_max = std::max(s.velocity_max, std::fabs(v));
    s.acceleration_max = std::max(s.acceleration_max, std::fabs(a));
    device.write(c);
    device.advance();
  }
  return s;
}

}  // namespace iad::experiments
