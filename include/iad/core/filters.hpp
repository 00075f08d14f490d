#pragma once
/// Per-axis second-order Butterworth low-pass (bilinear transform with pre-warping).
///
/// <pre>
///   H(s) = ωc² / (s² + √2 ωc s + ωc²),   K = tan(π f_c T)
///   y[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 y[k-1] - a2 y[k-2]
/// </pre>
/// Unit DC gain. An axis with cut-off 0 passes its input through unchanged (the filter is off
/// unless configured). Requires 0 <= f_c < 0.5/T. RT-safe: noexcept, no allocation.

#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"

namespace iad {

template <int N>
class Lowpass2 {
 public:
  /// cutoff_hz[i] = 0 turns axis i off; period T [s] > 0.
  static Expected<Lowpass2> create(const Vec<N>& cutoff_hz, double period);

  /// Filters one sample per axis. Non-finite inputs are the caller's to reject.
  [[nodiscard]] Vec<N> step(const Vec<N>& x) noexcept;

  /// Sets the filter to the steady state of a constant input x (output = x).
  void reset(const Vec<N>& x) noexcept;

  /// Resets one axis to the steady state of x.
  void reset_axis(int i, double x) noexcept;

  const Vec<N>& cutoff_hz() const noexcept { return cutoff_hz_; }

 private:
  Lowpass2() = default;
  Vec<N> cutoff_hz_{Vec<N>::Zero()};
  Vec<N> b0_{Vec<N>::Ones()}, b1_{Vec<N>::Zero()}, b2_{Vec<N>::Zero()};
  Vec<N> a1_{Vec<N>::Zero()}, a2_{Vec<N>::Zero()};
  Vec<N> s1_{Vec<N>::Zero()}, s2_{Vec<N>::Zero()};  // transposed direct form II states
};

/// The coefficients of one second-order Butterworth section.
struct Biquad {
  double b0{1.0}, b1{0.0}, b2{0.0}, a1{0.0}, a2{0.0};
};

/// Low-pass Butterworth section for cut-off f_c [Hz] at period T [s]; f_c = 0 gives identity.
Biquad butterworth_lowpass(double cutoff_hz, double period) noexcept;

/// High-pass Butterworth section for cut-off f_c [Hz] at period T [s].
Biquad butterworth_highpass(double cutoff_hz, double period) noexcept;

}  // namespace iad
