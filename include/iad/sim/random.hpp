#pragma once
/// Rng: the simulator's seeded random source, bit-identical for a seed on a given platform.
///
/// <pre>
///   uniform()  = (r >> 11) · 2⁻⁵³ ∈ [0, 1),   r from std::mt19937_64 (fully specified by C++)
///   normal()   = √(−2 ln u₁) cos(2π u₂), then √(−2 ln u₁) sin(2π u₂)   (Box–Muller, our own:
///                                              std::normal_distribution is implementation-defined)
/// </pre>
/// One Rng per consumer (sensor noise, operator noise, subject draws), so that adding draws in
/// one place never shifts another's sequence. RT-safe: noexcept, no allocation.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace iad::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) noexcept : engine_(seed) {}

  /// Uniform in [0, 1).
  double uniform() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

  /// Standard normal (mean 0, variance 1): the pair (cos, sin) of one Box–Muller draw, the
  /// sine half kept for the next call.
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // 1 - u is in (0, 1], so the logarithm is finite
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  /// Mixes a seed and a stream number into an independent seed (splitmix64 finaliser).
  static std::uint64_t derive(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  std::mt19937_64 engine_;
  double spare_{0.0};
  bool has_spare_{false};
};

}  // namespace iad::sim
