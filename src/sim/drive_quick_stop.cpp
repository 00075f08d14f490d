#include "iad/sim/drive_quick_stop.hpp"

#include <cmath>
#include <limits>

#include "iad/core/validation.hpp"

namespace iad::sim {

DriveQuickStop::DriveQuickStop(const Params& p) : params_(p) {
  gain_ = p.mass / p.force_constant * p.velocity_bandwidth;
  window_ = p.position_bandwidth > 0.0 ? p.force_constant * p.current_max /
                                             (p.mass * p.velocity_bandwidth * p.position_bandwidth)
                                       : std::numeric_limits<double>::infinity();
}

Expected<DriveQuickStop> DriveQuickStop::create(const Params& params) {
  Validator v;
  v.positive("deceleration", params.deceleration);
  v.positive("mass", params.mass);
  v.positive("force_constant", params.force_constant);
  v.positive("current_max", params.current_max);
  v.positive("period", params.period);
  v.positive("velocity_bandwidth", params.velocity_bandwidth);
  v.non_negative("position_bandwidth", params.position_bandwidth);
  v.non_negative("integral_bandwidth", params.integral_bandwidth);
  if (!v.ok()) return unexpected(v.to_error("drive quick stop"));
  return DriveQuickStop(params);
}

typename DriveQuickStop::Output DriveQuickStop::step(const Input& in) noexcept {
  Output out;
  const double x = std::isfinite(in.position) ? in.position : x_r_;
  const double v = std::isfinite(in.velocity) ? in.velocity : 0.0;
  if (!in.engage) {
    active_ = false;
    return out;
  }
  if (!active_) {  // entry: from the state the drive has, without a step in its current
    active_ = true;
    v_r_ = v;
    x_r_ = x;
    integral_ = std::isfinite(in.current) ? in.current : 0.0;
  }
  const Params& p = params_;
  const double imax = p.current_max;
  // the cascade: position (P) into velocity (PI)
  const double e_v = v_r_ + p.position_bandwidth * (x_r_ - x) - v;
  const double u = integral_ + gain_ * e_v;
  out.current = u > imax ? imax : (u < -imax ? -imax : u);
  const bool wound = (u > imax && e_v > 0.0) || (u < -imax && e_v < 0.0);
  if (!wound) integral_ += gain_ * p.integral_bandwidth * p.period * e_v;
  // the ramp to rest, and the position it plans, never farther than e from the axis
  const double dv = p.deceleration * p.period;
  const double v_next = std::fabs(v_r_) <= dv ? 0.0 : v_r_ - (v_r_ > 0.0 ? dv : -dv);
  x_r_ += 0.5 * p.period * (v_r_ + v_next);
  v_r_ = v_next;
  if (x_r_ > x + window_) x_r_ = x + window_;
  if (x_r_ < x - window_) x_r_ = x - window_;
  out.active = true;
  out.holding = v_r_ == 0.0;
  return out;
}

}  // namespace iad::sim
