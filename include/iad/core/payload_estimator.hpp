#pragma once
/// PayloadEstimator: the payload m_p [kg] carried by the gravity axis (z), estimated online by
/// recursive least squares with exponential forgetting on the axis's force balance
///
/// <pre>
///   K_f i + f_h = (M + p m_p) a + (M + m_p) g + τ_f(v)      (the decoupled model, paper eq. 8)
///   y = K_f i + f_h − M (a + g) − τ_f(v),   φ = p a + g     ⇒   y = m_p φ
///   y, φ through one second-order low-pass (the same filter keeps y = m_p φ)
///   k = P φ / (λ + φ P φ);  m̂ += k (y − φ m̂);  P = (1 − k φ) P / λ,  P ≤ P₀
/// </pre>
/// with i the current delivered over the last period (the last command), v and a the measured
/// velocity and its difference, f_h the handle force on the axis (the operator carries part of
/// the load). At rest the friction is stiction, anywhere in ±f_c, which the model's τ_f(0) = 0
/// cannot know: there the estimate is only within f_c / g of the truth, and closer once the axis
/// has moved. A sample that cannot support it (the caller's `usable`: a saturated current, an
/// unmeasured period, a latched fault, a brake holding, a residual at rest within the stiction)
/// freezes the estimate; the filters still run on it, so the update resumes from a settled
/// state. A non-finite sample freezes it too, and the filters restart from the next one, as
/// after restart() (a force the balance lacks, a brake, acted): from that sample's balance at
/// rest (one period's difference of a quantised velocity is no acceleration to start from).
///
/// stddev() is the estimate's standard deviation, √(P σ²), σ² the innovation's variance
/// (forgotten at the same rate, bias-corrected), at most the prior's √P₀: large after a payload
/// change, small once it has settled.
///
/// RT-safe: step() and reset() are noexcept and allocation-free.

#include "iad/core/expected.hpp"
#include "iad/core/filters.hpp"
#include "iad/core/validation.hpp"

namespace iad {

struct PayloadEstimatorParams {
  double forgetting{0.95};  ///< λ per period, in [0.9, 1): memory T / (1 − λ) (40 ms at 2 ms)
  double lowpass_hz{15.0};  ///< the regression's low-pass [Hz], > 0 and below Nyquist
  double initial_stddev{60.0};  ///< √P₀ [kg], > 0: the prior's spread, and P's bound
  double payload_max{113.0};    ///< the estimate's range is [0, payload_max] [kg], > 0

  void validate(Validator& v, double period) const;
};

/// The controller's section `payload_estimation` (docs/config_reference.md): the estimator on
/// the gravity axis, its payload range the model's [0, payload_max], and how the standstill
/// function's window on that axis follows the estimate's confidence:
///
/// <pre>
///   w = w_ss + min(w_max − w_ss, κ σ_peak),   σ_peak = the largest σ since it was last settled
///   σ < σ_settled after σ_peak >= σ_settled: the travel is measured anew from here, w = w_ss
/// </pre>
/// A payload attached makes z sink until the estimate has it; the window widens while the
/// estimate is uncertain, never beyond w_max, and narrows again once it has settled, where z is.
/// An unclamped estimate outside [−50 %, 150 %] of the payload range is no payload (a weak
/// drive, a collision): the window is w_ss at once.
struct PayloadEstimationParams {
  bool enabled{false};  ///< off until proven on the device
  PayloadEstimatorParams estimator;
  double standstill_window_per_kg{0.001};  ///< κ [m/kg], >= 0: widening per kg of σ_peak
  double standstill_window_max{0.035};     ///< w_max [m], >= the axis's standstill window
  double settled_stddev{1.0};              ///< σ_settled [kg], > 0
  double rate_max{3000.0};  ///< [kg/s], > 0: how fast the model's payload follows the estimate

  void validate(Validator& v, double period) const {
    estimator.validate(v, period);
    v.non_negative("standstill_window_per_kg", standstill_window_per_kg);
    v.non_negative("standstill_window_max", standstill_window_max);
    v.positive("settled_stddev", settled_stddev);
    v.positive("rate_max", rate_max);
  }
};

/// The axis's measurements and model of one period.
struct PayloadSample {
  double current{0.0};          ///< i delivered over the last period [A]
  double velocity{0.0};         ///< v̂ [m/s]
  double acceleration{0.0};     ///< â [m/s²]
  double handle_force{0.0};     ///< f_h on the axis [N]
  double force_constant{1.0};   ///< K_f [N/A]
  double mass{0.0};             ///< M without payload [kg]
  double payload_inertia{1.0};  ///< p [-]
  double gravity{0.0};          ///< g against the axis [m/s²]
  double friction{0.0};         ///< τ_f(v̂) of the model [N]
};

class PayloadEstimator {
 public:
  using Params = PayloadEstimatorParams;

  /// The estimate starts at `payload` (the config's), with P = P₀.
  static Expected<PayloadEstimator> create(const Params& params, double period, double payload);

  /// One period: a usable sample updates the estimate; any other freezes it.
  void step(const PayloadSample& s, bool usable) noexcept;

  /// The filters start again from the next finite sample (a force the balance lacks acted).
  void restart() noexcept { restart_ = true; }

  /// Back to `payload` with P = P₀ (a payload the caller knows; the controller does not call
  /// it: a re-enable keeps the estimate, the device still carries that payload).
  void reset(double payload) noexcept;
  /// A payload measured at rest (a release hold's current): the estimate is `payload` with
  /// P = P₀, and the filters start at rest on its balance, y = m_p g, φ = g (gravity g [m/s²]),
  /// so that the samples after it move the estimate through the low-pass, not at once.
  void seed(double payload, double gravity) noexcept;

  /// m̂ in [0, payload_max] [kg].
  double estimate() const noexcept;
  /// The sample's force balance less what payload m explains [N]:
  /// K_f i + f_h − M (a + g) − τ_f − m (p a + g).
  static double residual(const PayloadSample& s, double m) noexcept;
  /// At least one sample has updated the estimate since create() or reset().
  bool updated() const noexcept { return weight_ > 0.0; }
  /// m̂ before the clamp to [0, payload_max] [kg]: far outside it, the balance has a cause no
  /// payload explains (a weak drive, a collision).
  double unclamped() const noexcept { return m_; }
  /// The estimate's standard deviation [kg].
  double stddev() const noexcept;
  /// The last sample did not update the estimate.
  bool frozen() const noexcept { return frozen_; }
  const Params& params() const noexcept { return params_; }

 private:
  PayloadEstimator(const Params& p, Lowpass2<2> lowpass, double payload);
  Params params_;
  Lowpass2<2> lowpass_;
  double p0_;             // P₀ = initial_stddev² [kg²]
  double m_;              // m̂, unclamped [kg]
  double p_;              // P: the covariance of m̂ per unit σ² [kg²/N²]
  double variance_{0.0};  // λ-weighted sum of e² [N²]
  double weight_{0.0};    // λ-weighted count: σ² = variance_ / weight_
  bool frozen_{true};
  bool restart_{true};  // the filters start from the next finite sample
};

}  // namespace iad
