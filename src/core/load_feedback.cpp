#include "iad/core/load_feedback.hpp"

#include <cmath>

namespace iad {

template <int N>
Expected<LoadFeedback<N>> LoadFeedback<N>::create(const Params& params) {
  Validator v;
  params.validate(v);
  v.finite("gravity", params.gravity);
  v.positive("current_max", params.current_max);
  v.non_negative("inertia", params.inertia);
  v.non_negative("coulomb", params.coulomb);
  v.non_negative("viscous", params.viscous);
  if (!v.ok()) return unexpected(v.to_error("load feedback"));
  return LoadFeedback(params);
}

template <int N>
typename LoadFeedback<N>::Output LoadFeedback<N>::step(const Input& in) noexcept {
  constexpr double eps = 1e-9;  // the timer adds up periods
  Output out;
  for (int i = 0; i < N; ++i) {
    const double kb = params_.gain[i];
    if (!(kb > 0.0)) continue;                                 // off: never unheld
    const double e = in.velocity_desired[i] - in.velocity[i];  // not the holds' v_c
    if (!std::isfinite(e)) {
      unheld_for_[i] = 0.0;
      unheld_.bits &= ~(1u << i);
      continue;
    }
    const double e0 = params_.band[i];
    const double beyond = std::fabs(e) - e0;
    if (beyond > 0.0) {
      out.current[i] = kb * (e > 0.0 ? beyond : -beyond);
      out.boosted.set(i);
    }
    // behind its command against the weight, with the drive at its clamp or beyond what any
    // load of the range needs (only then is I_w worth computing)
    const double s = sign(params_.gravity[i]);
    bool unheld = false;
    if (s != 0.0 && s * e > e0) {
      // fmax: a NaN a_d gives no acceleration term
      const double explained =
          params_.inertia[i] *
              (std::fabs(params_.gravity[i]) + std::fmax(0.0, s * in.acceleration_desired[i])) +
          params_.coulomb[i] + params_.viscous[i] * std::fabs(in.velocity[i]);
      const double limit = explained > 0.0 ? std::fmin(params_.current_max[i],
                                                       (1.0 + params_.current_margin) * explained)
                                           : params_.current_max[i];
      unheld = s * (in.current[i] + out.current[i]) >= limit;
    }
    unheld_for_[i] = unheld ? unheld_for_[i] + in.dt : 0.0;
    if (unheld && unheld_for_[i] >= params_.unheld_time - eps) {
      unheld_.set(i);
    } else {
      unheld_.bits &= ~(1u << i);
    }
  }
  return out;
}

template class LoadFeedback<1>;
template class LoadFeedback<2>;
template class LoadFeedback<3>;
template class LoadFeedback<4>;
template class LoadFeedback<6>;

}  // namespace iad
