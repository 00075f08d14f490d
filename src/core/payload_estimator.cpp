#include "iad/core/payload_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace iad {

void PayloadEstimatorParams::validate(Validator& v, double period) const {
  v.check(forgetting >= 0.9 && forgetting < 1.0, "forgetting",
          "must be in [0.9, 1) (got " + format_number(forgetting) + ")");
  v.positive("lowpass_hz", lowpass_hz);
  v.check(!(period > 0.0) || lowpass_hz < 0.5 / period, "lowpass_hz",
          "must be below the Nyquist frequency " + format_number(0.5 / period) + " Hz (got " +
              format_number(lowpass_hz) + ")");
  v.positive("initial_stddev", initial_stddev);
  v.positive("payload_max", payload_max);
}

PayloadEstimator::PayloadEstimator(const Params& p, Lowpass2<2> lowpass, double payload)
    : params_(p),
      lowpass_(lowpass),
      p0_(p.initial_stddev * p.initial_stddev),
      m_(payload),
      p_(p0_) {}

Expected<PayloadEstimator> PayloadEstimator::create(const Params& params, double period,
                                                    double payload) {
  Validator v;
  params.validate(v, period);
  v.positive("period", period);
  v.check(std::isfinite(payload) && payload >= 0.0 && payload <= params.payload_max, "payload",
          "must be in [0, payload_max] (got " + format_number(payload) + ")");
  if (!v.ok()) return unexpected(v.to_error("payload_estimation"));
  auto lp = Lowpass2<2>::create(Vec<2>::Constant(params.lowpass_hz), period);
  if (!lp) return unexpected(lp.error());
  return PayloadEstimator(params, *lp, payload);
}

void PayloadEstimator::reset(double payload) noexcept {
  if (std::isfinite(payload)) m_ = std::clamp(payload, 0.0, params_.payload_max);
  p_ = p0_;
  variance_ = 0.0;
  weight_ = 0.0;
  restart_ = true;
  frozen_ = true;
}

void PayloadEstimator::seed(double payload, double gravity) noexcept {
  reset(payload);
  if (!std::isfinite(gravity)) return;  // the filters then start from the next sample
  lowpass_.reset(Vec<2>(m_ * gravity, gravity));
  restart_ = false;
}

namespace {
// y and φ of the regression y = m_p φ
double balance(const PayloadSample& s) noexcept {
  return s.force_constant * s.current + s.handle_force - s.mass * (s.acceleration + s.gravity) -
         s.friction;
}
double regressor(const PayloadSample& s) noexcept {
  return s.payload_inertia * s.acceleration + s.gravity;  // the weight is m_p g whatever p
}
}  // namespace

double PayloadEstimator::residual(const PayloadSample& s, double m) noexcept {
  return balance(s) - m * regressor(s);
}

void PayloadEstimator::step(const PayloadSample& s, bool usable) noexcept {
  const double y = balance(s);
  const double phi = regressor(s);
  frozen_ = true;
  if (!std::isfinite(y) || !std::isfinite(phi)) {
    restart_ = true;
    return;
  }
  // the filters run on every finite sample, so an update that resumes starts from a settled
  // state, not from one sample's quantised acceleration
  const Vec<2> raw(y, phi);
  if (restart_) {
    // from the sample at rest's balance: one period's difference of a quantised velocity is
    // no acceleration to start a filter from
    lowpass_.reset(Vec<2>(y + s.mass * s.acceleration, s.gravity));
    restart_ = false;
  }
  const Vec<2> f = lowpass_.step(raw);
  if (!usable) return;
  const double lambda = params_.forgetting;
  const double e = f[0] - f[1] * m_;
  const double k = p_ * f[1] / (lambda + f[1] * p_ * f[1]);
  m_ += k * e;
  p_ = std::min(p0_, (1.0 - k * f[1]) * p_ / lambda);
  variance_ = lambda * variance_ + (1.0 - lambda) * e * e;
  weight_ = lambda * weight_ + (1.0 - lambda);
  frozen_ = false;
}

double PayloadEstimator::estimate() const noexcept {
  return std::clamp(m_, 0.0, params_.payload_max);
}

double PayloadEstimator::stddev() const noexcept {
  if (!(weight_ > 0.0)) return params_.initial_stddev;  // no sample yet: the prior's
  return std::min(params_.initial_stddev, std::sqrt(p_ * variance_ / weight_));
}

}  // namespace iad
