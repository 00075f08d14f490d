#pragma once
/// Velocity saturation σ(v) (paper §5.1, Fig. 4; docs/control_law.md#velocity-saturation): none,
/// hard clamp, or a
/// polynomial fillet of the clamp's corner, odd-symmetric.
///
/// <pre>
///   v_1 = v_sat - δ/√2,  v_2 = v_sat + δ,  L = v_2 - v_1,  u = (|v| - v_1)/L
///   |v| <= v_1 : σ = v                           |v| >= v_2 : σ = sign(v) v_sat
///   cubic   (C¹): σ = v_1 + L [u + (3√2 - 5) u² + (3 - 2√2) u³]                     (C13)
///   quintic (C²): σ = v_1 + L [u + (10√2 - 16) u³ + (23 - 15√2) u⁴ + (6√2 - 9) u⁵]   (C14)
/// </pre>
/// σ(v_1) = v_1, σ'(v_1) = 1, σ(v_2) = v_sat, σ'(v_2) = 0; monotone, |σ| <= v_sat, σ(v) <= v
/// for v >= 0. δ = 0 is the hard clamp. With anti-wind-up the admittance state is clamped to
/// ±(v_sat + δ) (C15). Units: m/s or rad/s. RT-safe: noexcept, no allocation.

#include <cstdint>

#include "iad/core/enum_names.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

enum class SaturationShape : std::uint8_t { None, Clamp, Cubic, Quintic };

inline constexpr EnumName<SaturationShape> kSaturationShapeNames[] = {
    {SaturationShape::None, "none"},
    {SaturationShape::Clamp, "clamp"},
    {SaturationShape::Cubic, "cubic"},
    {SaturationShape::Quintic, "quintic"}};
constexpr std::span<const EnumName<SaturationShape>> enum_names(SaturationShape) noexcept {
  return kSaturationShapeNames;
}
constexpr const char* to_string(SaturationShape e) noexcept {
  return name_in(enum_names(e), e);
}

template <int N>
struct VelocitySaturationParams {
  SaturationShape shape{SaturationShape::Cubic};  ///< paper: 3rd order
  Vec<N> limit{Vec<N>::Constant(0.7)};            ///< v_sat [m/s], > 0 (paper §5.1: 0.7 m/s)
  Vec<N> delta{Vec<N>::Constant(0.23)};  ///< δ [m/s], in [0, √2 v_sat] (paper: 0.23); 0: clamp
  bool anti_windup{true};                ///< clamp the admittance state to ±(v_sat + δ)

  void validate(Validator& v) const;
};

/// σ and σ' at one input, for one axis.
struct ShapedVelocity {
  double value;
  double slope;
};

/// The shaping function of one axis.
ShapedVelocity shape_velocity(SaturationShape shape, double v, double limit, double delta) noexcept;

template <int N>
class VelocitySaturation {
 public:
  using Params = VelocitySaturationParams<N>;
  struct Output {
    Vec<N> velocity;   ///< σ(v) per axis
    StageFlags flags;  ///< limited: σ(v) != v; invalid: non-finite input (output 0)
  };

  static Expected<VelocitySaturation> create(const Params& params);

  /// Shapes one velocity vector. Stateless.
  [[nodiscard]] Output apply(const Vec<N>& v) const noexcept;

  /// The anti-wind-up bound on the admittance state (+inf when off or without saturation).
  const Vec<N>& windup_bound() const noexcept { return windup_bound_; }

  const Params& params() const noexcept { return params_; }

 private:
  explicit VelocitySaturation(const Params& p);
  Params params_;
  Vec<N> windup_bound_;
  Vec<N> linear_limit_;  // |v| below which σ(v) = v
};

}  // namespace iad
