#pragma once
/// PayloadSupervisor<N>: the payload online on the axis that carries the weight (z), and what
/// the estimate changes (docs/control_law.md#the-payload-online):
///
/// <pre>
///   the sample: i[k-1], v̂, â = (v̂ - v̂[k-1]) / dt, the conditioned handle force, τ_f(v̂)
///   a brake that holds or a current still ramping up: a force the balance lacks; nothing of
///     the period is used and the estimator's filters start again from the next sample
///   used only if: the sample is new and accepted, v̂ finite, |i| < 0.95 I_max, no fault
///     latched, and it is informative: the axis has moved beyond the friction's transition
///     (|v̂| >= 3/α) for 1/f_lp, or the residual averaged over 50 ms is beyond ±f_c
///   the model's payload: m_model += clamp(m̂ - m_model, ±rate_max dt)
///   a release hold's seed i_s (the current that holds the load once the brake is open), F_h the
///   handle force of that period (0 if not finite):
///     m̂ = m_model = clamp((K_f i_s + F_h) / g - M, 0, m_max), the estimator and its filters start
///     there (PayloadEstimator::seed)
///   the standstill window: w = w_ss + min(w_max - w_ss, κ σ_peak)       (w_ss > 0 only)
///     σ_peak: the largest σ of the estimate since it last settled (σ < σ_settled: the travel
///     is measured anew, w = w_ss); an unclamped m̂ outside [-50 %, 150 %] of the range is no
///     payload (a weak drive, a collision): w = w_ss
/// </pre>
/// The stage owns the estimator and the state of its supervision; the controller applies its
/// output: the model's payload, the detectors' window. Off (payload_estimation.enabled false)
/// or without a weight-carrying axis it does nothing. RT-safe: step() is noexcept and
/// allocation-free.

#include <limits>

#include "iad/core/command_limits.hpp"
#include "iad/core/dynamics_model.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/payload_estimator.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"

namespace iad {

template <int N>
struct PayloadSupervisorParams {
  PayloadEstimationParams estimation;        ///< the config's payload_estimation section
  DecoupledAxesParams<N> model;              ///< the model at create(): masses, friction, gravity
  DriveParams<N> drive;                      ///< K_f, I_max
  Vec<N> standstill_window{Vec<N>::Zero()};  ///< w_ss per axis (safety.standstill_window) [m]
};

template <int N>
class PayloadSupervisor {
 public:
  using Params = PayloadSupervisorParams<N>;

  struct Input {
    Vec<N> velocity{Vec<N>::Zero()};      ///< v̂ [m/s]; NaN: unknown
    AxisMask new_sample;                  ///< the position sample is accepted and new
    Vec<N> last_current{Vec<N>::Zero()};  ///< i[k-1], delivered over the last period [A]
    Vec<N> force{Vec<N>::Zero()};         ///< the conditioned handle force [N]
    AxisMask held;        ///< a brake holds or the current ramps up: the balance lacks a force
    bool latched{false};  ///< a fault is latched: the device is being stopped
    /// a release hold's seed: the current holding the load [A]; NaN: none (PowerStage::seed)
    Vec<N> seed{Vec<N>::Constant(std::numeric_limits<double>::quiet_NaN())};
    double dt{0.0};  ///< the time since the last step [s], > 0
  };
  struct Output {
    int axis{-1};                   ///< the weight-carrying axis; -1: nothing to apply
    bool updated{false};            ///< the model's payload moved on: set it
    double payload{0.0};            ///< the model's payload from now on [kg]
    bool rearm{false};              ///< the standstill travel is measured anew
    double standstill_window{0.0};  ///< the axis's window from the next period [m]; 0: as is
  };

  static Expected<PayloadSupervisor> create(const Params& params, double period);

  /// One period; `model` gives the friction at v̂.
  [[nodiscard]] Output step(const Input& in, const DynamicsModel<N>& model) noexcept;

  /// The payload the model carries [kg] (the config's until the estimate moves it).
  double model_payload() const noexcept { return model_payload_; }
  const PayloadEstimator& estimator() const noexcept { return estimator_; }
  const Params& params() const noexcept { return params_; }

 private:
  PayloadSupervisor(const Params& p, PayloadEstimator e);
  Params params_;
  PayloadEstimator estimator_;
  int axis_{-1};               // the axis that carries the weight, -1: none
  double velocity_{0.0};       // its v̂ last period [m/s]
  double sigma_peak_{0.0};     // the estimate's largest σ since it settled [kg]
  double residual_{0.0};       // the force balance's residual, averaged over 50 ms [N]
  double moving_{0.0};         // how long the axis has moved beyond the friction's transition [s]
  double model_payload_{0.0};  // the payload the model carries [kg]
};

}  // namespace iad
