#include "tasks.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

namespace iad::experiments {
namespace {

/// Distance from p to the polyline.
double distance_to(const std::vector<sim::Point2>& line, const sim::Point2& p) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const sim::Point2 d = line[i + 1] - line[i];
    const double l2 = d.squaredNorm();
    const double s = l2 > 0.0 ? std::clamp((p - line[i]).dot(d) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (line[i] + s * d)).norm());
  }
  return best;
}

/// ∫ |(f_x, f_y)| dt over samples [begin, end) (rectangle rule at the period).
double effort(std::span<const double> fx, std::span<const double> fy, std::size_t begin,
              std::size_t end, double period) {
  double e = 0.0;
  for (std::size_t k = begin; k < end && k < fx.size(); ++k)
    e += std::hypot(fx[k], fy[k]) * period;
  return e;
}

}  // namespace

Expected<MazeRun> maze_run(const Context& ctx, std::string_view experiment, SimRun run) {
  run.scenario = "maze";
  auto rec = simulate(ctx, experiment, run);
  if (!rec) return unexpected(rec.error());
  auto t = column(*rec, "time");
  auto px = column(*rec, "x_structure_position");
  auto py = column(*rec, "y_structure_position");
  auto vx = column(*rec, "x_structure_velocity");
  auto vy = column(*rec, "y_structure_velocity");
  auto fx = column(*rec, "x_operator_force");
  auto fy = column(*rec, "y_operator_force");
  if (!t || !px || !py || !vx || !vy || !fx || !fy) {
    return unexpected(ErrorCode::RunFailed, std::string(experiment) + ": maze columns");
  }
  const auto line = sim::maze_centreline();
  const double half = 0.5 * sim::kMazeCorridorWidth;
  MazeRun m;
  const std::size_t n = t->size();
  m.time.assign(t->begin(), t->end());
  m.x.resize(n);
  m.y.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    m.x[k] = (*px)[k] - (*px)[0];
    m.y[k] = (*py)[k] - (*py)[0];
  }
  // completion: the pen first within half a corridor of the end of the maze
  m.completion = m.time.back();
  const sim::Point2 end = line.back();
  for (std::size_t k = 0; k < n; ++k) {
    if ((sim::Point2(m.x[k], m.y[k]) - end).norm() <= half) {
      m.completion = m.time[k];
      break;
    }
  }
  // overshoot: the paper's, the length of the path outside the corridor, up to completion
  std::size_t done = 0;
  while (done < n && m.time[done] <= m.completion)
    ++done;
  m.overshoot = sim::length_outside_corridor(
      line, sim::kMazeCorridorWidth, std::span(m.x).first(done), std::span(m.y).first(done));
  for (std::size_t k = 1; k < done; ++k) {
    const sim::Point2 a(m.x[k - 1], m.y[k - 1]), b(m.x[k], m.y[k]);
    m.deviation_max = std::max(m.deviation_max, distance_to(line, 0.5 * (a + b)));
  }
  // the operator's effort and the peak speed, up to completion
  m.effort = effort(*fx, *fy, 0, done, rec->period);
  for (std::size_t k = 0; k < done; ++k)
    m.peak_speed = std::max(m.peak_speed, std::hypot((*vx)[k], (*vy)[k]));
  return m;
}

Expected<CirclesRun> circles_run(const Context& ctx, std::string_view experiment, const SimRun& run,
                                 double t0, double t1) {
  auto rec = simulate(ctx, experiment, run);
  if (!rec) return unexpected(rec.error());
  auto t = column(*rec, "time");
  auto px = column(*rec, "x_position");
  auto py = column(*rec, "y_position");
  auto fx = column(*rec, "x_operator_force");
  auto fy = column(*rec, "y_operator_force");
  if (!t || !px || !py || !fx || !fy) {
    return unexpected(ErrorCode::RunFailed, std::string(experiment) + ": circles columns");
  }
  CirclesRun c;
  c.time.assign(t->begin(), t->end());
  c.x.assign(px->begin(), px->end());
  c.y.assign(py->begin(), py->end());
  const auto b = static_cast<std::size_t>(std::lround(t0 / rec->period));
  const auto e = std::min(c.x.size(), static_cast<std::size_t>(std::lround(t1 / rec->period)));
  c.ratio = axis_ratio(c.x, c.y, b, e);
  c.effort = effort(*fx, *fy, b, e, rec->period);
  // the radius about the path's centre over the window
  if (e > b) {
    double cx = 0.0, cy = 0.0;
    for (std::size_t k = b; k < e; ++k) {
      cx += c.x[k];
      cy += c.y[k];
    }
    const double m = static_cast<double>(e - b);
    cx /= m;
    cy /= m;
    double r_mean = 0.0;
    for (std::size_t k = b; k < e; ++k)
      r_mean += std::hypot(c.x[k] - cx, c.y[k] - cy) / m;
    double s = 0.0;
    for (std::size_t k = b; k < e; ++k) {
      const double d = std::hypot(c.x[k] - cx, c.y[k] - cy) - r_mean;
      s += d * d / m;
    }
    c.radius_rms = std::sqrt(s);
  }
  return c;
}

}  // namespace iad::experiments
