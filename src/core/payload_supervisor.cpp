#include "iad/core/payload_supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace iad {

namespace {
constexpr double kRestResidualTime = 0.05;  // the residual's average at rest [s]
}  // namespace

template <int N>
PayloadSupervisor<N>::PayloadSupervisor(const Params& p, PayloadEstimator e)
    : params_(p), estimator_(std::move(e)), model_payload_(p.model.payload) {
  for (int i = 0; i < N && axis_ < 0; ++i) {
    if (p.model.gravity[i] != 0.0) axis_ = i;
  }
}

template <int N>
Expected<PayloadSupervisor<N>> PayloadSupervisor<N>::create(const Params& params, double period) {
  PayloadEstimatorParams pe = params.estimation.estimator;
  pe.payload_max = params.model.payload_max > 0.0 ? params.model.payload_max : pe.payload_max;
  auto e = PayloadEstimator::create(pe, period, std::min(params.model.payload, pe.payload_max));
  if (!e) return unexpected(e.error());
  return PayloadSupervisor(params, std::move(*e));
}

template <int N>
typename PayloadSupervisor<N>::Output PayloadSupervisor<N>::step(
    const Input& in, const DynamicsModel<N>& model) noexcept {
  Output out;
  if (!params_.estimation.enabled || axis_ < 0) return out;
  const int a = axis_;
  const double v = in.velocity[a];
  const double acc = (v - velocity_) / in.dt;  // NaN after a NaN: the filters restart
  velocity_ = v;
  if (std::isfinite(in.seed[a])) {
    // a release hold held the load at rest: its mean current and the handle's push are the
    // payload's weight (to within the friction), the estimate and its filters start again from
    // it and the model carries it at once
    const double g = params_.model.gravity[a];
    const double push = std::isfinite(in.force[a]) ? in.force[a] : 0.0;
    const double m =
        (params_.drive.force_constant[a] * in.seed[a] + push) / g - params_.model.mass[a];
    estimator_.seed(std::clamp(m, 0.0, estimator_.params().payload_max), g);
    model_payload_ = estimator_.estimate();
    residual_ = 0.0;
    moving_ = 0.0;
    sigma_peak_ = 0.0;
    out.axis = a;
    out.updated = true;
    out.payload = model_payload_;
    return out;
  }
  // a brake that holds or a drive not yet powered is a force the balance lacks: nothing of this
  // period is used, and the filters start again from the first sample without it
  if (in.held.test(a)) {
    estimator_.restart();
    residual_ = 0.0;
    moving_ = 0.0;
    return out;
  }
  // what cannot support it: an unmeasured axis or a frame not renewed, a saturated current, a
  // latched fault (the device is being stopped)
  const bool usable = in.new_sample.test(a) && std::isfinite(v) &&
                      std::fabs(in.last_current[a]) < 0.95 * params_.drive.current_max[a] &&
                      !in.latched;
  PayloadSample ps;
  ps.current = in.last_current[a];
  ps.velocity = v;
  ps.acceleration = acc;
  ps.handle_force = in.force[a];
  ps.force_constant = params_.drive.force_constant[a];
  ps.mass = params_.model.mass[a];
  ps.payload_inertia = params_.model.payload_inertia[a];
  ps.gravity = params_.model.gravity[a];
  Vec<N> vv = Vec<N>::Zero();
  vv[a] = v;
  ps.friction = model.friction(vv)[a];
  // at rest and in the friction model's transition (|v| < 3/α, below 95 % of f_c) the friction
  // is known only to ±f_c: a residual within that band says nothing of the payload (it would
  // only wander inside it); a larger one (a payload attached, z sinking) is used. The residual
  // is averaged over 50 ms there: the structure's mode rings on after a stop, no payload change
  const double residual = PayloadEstimator::residual(ps, estimator_.estimate());
  if (std::isfinite(residual)) {
    residual_ += in.dt / (kRestResidualTime + in.dt) * (residual - residual_);
  }
  // leaving rest, the breakaway (stiction to sliding, the structure's jolt) stays in the
  // regression's low-pass for its settling time 1/f: motion counts once it has lasted that long
  const bool at_rest = !(std::fabs(v) >= 3.0 / params_.model.friction_alpha[a]);  // NaN: at rest
  moving_ = at_rest ? 0.0 : moving_ + in.dt;
  const bool moving = moving_ >= 1.0 / params_.estimation.estimator.lowpass_hz;
  const bool informative = moving || !(std::fabs(residual_) <= params_.model.coulomb[a]);
  estimator_.step(ps, usable && informative);
  // the model follows at a bounded rate: the weight bypasses the CT low-pass, so this bounds
  // the command's step
  const double step = params_.estimation.rate_max * in.dt;
  model_payload_ += std::clamp(estimator_.estimate() - model_payload_, -step, step);
  out.axis = a;
  out.updated = true;
  out.payload = model_payload_;

  // the standstill window follows the estimate's confidence: wider while it is uncertain (once
  // it has been updated: the prior's spread is no sign of a payload change), the safety
  // section's again once it has settled, from where the axis then is; a window the config
  // turned off stays off
  const PayloadEstimationParams& pp = params_.estimation;
  const double base = params_.standstill_window[a];
  if (!(base > 0.0)) return out;
  const double sigma = estimator_.updated() ? estimator_.stddev() : 0.0;
  const double range = params_.model.payload_max;
  const double unclamped = estimator_.unclamped();
  if (!(unclamped > -0.5 * range && unclamped < 1.5 * range)) {
    // no payload the device can carry explains the balance: the window is not widened
    sigma_peak_ = 0.0;
  } else if (sigma < pp.settled_stddev) {
    out.rearm = sigma_peak_ > 0.0;
    sigma_peak_ = 0.0;
  } else {
    sigma_peak_ = std::fmax(sigma_peak_, sigma);
  }
  const double widened = base + pp.standstill_window_per_kg * sigma_peak_;
  out.standstill_window = std::fmin(pp.standstill_window_max, widened);
  return out;
}

template class PayloadSupervisor<1>;
template class PayloadSupervisor<2>;
template class PayloadSupervisor<3>;
template class PayloadSupervisor<4>;
template class PayloadSupervisor<6>;

}  // namespace iad
