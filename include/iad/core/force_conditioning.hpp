#pragma once
/// Force conditioning: sensor-frame rotation, continuous dead band and second-order low-pass of
/// the handle force (docs/control_law.md#force-conditioning, (C1)-(C3)), after the sensor's
/// bias is taken out (ForceBias, whose keys share the config's `force` section). Each part is
/// off unless configured.
///
/// <pre>
///   f_0 = f_sensor - b                             (ForceBias: the tare and the tracking)
///   f_1 = R_z(q_yaw) f_0                           (axes 0 and 1 only, when yaw_axis >= 0)
///   f_2 = sign(f_1) max(|f_1| - f_db, 0)           (continuous dead band)
///   f   = LP2(f_2; f_f)                            (2nd-order Butterworth)
/// </pre>
/// Units: N (translations), N·m (rotations). RT-safe: step() is noexcept and allocation-free.

#include "iad/core/expected.hpp"
#include "iad/core/filters.hpp"
#include "iad/core/force_bias.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// The config's `force` section: ForceBias's keys (tare_samples, bias, offset_max, noise,
/// drift_rate_max, tracking_band, tracking_time: the base) and the conditioning's.
template <int N>
struct ForceConditioningParams : ForceBiasParams<N> {
  Vec<N> deadband{Vec<N>::Zero()};    ///< dead band f_db [N], >= 0 (0: off)
  Vec<N> lowpass_hz{Vec<N>::Zero()};  ///< low-pass cut-off [Hz], >= 0 and < 0.5/T (0: off)
  int yaw_axis{-1};                   ///< axis whose angle rotates sensor (f_0, f_1); -1: off

  /// The whole section: the bias's keys and the conditioning's (deadband, lowpass_hz, yaw_axis).
  void validate(Validator& v, double period) const;
};

template <int N>
class ForceConditioning {
 public:
  using Params = ForceConditioningParams<N>;
  struct Output {
    Vec<N> force;      ///< conditioned force, zero on invalid axes
    StageFlags flags;  ///< invalid: non-finite force (or yaw angle for axes 0 and 1)
  };

  static Expected<ForceConditioning> create(const Params& params, double period);

  /// Conditions one force sample (the bias taken out); position supplies the yaw angle when
  /// rotation is on.
  [[nodiscard]] Output step(const Vec<N>& force, const Vec<N>& position) noexcept;

  /// Sets the low-pass to rest at zero force.
  void reset() noexcept;

  const Params& params() const noexcept { return params_; }

 private:
  ForceConditioning(const Params& p, Lowpass2<N> lp) : params_(p), lowpass_(lp) {}

  Params params_;
  Lowpass2<N> lowpass_;
};

}  // namespace iad
