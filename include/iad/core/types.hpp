#pragma once
/// Basic numeric types of iadctl: fixed-size Eigen vectors per axis, and axis names.
///
/// Every per-axis quantity is a `Vec<N>`, one entry per axis in the order of the device
/// (for the IAD: x, y, z [m], theta [rad]). SI units throughout.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string_view>

/// The axis counts the library builds every stage for: M(1) M(2) M(3) M(4) M(6) (a .cpp's
/// explicit instantiations: IAD_FOR_EACH_AXES(IAD_INSTANTIATE)).
#define IAD_FOR_EACH_AXES(M) M(1) M(2) M(3) M(4) M(6)

namespace iad {

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

template <int N>
using Mat = Eigen::Matrix<double, N, N>;

/// Axis names of the 4-DOF IAD, in the order used everywhere.
inline constexpr std::array<std::string_view, 4> kIadAxisNames{"x", "y", "z", "theta"};

/// Number of axes of the IAD.
inline constexpr int kIadAxes = 4;

/// sign(0) = 0 (docs/control_law.md#notation).
constexpr double sign(double v) noexcept {
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

constexpr double clamp(double v, double lo, double hi) noexcept {
  return v < lo ? lo : (v > hi ? hi : v);
}

inline bool all_finite(double v) noexcept {
  return std::isfinite(v);
}

template <int N>
bool all_finite(const Vec<N>& v) noexcept {
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace iad
