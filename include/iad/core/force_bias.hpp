#pragma once
/// ForceBias<N>: the force sensor's bias, taken at enable and tracked while nobody pushes
/// (docs/control_law.md#the-sensors-bias). It runs right after the input check, so that every
/// stage after it (the monitor's hands-off and stuck-force detectors included) sees the force
/// the person applies, not the sensor's offset.
///
/// <pre>
///   tare     over the first n = tare_samples frames after enable the output is 0 (the device
///            at rest); per axis the mean μ and standard deviation s of the valid readings.
///            Accepted where |μ| <= offset_max + 3 σ/√n_v and s <= 3 σ (σ = noise, n_v the
///            valid readings; 3 σ/√n_v is the mean's own noise): b = μ. Refused
///            otherwise (a push, a lean beyond offset_max, a sensor that moves): b keeps its
///            configured value, the axis is flagged refused (force-invalid) until reset().
///   tracking after the tare, per valid reading f: e = f - b;
///              |e| < f_band:  ē <- ē + T/(τ_e + T) (e - ē)       (τ_e = 1 s: the noise out)
///                             b <- b + clamp(ē / τ_b, ±r) T      (r = drift_rate_max)
///            else b and ē are kept: a push is never taken for bias, and a bias changes by at
///            most r per second (a push that builds up more slowly than r, inside the band, is
///            taken for bias: the price). The lag behind a drift of r settles at r τ_b.
///   output   f - b (NaN stays NaN: no force).
/// </pre>
/// Units: N (translations), N·m (rotations), s. RT-safe: step() is noexcept and allocation-free.

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

template <int N>
struct ForceBiasParams {
  int tare_samples{0};                          ///< n, frames of the tare, >= 0 (0: no tare)
  Vec<N> bias{Vec<N>::Zero()};                  ///< b before (or without) a tare [N], finite
  Vec<N> offset_max{Vec<N>::Constant(10.0)};    ///< the largest |μ| a tare accepts [N], > 0
  Vec<N> noise{Vec<N>::Constant(0.5)};          ///< σ, the sensor's noise [N], > 0
  Vec<N> drift_rate_max{Vec<N>::Zero()};        ///< r [N/s], >= 0 (0: no tracking)
  Vec<N> tracking_band{Vec<N>::Constant(1.5)};  ///< f_band [N], > 0
  double tracking_time{2.0};                    ///< τ_b [s], > 0

  void validate(Validator& v) const;
};

template <int N>
class ForceBias {
 public:
  using Params = ForceBiasParams<N>;
  /// The spread a tare accepts, in units of the sensor's noise σ.
  static constexpr double kSpreadSigmas = 3.0;
  /// τ_e [s]: the tracking averages the error over about this long before its rate clamp.
  static constexpr double kErrorTime = 1.0;

  struct Output {
    Vec<N> force{Vec<N>::Zero()};  ///< f - b; 0 while taring; NaN where the reading is NaN
    bool taring{false};            ///< the tare's window runs (the output is 0)
    AxisMask refused;              ///< the tare was refused on these axes (until reset())
  };

  static Expected<ForceBias> create(const Params& params, double period);

  /// One valid frame's force (NaN on axes without a valid reading).
  [[nodiscard]] Output step(const Vec<N>& force) noexcept;

  /// Restarts the tare (when configured): the next tare_samples frames are its window.
  void reset() noexcept;

  const Vec<N>& bias() const noexcept { return bias_; }
  bool taring() const noexcept { return count_ < params_.tare_samples; }
  AxisMask refused() const noexcept { return refused_; }
  const Params& params() const noexcept { return params_; }

 private:
  ForceBias(const Params& p, double period) : params_(p), period_(period), bias_(p.bias) {}
  void finish_tare() noexcept;

  Params params_;
  double period_;
  Vec<N> bias_;
  AxisMask refused_;
  int count_{0};
  Vec<N> valid_{Vec<N>::Zero()};  // valid readings in the tare
  Vec<N> mean_{Vec<N>::Zero()};   // their running mean and sum of squared deviations (Welford)
  Vec<N> m2_{Vec<N>::Zero()};
  Vec<N> error_{Vec<N>::Zero()};  // ē, the tracking's averaged error
};

}  // namespace iad
