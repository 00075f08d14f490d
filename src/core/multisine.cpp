#include "iad/core/multisine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace iad {

void MultisineParams::validate(Validator& v) const {
  for (int i = 0; i < 7; ++i) {
    v.positive(Validator::indexed("frequencies_hz", i),
               frequencies_hz[static_cast<std::size_t>(i)]);
    v.finite(Validator::indexed("phases", i), phases[static_cast<std::size_t>(i)]);
  }
  v.non_negative("fade", fade);
  v.positive("duration", duration);
  if (std::isfinite(duration) && std::isfinite(fade)) {
    v.check(duration > 2.0 * fade, "duration",
            "must exceed twice the fade (got " + format_number(duration) + ")");
  }
  v.finite("center", center);
  v.positive("max_velocity", max_velocity);
  v.positive("max_acceleration", max_acceleration);
  v.positive("max_excursion", max_excursion);
  v.positive("period", period);
}

Expected<Multisine> Multisine::create(const Params& params) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("multisine"));
  Multisine m(params);
  // largest scale that keeps the bounds on the sampling grid
  double x_max = 0.0, v_max = 0.0, a_max = 0.0;
  const auto steps = static_cast<long>(std::floor(params.duration / params.period));
  for (long k = 0; k <= steps; ++k) {
    const ReferenceSample r = m.unscaled(static_cast<double>(k) * params.period);
    x_max = std::max(x_max, std::abs(r.x));
    v_max = std::max(v_max, std::abs(r.xd));
    a_max = std::max(a_max, std::abs(r.xdd));
  }
  if (!(x_max > 0.0 && v_max > 0.0 && a_max > 0.0)) {
    return unexpected(ErrorCode::InvalidArgument, "multisine: the signal is zero on its grid");
  }
  m.scale_ = std::min(
      {params.max_excursion / x_max, params.max_velocity / v_max, params.max_acceleration / a_max});
  return m;
}

ReferenceSample Multisine::unscaled(double t) const noexcept {
  const Params& p = params_;
  if (t < 0.0 || t > p.duration) return {};
  // fade window w and its slope
  double w = 1.0, dw = 0.0;
  if (p.fade > 0.0 && t < p.fade) {
    w = t / p.fade;
    dw = 1.0 / p.fade;
  } else if (p.fade > 0.0 && t > p.duration - p.fade) {
    w = (p.duration - t) / p.fade;
    dw = -1.0 / p.fade;
  }
  // sum of sines g and its derivatives
  double g = 0.0, dg = 0.0, ddg = 0.0;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  for (std::size_t i = 0; i < 7; ++i) {
    const double f = p.frequencies_hz[i];
    const double arg = kTwoPi * f * t + p.phases[i];
    g += std::sin(arg) / f;
    dg += kTwoPi * std::cos(arg);
    ddg -= kTwoPi * kTwoPi * f * std::sin(arg);
  }
  return {w * g, dw * g + w * dg, 2.0 * dw * dg + w * ddg};
}

ReferenceSample Multisine::at(double t) const noexcept {
  const ReferenceSample u = unscaled(t);
  return {params_.center + scale_ * u.x, scale_ * u.xd, scale_ * u.xdd};
}

}  // namespace iad
