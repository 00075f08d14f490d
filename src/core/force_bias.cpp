#include "iad/core/force_bias.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace iad {

template <int N>
void ForceBiasParams<N>::validate(Validator& v) const {
  v.check(tare_samples == 0 || tare_samples >= 2, "tare_samples",
          "must be 0 (off) or >= 2: a spread needs two readings (got " +
              std::to_string(tare_samples) + ")");
  v.finite("bias", bias);
  v.positive("offset_max", offset_max);
  v.positive("noise", noise);
  v.non_negative("drift_rate_max", drift_rate_max);
  v.positive("tracking_band", tracking_band);
  v.positive("tracking_time", tracking_time);
}

template <int N>
Expected<ForceBias<N>> ForceBias<N>::create(const Params& params, double period) {
  Validator v;
  v.check(period > 0.0, "period", "must be > 0 (got " + format_number(period) + ")");
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("force bias"));
  return ForceBias(params, period);
}

template <int N>
void ForceBias<N>::reset() noexcept {
  if (params_.tare_samples == 0) return;  // no tare: the bias goes on as it is
  count_ = 0;
  refused_ = AxisMask{};
  valid_.setZero();
  mean_.setZero();
  m2_.setZero();
  error_.setZero();
}

template <int N>
void ForceBias<N>::finish_tare() noexcept {
  for (int i = 0; i < N; ++i) {
    // the sample standard deviation (n - 1); one reading or none tells nothing of the spread
    const double n = valid_[i];
    const double spread =
        n >= 2.0 ? std::sqrt(m2_[i] / (n - 1.0)) : std::numeric_limits<double>::infinity();
    // the mean's own noise, 3 σ / √n, on top of offset_max: an offset of offset_max passes
    const double allowance = kSpreadSigmas * params_.noise[i] / std::sqrt(std::max(n, 1.0));
    if (std::fabs(mean_[i]) <= params_.offset_max[i] + allowance &&
        spread <= kSpreadSigmas * params_.noise[i]) {
      bias_[i] = mean_[i];
    } else {
      refused_.set(i);
    }
  }
}

template <int N>
typename ForceBias<N>::Output ForceBias<N>::step(const Vec<N>& force) noexcept {
  Output out;
  if (taring()) {
    for (int i = 0; i < N; ++i) {
      const double f = force[i];
      if (!std::isfinite(f)) continue;
      valid_[i] += 1.0;
      const double d = f - mean_[i];
      mean_[i] += d / valid_[i];
      m2_[i] += d * (f - mean_[i]);
    }
    if (++count_ == params_.tare_samples) finish_tare();
    out.taring = true;
    for (int i = 0; i < N; ++i)
      out.force[i] = std::isfinite(force[i]) ? 0.0 : force[i];
    out.refused = refused_;
    return out;
  }
  const double g = period_ / (kErrorTime + period_);  // the error's low-pass, τ_e
  for (int i = 0; i < N; ++i) {
    const double e = force[i] - bias_[i];
    const double r = params_.drift_rate_max[i];
    if (r > 0.0 && std::fabs(e) < params_.tracking_band[i] && !refused_.test(i)) {
      // averaged first: the rate's clamp on the raw noise would slow the tracking to well
      // below r (the mean of a clamped noisy error is less than the clamp)
      error_[i] += g * (e - error_[i]);
      bias_[i] += clamp(error_[i] / params_.tracking_time, -r, r) * period_;
    }
    out.force[i] = force[i] - bias_[i];
  }
  out.refused = refused_;
  return out;
}

#define IAD_INSTANTIATE(N)            \
  template struct ForceBiasParams<N>; \
  template class ForceBias<N>;
IAD_FOR_EACH_AXES(IAD_INSTANTIATE)
#undef IAD_INSTANTIATE

}  // namespace iad
