#include "iad/sim/operators.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace iad::sim {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// index of the period that starts at t (t = k T up to rounding)
std::size_t period_index(double t, double period) noexcept {
  if (!(t > 0.0)) return 0;
  return static_cast<std::size_t>(std::llround(t / period));
}

void range(Validator& v, const char* lo_key, double lo, double hi, double min, double max) {
  v.in_range(lo_key, lo, min, max);
  v.check(
      lo <= hi, lo_key,
      "must be <= the range's maximum " + format_number(hi) + " (got " + format_number(lo) + ")");
  (void)max;
}

}  // namespace

// ------------------------------------------------------------------------------------------
void SineForceParams::validate(Validator& v) const {
  v.in_range("amplitude", amplitude, 0.0, 1000.0);
  v.in_range("frequency_hz", frequency_hz, 0.0, 50.0);
  v.finite("phase", phase);
}

Expected<SineForce> SineForce::create(const SineForceParams& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("sine force"));
  return SineForce(params);
}

Vec<4> SineForce::force(const PlantState& s) noexcept {
  Vec<4> f;
  for (int i = 0; i < 4; ++i) {
    f[i] = params_.amplitude[i] *
           std::sin(kTwoPi * params_.frequency_hz[i] * s.time + params_.phase[i]);
  }
  return f;
}

// ------------------------------------------------------------------------------------------
void RotatingForceParams::validate(Validator& v) const {
  v.in_range("amplitude", amplitude, 0.0, 500.0);
  v.in_range("period", period, 0.2, 60.0);
  v.in_range("ramp_time", ramp_time, 0.0, 60.0);
}

Expected<RotatingForce> RotatingForce::create(const RotatingForceParams& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("rotating force"));
  return RotatingForce(params);
}

Vec<4> RotatingForce::force(const PlantState& s) noexcept {
  const double t = s.time;
  const double w = params_.ramp_time > 0.0 ? std::min(1.0, t / params_.ramp_time) : 1.0;
  const double phi = kTwoPi * t / params_.period;
  const double a = params_.amplitude * w;
  return Vec<4>(a * std::cos(phi), (params_.clockwise ? -a : a) * std::sin(phi), 0.0, 0.0);
}

// ------------------------------------------------------------------------------------------
void PickPlaceParams::validate(Validator& v) const {
  v.in_range("x", x, -3.0, 3.0);
  v.in_range("y", y, -3.0, 3.0);
  v.in_range("lift", lift, 0.0, 0.5);
  v.check(speed > 0.0 && speed <= 2.0, "speed",
          "must be in (0, 2] (got " + format_number(speed) + ")");
  v.in_range("hold", hold, 0.0, 60.0);
  v.in_range("stiffness", stiffness, 0.0, 1e4);
  v.in_range("damping", damping, 0.0, 1e4);
}

Expected<PickPlace> PickPlace::create(const PickPlaceParams& params, const Vec<3>& mass,
                                      const Vec<3>& damping, double period) {
  Validator v;
  params.validate(v);
  v.positive("period", period);
  v.non_negative("mass", mass);
  v.non_negative("damping", damping);
  if (!v.ok()) return unexpected(v.to_error("pick-place operator"));
  return PickPlace(params, mass, damping, period);
}

PickPlace::PickPlace(const PickPlaceParams& p, const Vec<3>& mass, const Vec<3>& damping,
                     double period)
    : params_(p), mass_(mass), damping_(damping), period_(period) {
  // the legs: from a to b with minimum-jerk timing over max(1 s, length / speed)
  Vec<3> at = Vec<3>::Zero();
  const auto hold = [&](double seconds) {
    const auto n = static_cast<std::size_t>(std::llround(seconds / period));
    for (std::size_t k = 0; k < n; ++k) {
      position_.push_back(at);
      velocity_.push_back(Vec<3>::Zero());
      acceleration_.push_back(Vec<3>::Zero());
    }
  };
  const auto leg = [&](const Vec<3>& to) {
    const Vec<3> d = to - at;
    const double time = std::max(1.0, d.norm() / p.speed);
    const auto n = static_cast<std::size_t>(std::llround(time / period));
    for (std::size_t k = 0; k < n; ++k) {
      const double tau = static_cast<double>(k) / static_cast<double>(n);
      position_.push_back(at + minimum_jerk(tau) * d);
      velocity_.push_back(minimum_jerk_rate(tau) / time * d);
      acceleration_.push_back(minimum_jerk_curvature(tau) / (time * time) * d);
    }
    at = to;
  };
  const Vec<3> point(p.x, p.y, 0.0), lifted(p.x, p.y, p.lift), back(0.0, 0.0, p.lift);
  hold(0.5);
  leg(point);
  hold_start_ = static_cast<double>(position_.size()) * period;
  hold(p.hold);
  leg(lifted);
  leg(back);
  leg(Vec<3>::Zero());
  hold(p.hold);
}

Vec<4> PickPlace::force(const PlantState& s) noexcept {
  Vec<3> x, v;
  for (int i = 0; i < 3; ++i) {
    x[i] = s.axes[static_cast<std::size_t>(i)].structure_position;
    v[i] = s.axes[static_cast<std::size_t>(i)].structure_velocity;
  }
  if (!started_) {
    started_ = true;
    origin_ = x;
  }
  const std::size_t k = std::min(period_index(s.time, period_), position_.size() - 1);
  intended_ = position_[k];
  const Vec<3> e = origin_ + intended_ - x;
  const Vec<3> e_rate = velocity_[k] - v;
  const Vec<3> f = mass_.cwiseProduct(acceleration_[k]) + damping_.cwiseProduct(velocity_[k]) +
                   params_.stiffness * e + params_.damping * e_rate;
  return Vec<4>(f[0], f[1], f[2], 0.0);
}

// ------------------------------------------------------------------------------------------
Expected<ReplayForce> ReplayForce::create(std::vector<Vec<4>> samples, double period) {
  if (!(period > 0.0)) {
    return unexpected(ErrorCode::InvalidArgument,
                      "replay force: period must be > 0 (got " + format_number(period) + ")");
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (!all_finite(samples[k])) {
      return unexpected(ErrorCode::InvalidArgument,
                        "replay force: sample " + std::to_string(k) + " is not finite");
    }
  }
  return ReplayForce(std::move(samples), period);
}

Vec<4> ReplayForce::force(const PlantState& s) noexcept {
  const std::size_t k = period_index(s.time, period_);
  return k < samples_.size() ? samples_[k] : Vec<4>::Zero();
}

// ------------------------------------------------------------------------------------------
double minimum_jerk(double tau) noexcept {
  const double t = clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

double minimum_jerk_rate(double tau) noexcept {
  const double t = clamp(tau, 0.0, 1.0);
  return 30.0 * t * t * (1.0 - t) * (1.0 - t);
}

double minimum_jerk_curvature(double tau) noexcept {
  const double t = clamp(tau, 0.0, 1.0);
  return 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t);
}

Expected<IntendedMotion> polyline_motion(const std::vector<Point2>& vertices, double speed,
                                         double min_segment_time, double hold, double period) {
  Validator v;
  v.check(vertices.size() >= 2, "vertices", "needs at least 2 vertices");
  v.check(speed > 0.0 && std::isfinite(speed), "speed", "must be > 0");
  v.check(min_segment_time > 0.0 && std::isfinite(min_segment_time), "min_segment_time",
          "must be > 0");
  v.check(hold >= 0.0 && std::isfinite(hold), "hold", "must be >= 0");
  v.check(period > 0.0, "period", "must be > 0");
  for (const Point2& p : vertices)
    v.check(p.allFinite(), "vertices", "must be finite");
  if (!v.ok()) return unexpected(v.to_error("polyline motion"));

  IntendedMotion m;
  m.period = period;
  for (std::size_t s = 0; s + 1 < vertices.size(); ++s) {
    const Point2 a = vertices[s] - vertices[0];
    const Point2 d = vertices[s + 1] - vertices[s];
    const double length = d.norm();
    const double duration = std::max(min_segment_time, length / speed);
    const auto n = static_cast<std::size_t>(std::ceil(duration / period));
    for (std::size_t k = 0; k < n; ++k) {
      const double tau = static_cast<double>(k) * period / duration;
      m.position.push_back(a + minimum_jerk(tau) * d);
      m.velocity.push_back(minimum_jerk_rate(tau) / duration * d);
      m.acceleration.push_back(minimum_jerk_curvature(tau) / (duration * duration) * d);
    }
  }
  const Point2 end = vertices.back() - vertices[0];
  const auto n_hold = static_cast<std::size_t>(std::ceil(hold / period)) + 1;
  for (std::size_t k = 0; k < n_hold; ++k) {
    m.position.push_back(end);
    m.velocity.push_back(Point2::Zero());
    m.acceleration.push_back(Point2::Zero());
  }
  return m;
}

Expected<IntendedMotion> circle_motion(double radius, double revolution_period, int revolutions,
                                       double spin, double hold, double period) {
  Validator v;
  v.check(radius > 0.0 && std::isfinite(radius), "radius", "must be > 0");
  v.check(revolution_period > 0.0 && std::isfinite(revolution_period), "revolution_period",
          "must be > 0");
  v.check(revolutions >= 1, "revolutions", "must be >= 1");
  v.check(spin >= 0.0 && std::isfinite(spin), "spin", "must be >= 0");
  v.check(hold >= 0.0 && std::isfinite(hold), "hold", "must be >= 0");
  v.check(period > 0.0, "period", "must be > 0");
  if (!v.ok()) return unexpected(v.to_error("circle motion"));

  // φ(t): ω_0 ramped by s(t / spin) up and down; each ramp covers ω_0 spin / 2 of angle
  const double w0 = kTwoPi / revolution_period;
  const double total_angle = kTwoPi * revolutions;
  const double total_time = total_angle / w0 + spin;
  // ∫_0^τ s = τ⁴ (2.5 − 3τ + τ²)
  auto ramp_angle = [&](double t) {
    if (spin <= 0.0) return w0 * t;
    const double tau = std::min(t / spin, 1.0);
    const double inner = tau * tau * tau * tau * (2.5 + tau * (-3.0 + tau));
    return w0 * (spin * inner + std::max(0.0, t - spin));
  };
  auto ramp_rate = [&](double t) {
    if (spin <= 0.0) return w0;
    return w0 * minimum_jerk(t / spin);
  };
  auto ramp_accel = [&](double t) {
    if (spin <= 0.0 || t >= spin) return 0.0;
    return w0 * minimum_jerk_rate(t / spin) / spin;
  };

  IntendedMotion m;
  m.period = period;
  const Point2 centre(-radius, 0.0);
  const auto n = static_cast<std::size_t>(std::ceil(total_time / period));
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * period;
    double phi, rate, accel;
    if (t <= 0.5 * total_time) {
      phi = ramp_angle(t);
      rate = ramp_rate(t);
      accel = ramp_accel(t);
    } else {
      phi = total_angle - ramp_angle(total_time - t);
      rate = ramp_rate(total_time - t);
      accel = -ramp_accel(total_time - t);
    }
    // radial and tangential unit vectors; p̈ = r φ̈ t̂ − r φ̇² r̂
    const Point2 radial(std::cos(phi), std::sin(phi));
    const Point2 tangent(-std::sin(phi), std::cos(phi));
    m.position.push_back(centre + radius * radial);
    m.velocity.push_back(radius * rate * tangent);
    m.acceleration.push_back(radius * (accel * tangent - rate * rate * radial));
  }
  const auto n_hold = static_cast<std::size_t>(std::ceil(hold / period)) + 1;
  for (std::size_t k = 0; k < n_hold; ++k) {
    m.position.push_back(Point2::Zero());
    m.velocity.push_back(Point2::Zero());
    m.acceleration.push_back(Point2::Zero());
  }
  return m;
}

std::vector<Point2> maze_centreline() {
  // serpentine of lanes 1.5 cm apart in a 7 cm x 6 cm field [cm]
  const double cm = 0.01;
  const double pts[][2] = {{0, 0}, {6, 0},   {6, 1.5}, {1, 1.5}, {1, 3},
                           {6, 3}, {6, 4.5}, {1, 4.5}, {1, 6},   {7, 6}};
  std::vector<Point2> out;
  for (const auto& p : pts)
    out.emplace_back(p[0] * cm, p[1] * cm);
  return out;
}

namespace {

// q inside the rectangle of half-width h around segment a-b, extended by h past both ends
bool in_segment_corridor(const Point2& a, const Point2& b, double h, const Point2& q) noexcept {
  const Point2 d = b - a;
  const double length = d.norm();
  if (!(length > 0.0)) return (q - a).lpNorm<Eigen::Infinity>() <= h;
  const Point2 u = d / length;
  const Point2 r = q - a;
  const double along = r.dot(u);
  const double across = r[0] * u[1] - r[1] * u[0];
  return along >= -h && along <= length + h && std::fabs(across) <= h;
}

}  // namespace

double length_outside_corridor(const std::vector<Point2>& centreline, double width,
                               std::span<const double> x, std::span<const double> y) {
  const std::size_t segments = centreline.size() < 2 ? 0 : centreline.size() - 1;
  const std::size_t n = std::min(x.size(), y.size());
  if (segments == 0 || n < 2) return 0.0;
  const double h = 0.5 * width;
  auto inside = [&](std::size_t i, const Point2& q) {
    return i < segments && in_segment_corridor(centreline[i], centreline[i + 1], h, q);
  };
  std::size_t on = 0;  // the segment the pen is on
  double outside = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    const Point2 a(x[k - 1], y[k - 1]), b(x[k], y[k]);
    const Point2 mid = 0.5 * (a + b);
    while (inside(on + 1, mid))
      ++on;
    const bool in = inside(on, mid) || (on > 0 && inside(on - 1, mid));
    if (!in) outside += (b - a).norm();
  }
  return outside;
}

// ------------------------------------------------------------------------------------------
void SubjectParams::validate(Validator& v) const {
  v.in_range("stiffness", stiffness, 0.0, 5000.0);
  v.in_range("damping", damping, 0.0, 1000.0);
  v.in_range("mass", mass, 0.0, 20.0);
  v.in_range("delay", delay, 0.0, 1.0);
  v.in_range("correction_stiffness", correction_stiffness, 0.0, 5000.0);
  v.in_range("correction_damping", correction_damping, 0.0, 1000.0);
  v.in_range("feedforward", feedforward, 0.0, 1.5);
  v.in_range("noise", noise, 0.0, 50.0);
  v.check(noise_bandwidth_hz > 0.0 && noise_bandwidth_hz <= 100.0, "noise_bandwidth_hz",
          "must be in (0, 100] (got " + format_number(noise_bandwidth_hz) + ")");
  v.check(speed > 0.0 && speed <= 2.0, "speed",
          "must be in (0, 2] (got " + format_number(speed) + ")");
}

void HumanParams::validate(Validator& v) const {
  range(v, "stiffness_min", stiffness_min, stiffness_max, 1.0, 5000.0);
  v.in_range("stiffness_max", stiffness_max, 1.0, 5000.0);
  range(v, "damping_min", damping_min, damping_max, 0.0, 1000.0);
  v.in_range("damping_max", damping_max, 0.0, 1000.0);
  range(v, "mass_min", mass_min, mass_max, 0.0, 20.0);
  v.in_range("mass_max", mass_max, 0.0, 20.0);
  range(v, "delay_min", delay_min, delay_max, 0.0, 1.0);
  v.in_range("delay_max", delay_max, 0.0, 1.0);
  range(v, "correction_min", correction_min, correction_max, 0.0, 1.0);
  v.in_range("correction_max", correction_max, 0.0, 1.0);
  range(v, "correction_damping_min", correction_damping_min, correction_damping_max, 0.0, 1000.0);
  v.in_range("correction_damping_max", correction_damping_max, 0.0, 1000.0);
  range(v, "feedforward_min", feedforward_min, feedforward_max, 0.0, 1.5);
  v.in_range("feedforward_max", feedforward_max, 0.0, 1.5);

  range(v, "noise_min", noise_min, noise_max, 0.0, 50.0);
  v.in_range("noise_max", noise_max, 0.0, 50.0);
  range(v, "speed_min", speed_min, speed_max, 1e-3, 2.0);
  v.in_range("speed_max", speed_max, 1e-3, 2.0);
  v.check(noise_bandwidth_hz > 0.0 && noise_bandwidth_hz <= 100.0, "noise_bandwidth_hz",
          "must be in (0, 100] (got " + format_number(noise_bandwidth_hz) + ")");
  v.check(min_segment_time > 0.0 && min_segment_time <= 10.0, "min_segment_time",
          "must be in (0, 10] (got " + format_number(min_segment_time) + ")");
  v.check(circle_radius > 0.0 && circle_radius <= 2.0, "circle_radius",
          "must be in (0, 2] (got " + format_number(circle_radius) + ")");
  v.in_range("circle_period", circle_period, 0.5, 60.0);
  v.check(circle_revolutions >= 1 && circle_revolutions <= 100, "circle_revolutions",
          "must be in [1, 100] (got " + std::to_string(circle_revolutions) + ")");
  v.in_range("circle_spin", circle_spin, 0.0, 10.0);
  v.in_range("hold", hold, 0.0, 60.0);
}

SubjectParams draw_subject(const HumanParams& p, int index) noexcept {
  Rng rng(Rng::derive(p.subject_seed, static_cast<std::uint64_t>(index < 0 ? 0 : index)));
  SubjectParams s;
  s.stiffness = rng.uniform(p.stiffness_min, p.stiffness_max);
  s.damping = rng.uniform(p.damping_min, p.damping_max);
  s.delay = rng.uniform(p.delay_min, p.delay_max);
  s.noise = rng.uniform(p.noise_min, p.noise_max);
  s.speed = rng.uniform(p.speed_min, p.speed_max);
  // drawn after the original five, so those stay the same person's
  s.mass = rng.uniform(p.mass_min, p.mass_max);
  const double g = rng.uniform(p.correction_min, p.correction_max);
  s.correction_stiffness = g * s.stiffness;
  s.correction_damping = rng.uniform(p.correction_damping_min, p.correction_damping_max);
  s.feedforward = rng.uniform(p.feedforward_min, p.feedforward_max);
  s.noise_bandwidth_hz = p.noise_bandwidth_hz;
  return s;
}

PathFollowingHuman::PathFollowingHuman(const SubjectParams& s, IntendedMotion m,
                                       const LearnedLoad& load, std::uint64_t seed)
    : subject_(s), motion_(std::move(m)), load_(load), rng_(Rng::derive(seed, 2)) {
  const auto delay_periods = static_cast<std::size_t>(std::llround(s.delay / motion_.period));
  past_error_.assign(delay_periods + 1, Point2::Zero());
  past_error_rate_.assign(delay_periods + 1, Point2::Zero());
  // first-order noise filter with stationary standard deviation σ_h
  noise_pole_ = std::exp(-kTwoPi * s.noise_bandwidth_hz * motion_.period);
  noise_gain_ = s.noise * std::sqrt(1.0 - noise_pole_ * noise_pole_);
}

Expected<PathFollowingHuman> PathFollowingHuman::create(const SubjectParams& subject,
                                                        IntendedMotion motion,
                                                        const LearnedLoad& load,
                                                        std::uint64_t noise_seed) {
  Validator v;
  subject.validate(v);
  v.check(motion.period > 0.0, "motion.period", "must be > 0");
  v.check(!motion.position.empty() && motion.position.size() == motion.velocity.size() &&
              motion.position.size() == motion.acceleration.size(),
          "motion", "needs as many velocities and accelerations as positions, at least one");
  v.check(load.mass.allFinite() && (load.mass.array() >= 0.0).all(), "load.mass",
          "must be finite and >= 0");
  v.check(load.damping.allFinite() && (load.damping.array() >= 0.0).all(), "load.damping",
          "must be finite and >= 0");
  if (!v.ok()) return unexpected(v.to_error("path-following human"));
  return PathFollowingHuman(subject, std::move(motion), load, noise_seed);
}

Vec<4> PathFollowingHuman::force(const PlantState& s) noexcept {
  const Point2 p(s.axes[0].structure_position, s.axes[1].structure_position);
  const Point2 v(s.axes[0].structure_velocity, s.axes[1].structure_velocity);
  if (!started_) {
    started_ = true;
    origin_ = p;
    last_time_ = s.time;
    last_velocity_ = v;
  }

  // the handle's acceleration: backward difference of its velocity since the last call
  const double dt = s.time - last_time_;
  if (dt > 0.0) acceleration_ = (v - last_velocity_) / dt;
  last_time_ = s.time;
  last_velocity_ = v;

  // intended point along the path, and the error to the true handle state
  const std::size_t last = motion_.position.size() - 1;
  const std::size_t k = std::min(period_index(s.time, motion_.period), last);
  intended_ = origin_ + motion_.position[k];
  const Point2& v_int = motion_.velocity[k];
  const Point2& a_int = motion_.acceleration[k];
  const Point2 e = intended_ - p;
  const Point2 e_rate = v_int - v;

  // perception delay: the error τ_h ago (the oldest entry of the ring)
  const std::size_t size = past_error_.size();
  past_error_[head_] = e;
  past_error_rate_[head_] = e_rate;
  const std::size_t oldest = (head_ + 1) % size;
  const Point2 e_seen = past_error_[oldest];
  const Point2 e_rate_seen = past_error_rate_[oldest];
  head_ = oldest;

  // neuromotor noise, low-passed white noise
  for (int i = 0; i < 2; ++i)
    noise_[i] = noise_pole_ * noise_[i] + noise_gain_ * rng_.normal();

  const SubjectParams& h = subject_;
  // learned feed-forward of the load's dynamics along the intended motion
  const Point2 feedforward =
      h.feedforward * (load_.mass.cwiseProduct(a_int) + load_.damping.cwiseProduct(v_int));
  // the arm, without delay: its mass dragged by the handle, intrinsic damping and stiffness
  const Point2 arm = h.mass * (a_int - acceleration_) + h.damping * e_rate + h.stiffness * e;
  // the delayed voluntary correction of the perceived error
  const Point2 correction = h.correction_stiffness * e_seen + h.correction_damping * e_rate_seen;
  const Point2 f = feedforward + arm + correction + noise_;
  return Vec<4>(f[0], f[1], 0.0, 0.0);
}

}  // namespace iad::sim
