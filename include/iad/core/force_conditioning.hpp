#pragma once
/// Force conditioning: tare (bias removal), sensor-frame rotation, continuous dead band and
/// second-order low-pass of the handle force (docs/control_law.md#force-conditioning,
/// (C1)-(C3)). Each part is off
/// unless configured.
///
/// <pre>
///   f_0 = f_sensor - bias                          (tare: bias = mean of the first samples)
///   f_1 = R_z(q_yaw) f_0                           (axes 0 and 1 only, when yaw_axis >= 0)
///   f_2 = sign(f_1) max(|f_1| - f_db, 0)           (continuous dead band)
///   f   = LP2(f_2; f_f)                            (2nd-order Butterworth)
/// </pre>
/// Units: N (translations), N·m (rotations). RT-safe: step() is noexcept and allocation-free.

#include "iad/core/expected.hpp"
#include "iad/core/filters.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

template <int N>
struct ForceConditioningParams {
  int tare_samples{0};  ///< samples averaged at enable; the mean replaces the bias, >= 0 (0: off)
  Vec<N> bias{Vec<N>::Zero()};        ///< sensor bias subtracted before anything else [N], finite
  Vec<N> deadband{Vec<N>::Zero()};    ///< dead band f_db [N], >= 0 (0: off)
  Vec<N> lowpass_hz{Vec<N>::Zero()};  ///< low-pass cut-off [Hz], >= 0 and < 0.5/T (0: off)
  int yaw_axis{-1};                   ///< axis whose angle rotates sensor (f_0, f_1); -1: off

  void validate(Validator& v, double period) const;
};

template <int N>
class ForceConditioning {
 public:
  using Params = ForceConditioningParams<N>;
  struct Output {
    Vec<N> force;      ///< conditioned force, zero on invalid axes and while taring
    StageFlags flags;  ///< invalid: non-finite force (or yaw angle for axes 0 and 1)
  };

  static Expected<ForceConditioning> create(const Params& params, double period);

  /// Conditions one force sample; position supplies the yaw angle when rotation is on.
  [[nodiscard]] Output step(const Vec<N>& force, const Vec<N>& position) noexcept;

  /// Restarts the tare (if configured) and sets the low-pass to rest at zero force.
  void reset() noexcept;

  bool taring() const noexcept { return tare_count_ < params_.tare_samples; }
  const Vec<N>& bias() const noexcept { return bias_; }
  const Params& params() const noexcept { return params_; }

 private:
  ForceConditioning(const Params& p, Lowpass2<N> lp) : params_(p), lowpass_(lp), bias_(p.bias) {}

  Params params_;
  Lowpass2<N> lowpass_;
  Vec<N> bias_;
  Vec<N> tare_sum_{Vec<N>::Zero()};
  Vec<N> tare_valid_{Vec<N>::Zero()};  // valid samples per axis in the tare
  int tare_count_{0};
};

}  // namespace iad
