#pragma once
/// exp for the real-time path: e^{-z} and 1 - e^{-z} for z >= 0, inline and branch-light.
///
/// The shaping stages evaluate these 8 to 12 times per 4-axis period (eq. 17 transition,
/// eq. 16 friction, the ZOH factor); glibc's expm1 is an out-of-line call of about 10 ns, a
/// third of the step. Range reduction z = k ln2 + r, |r| <= ln2/2, then a degree-13 Taylor
/// polynomial in r (truncation < 1e-17) and 2^-k built from its bits. Relative error against
/// std::exp / std::expm1 below 4e-16 over [0, 700] (tests/core/fast_math_test.cpp).

#include <bit>
#include <cmath>
#include <cstdint>

namespace iad {

namespace detail {
/// e^x for |x| <= ln2/2 + small: Taylor to degree 13, Horner.
constexpr double exp_reduced(double x) noexcept {
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * x + 1.0 / 479001600.0;
  p = p * x + 1.0 / 39916800.0;
  p = p * x + 1.0 / 3628800.0;
  p = p * x + 1.0 / 362880.0;
  p = p * x + 1.0 / 40320.0;
  p = p * x + 1.0 / 5040.0;
  p = p * x + 1.0 / 720.0;
  p = p * x + 1.0 / 120.0;
  p = p * x + 1.0 / 24.0;
  p = p * x + 1.0 / 6.0;
  p = p * x + 0.5;
  p = p * x + 1.0;
  return p * x + 1.0;
}
}  // namespace detail

/// e^{-z} for z >= 0. Gives 0 for z > 700 (and +inf), NaN for NaN.
inline double exp_neg(double z) noexcept {
  if (!(z <= 700.0)) return z != z ? z : 0.0;
  constexpr double kInvLn2 = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln2 split for exact k·ln2
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const int ki = static_cast<int>(z * kInvLn2 + 0.5);  // round(z / ln2): z >= 0, no libm call
  const double k = ki;
  const double r = (z - k * kLn2Hi) - k * kLn2Lo;  // z - k ln2, |r| <= ln2/2
  const auto scale =
      std::bit_cast<double>(static_cast<std::uint64_t>(1023 - ki) << 52);  // 2^-k, k <= 1010
  return detail::exp_reduced(-r) * scale;
}

/// 1 - e^{-z} for z >= 0, with full relative accuracy near 0 (it is -expm1(-z)).
inline double one_minus_exp_neg(double z) noexcept {
  if (z < 0.34657359027997264) {  // ln2 / 2: the series has no cancellation
    // 1 - e^{-z} = z (1 - z/2 (1 - z/3 (1 - z/4 ...))), to degree 14
    constexpr double kInv[] = {0.0,      0.0,      1.0 / 2,  1.0 / 3,  1.0 / 4,
                               1.0 / 5,  1.0 / 6,  1.0 / 7,  1.0 / 8,  1.0 / 9,
                               1.0 / 10, 1.0 / 11, 1.0 / 12, 1.0 / 13, 1.0 / 14};
    double s = 1.0;
    for (int n = 14; n >= 2; --n)
      s = 1.0 - z * kInv[n] * s;
    return z * s;
  }
  return 1.0 - exp_neg(z);
}

}  // namespace iad
