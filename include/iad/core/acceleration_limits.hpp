#pragma once
/// Asymmetric acceleration / deceleration limits on the admittance state (paper §5.2, eq. 17;
/// docs/control_law.md#acceleration-limits), in interval form:
///
/// <pre>
///   ζ(v) = sign(v) (1 - e^{-γ|v|}),   ā = (a⁺ + a⁻)/2,   Δ = (a⁻ - a⁺)/2
///   a_hi(v) = ā - Δ ζ(v),   a_lo(v) = -(ā + Δ ζ(v))                               (C18)
/// </pre>
/// (the code computes it as mean ± half ζ with half = (a⁺ - a⁻)/2 = -Δ).
/// a⁺ bounds speeding up, a⁻ bounds slowing down. Basic mode switches on sign(v) (the paper's
/// discontinuous comparison); Strict mode never lets speeding-up exceed a⁺ and relaxes the
/// braking limit near standstill instead (docs/control_law.md#acceleration-limits, modes). Units:
/// m/s², s/m (or rad). RT-safe.

#include <cstdint>

#include "iad/core/enum_names.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

enum class AccelerationLimitMode : std::uint8_t { Off, Basic, Smooth, Strict };

inline constexpr EnumName<AccelerationLimitMode> kAccelerationLimitModeNames[] = {
    {AccelerationLimitMode::Off, "off"},
    {AccelerationLimitMode::Basic, "basic"},
    {AccelerationLimitMode::Smooth, "smooth"},
    {AccelerationLimitMode::Strict, "strict"}};
constexpr std::span<const EnumName<AccelerationLimitMode>> enum_names(
    AccelerationLimitMode) noexcept {
  return kAccelerationLimitModeNames;
}
constexpr const char* to_string(AccelerationLimitMode e) noexcept {
  return name_in(enum_names(e), e);
}

template <int N>
struct AccelerationLimitsParams {
  AccelerationLimitMode mode{AccelerationLimitMode::Smooth};  ///< smooth = paper eq. 17
  Vec<N> accel{Vec<N>::Constant(2.0)};   ///< a⁺ [m/s²], > 0 (fitted to paper Fig. 6)
  Vec<N> decel{Vec<N>::Constant(3.0)};   ///< a⁻ [m/s²], > 0 (fitted to paper Fig. 6)
  Vec<N> gamma{Vec<N>::Constant(25.0)};  ///< γ [s/m], > 0: transition width ≈ 3/γ

  void validate(Validator& v) const;
};

template <int N>
class AccelerationLimits {
 public:
  using Params = AccelerationLimitsParams<N>;
  struct Interval {
    Vec<N> lo;         ///< a_lo(v) < 0
    Vec<N> hi;         ///< a_hi(v) > 0
    StageFlags flags;  ///< invalid: non-finite velocity (the tightest interval is used)
  };

  static Expected<AccelerationLimits> create(const Params& params);

  /// The admissible acceleration interval at admittance velocity v_s. Stateless.
  [[nodiscard]] Interval interval(const Vec<N>& velocity) const noexcept;

  const Params& params() const noexcept { return params_; }

 private:
  explicit AccelerationLimits(const Params& p) : params_(p) {}
  Params params_;
};

}  // namespace iad
