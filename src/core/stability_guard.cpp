#include "iad/core/stability_guard.hpp"

#include <cmath>
#include <numbers>

namespace iad {

template <int N>
void StabilityGuardParams<N>::validate(Validator& v, double period) const {
  v.positive("band_lo_hz", band_lo_hz);
  v.check(band_hi_hz > band_lo_hz && band_hi_hz < 0.5 / period, "band_hi_hz",
          "must be > band_lo_hz and < 0.5/T (got " + format_number(band_hi_hz) + ")");
  v.positive("velocity_rms", velocity_rms);
  v.positive("window", window);
  v.check(damping_gain_max >= 1.0 && damping_gain_max <= 100.0, "damping_gain_max",
          "must be in [1, 100] (got " + format_number(damping_gain_max) + ")");
  v.positive("raise_time", raise_time);
  v.positive("relax_time", relax_time);
  v.non_negative("hold_time", hold_time);
  v.check(fail_time >= 0.0 && fail_time <= 3600.0, "fail_time",
          "must be in [0, 3600] s, 0: never (got " + format_number(fail_time) + ")");
}

template <int N>
StabilityGuard<N>::StabilityGuard(const Params& p, double period) : params_(p) {
  const double tau_lo = 1.0 / (2.0 * std::numbers::pi * p.band_lo_hz);
  const double tau_hi = 1.0 / (2.0 * std::numbers::pi * p.band_hi_hz);
  hp_ = tau_lo / (tau_lo + period);
  lp_ = period / (tau_hi + period);
  mean_ = period / (p.window + period);
  up_ = std::exp2(period / p.raise_time);
  down_ = std::exp2(-period / p.relax_time);
  hold_periods_ = static_cast<int>(std::lround(p.hold_time / period));
  fail_periods_ = static_cast<int>(std::lround(p.fail_time / period));
}

template <int N>
Expected<StabilityGuard<N>> StabilityGuard<N>::create(const Params& params, double period) {
  Validator v;
  v.check(period > 0.0, "period", "must be > 0 (got " + format_number(period) + ")");
  if (period > 0.0) params.validate(v, period);
  if (!v.ok()) return unexpected(v.to_error("stability"));
  return StabilityGuard(params, period);
}

template <int N>
void StabilityGuard<N>::reset() noexcept {
  v_last_.setZero();
  f_last_.setZero();
  v_hp_.setZero();
  f_hp_.setZero();
  v_hp2_.setZero();
  f_hp2_.setZero();
  v_b_.setZero();
  f_b_.setZero();
  power_v_.setZero();
  power_fv_.setZero();
  gain_.setOnes();
  hold_.fill(0);
  at_max_.fill(0);
  failed_ = AxisMask{};
}

template <int N>
typename StabilityGuard<N>::Output StabilityGuard<N>::step(const Vec<N>& velocity,
                                                           const Vec<N>& force) noexcept {
  Output out;
  if (!params_.enabled) return out;
  for (int i = 0; i < N; ++i) {
    const double v = velocity[i];
    const double f = force[i];
    if (std::isfinite(v) && std::isfinite(f)) {
      const double v1 = hp_ * (v_hp_[i] + v - v_last_[i]);
      const double f1 = hp_ * (f_hp_[i] + f - f_last_[i]);
      v_hp2_[i] = hp_ * (v_hp2_[i] + v1 - v_hp_[i]);
      f_hp2_[i] = hp_ * (f_hp2_[i] + f1 - f_hp_[i]);
      v_hp_[i] = v1;
      f_hp_[i] = f1;
      v_last_[i] = v;
      f_last_[i] = f;
      v_b_[i] += lp_ * (v_hp2_[i] - v_b_[i]);
      f_b_[i] += lp_ * (f_hp2_[i] - f_b_[i]);
      power_v_[i] += mean_ * (v_b_[i] * v_b_[i] - power_v_[i]);
      power_fv_[i] += mean_ * (f_b_[i] * v_b_[i] - power_fv_[i]);
    }
    const double vo = params_.velocity_rms[i];
    const auto a = static_cast<std::size_t>(i);
    if (power_v_[i] > vo * vo && power_fv_[i] < 0.0) {
      out.oscillating.set(i);
      // seen at k_max: the damping did not end it (counted until it relaxes)
      if (gain_[i] >= params_.damping_gain_max) ++at_max_[a];
      gain_[i] = std::fmin(gain_[i] * up_, params_.damping_gain_max);
      hold_[a] = hold_periods_;
    } else if (hold_[a] > 0) {
      --hold_[a];  // seen within hold_time: the count goes on (the detection flickers)
    } else {
      gain_[i] = std::fmax(gain_[i] * down_, 1.0);
      at_max_[a] = 0;
    }
    if (fail_periods_ > 0 && at_max_[a] >= fail_periods_) failed_.set(i);
  }
  out.gain = gain_;
  out.failed = failed_;
  return out;
}

#define IAD_INSTANTIATE(N)                 \
  template struct StabilityGuardParams<N>; \
  template class StabilityGuard<N>;
IAD_FOR_EACH_AXES(IAD_INSTANTIATE)
#undef IAD_INSTANTIATE

}  // namespace iad
