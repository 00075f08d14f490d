#pragma once
/// LoadFeedback<N>: a sudden load the model does not know, on an axis that carries weight (a
/// payload dropped or attached while it moves, a weak drive), before the payload estimate has it
/// (docs/safety.md#a-sudden-load-on-z):
///
/// <pre>
///   e = v_d - v̂                              the velocity error (no position hold's v_c)
///   u += K_b dz(e, e_0),   dz(e, e_0) = sign(e) max(|e| - e_0, 0)
///   unheld: s (u + K_b dz) >= min(I_max, (1 + c_w) I_w) and s e > e_0, s = sign(g), for t_u:
///           the drive gives all it can, or more than any load of the payload range needs,
///           against the weight and the axis still falls behind its command
///   I_w = ((M + p m_max)(|g| + max(0, s a_d)) + f_c + f_v |v̂|) / K_f   what the range explains
/// </pre>
/// Within the band e_0 (above the velocity estimate's quantisation) the velocity controller's
/// own gain acts alone, so normal operation and its noise are unchanged; a load step drives the
/// error past it within a few periods and meets K_f (K_fb + K_b), until the payload estimate
/// carries it. The position holds' correction v_c (the virtual limits' hold, SOS) is no part of
/// e: they keep the gain K_fb they are designed with; through K_b the limits' hold was a position
/// loop 13 times as stiff, which made z stick and slip against its stiction near its bound, and
/// the payload estimate took the stiction for payload (docs/safety.md#a-sudden-load-on-z).
/// `unheld()` is the monitor's command-saturated condition on the axis
/// (docs/safety.md#a-sudden-load-on-z): a current at its clamp against the weight cannot be a
/// payload the drive holds. An axis with K_b = 0 is left as it is (and never unheld). Units: A,
/// m/s, s. RT-safe: step() is noexcept and allocation-free; a non-finite v̂ gives no feedback.

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad {

/// The config's `load_feedback` section, and the axes' gravity and current limit.
template <int N>
struct LoadFeedbackParams {
  Vec<N> gain{Vec<N>::Zero()};                 ///< K_b [A·s/m], >= 0; 0: off on that axis
  Vec<N> band{Vec<N>::Zero()};                 ///< e_0 [m/s], >= 0
  double unheld_time{0.02};                    ///< t_u [s], in [0, 1]
  double current_margin{0.5};                  ///< c_w, >= 0: beyond (1 + c_w) I_w
  Vec<N> gravity{Vec<N>::Zero()};              ///< g of the model: its sign is the weight's
  Vec<N> current_max{Vec<N>::Constant(30.0)};  ///< I_max [A], > 0
  /// (M + p m_max) / K_f [A·s²/m], >= 0 (power(): the model at the full payload); 0 with
  /// the others: I_w = 0, the limit I_max alone (the unheld condition needs the clamp)
  Vec<N> inertia{Vec<N>::Zero()};
  Vec<N> coulomb{Vec<N>::Zero()};  ///< f_c / K_f [A], >= 0
  Vec<N> viscous{Vec<N>::Zero()};  ///< f_v / K_f [A·s/m], >= 0

  /// The section's keys (gain, band, unheld_time, current_margin).
  void validate(Validator& v) const {
    v.non_negative("gain", gain);
    v.non_negative("band", band);
    v.in_range("unheld_time", unheld_time, 0.0, 1.0);
    v.non_negative("current_margin", current_margin);
  }
};

template <int N>
class LoadFeedback {
 public:
  using Params = LoadFeedbackParams<N>;

  struct Input {
    Vec<N> velocity{Vec<N>::Zero()};              ///< v̂ [m/s]; NaN: unknown
    Vec<N> velocity_desired{Vec<N>::Zero()};      ///< v_d [m/s]
    Vec<N> current{Vec<N>::Zero()};               ///< the velocity controller's u [A]
    double dt{0.0};                               ///< [s]
    Vec<N> acceleration_desired{Vec<N>::Zero()};  ///< a_d [m/s²]
  };
  struct Output {
    Vec<N> current{Vec<N>::Zero()};  ///< K_b dz(e, e_0), added to u [A]
    AxisMask boosted;                ///< the error beyond the band
  };

  static Expected<LoadFeedback> create(const Params& params);

  [[nodiscard]] Output step(const Input& in) noexcept;

  /// The axes that could not hold their weight for t_u, as of the last step.
  AxisMask unheld() const noexcept { return unheld_; }
  void reset() noexcept {
    unheld_ = AxisMask{};
    unheld_for_.setZero();
  }
  const Params& params() const noexcept { return params_; }

 private:
  explicit LoadFeedback(const Params& p) : params_(p) {}
  Params params_;
  AxisMask unheld_;
  Vec<N> unheld_for_{Vec<N>::Zero()};  // how long the condition has held [s]
};

}  // namespace iad
