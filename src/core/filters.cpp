#include "iad/core/filters.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace iad {

Biquad butterworth_lowpass(double cutoff_hz, double period) noexcept {
  if (cutoff_hz <= 0.0) return {};
  const double k = std::tan(std::numbers::pi * cutoff_hz * period);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  Biquad q;
  q.b0 = k * k * norm;
  q.b1 = 2.0 * q.b0;
  q.b2 = q.b0;
  q.a1 = 2.0 * (k * k - 1.0) * norm;
  q.a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  return q;
}

Biquad butterworth_highpass(double cutoff_hz, double period) noexcept {
  const double k = std::tan(std::numbers::pi * cutoff_hz * period);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  Biquad q;
  q.b0 = norm;
  q.b1 = -2.0 * norm;
  q.b2 = norm;
  q.a1 = 2.0 * (k * k - 1.0) * norm;
  q.a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  return q;
}

template <int N>
Expected<Lowpass2<N>> Lowpass2<N>::create(const Vec<N>& cutoff_hz, double period) {
  if (!(period > 0.0) || !std::isfinite(period)) {
    return unexpected(ErrorCode::InvalidArgument, "low-pass: period must be > 0");
  }
  Lowpass2 f;
  f.cutoff_hz_ = cutoff_hz;
  for (int i = 0; i < N; ++i) {
    const double fc = cutoff_hz[i];
    if (!std::isfinite(fc) || fc < 0.0 || fc >= 0.5 / period) {
      return unexpected(ErrorCode::InvalidArgument,
                        "low-pass: cut-off[" + std::to_string(i) + "] must be in [0, " +
                            std::to_string(0.5 / period) + ") Hz (got " + std::to_string(fc) + ")");
    }
    const Biquad q = butterworth_lowpass(fc, period);
    f.b0_[i] = q.b0;
    f.b1_[i] = q.b1;
    f.b2_[i] = q.b2;
    f.a1_[i] = q.a1;
    f.a2_[i] = q.a2;
  }
  return f;
}

template <int N>
Vec<N> Lowpass2<N>::step(const Vec<N>& x) noexcept {
  Vec<N> y;
  for (int i = 0; i < N; ++i) {
    y[i] = b0_[i] * x[i] + s1_[i];
    s1_[i] = b1_[i] * x[i] - a1_[i] * y[i] + s2_[i];
    s2_[i] = b2_[i] * x[i] - a2_[i] * y[i];
  }
  return y;
}

template <int N>
void Lowpass2<N>::reset_axis(int i, double x) noexcept {
  s2_[i] = (b2_[i] - a2_[i]) * x;
  s1_[i] = (b1_[i] - a1_[i]) * x + s2_[i];
}

template <int N>
void Lowpass2<N>::reset(const Vec<N>& x) noexcept {
  for (int i = 0; i < N; ++i)
    reset_axis(i, x[i]);
}

template class Lowpass2<1>;
template class Lowpass2<2>;
template class Lowpass2<3>;
template class Lowpass2<4>;
template class Lowpass2<6>;

}  // namespace iad
