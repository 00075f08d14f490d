#include "iad/core/load_feedback.hpp"

#include <cmath>

namespace iad {

template <int N>
Expected<LoadFeedback<N>> LoadFeedback<N>::create(const Params& params) {
  Validator v;
  params.validate(v);
  v.finite("gravity", params.gravity);
  v.positive("current_max", params.current_max);
  if (!v.ok()) return unexpected(v.to_error("load feedback"));
  return LoadFeedback(params);
}

template <int N>
typename LoadFeedback<N>::Output LoadFeedback<N>::step(const Input& in) noexcept {
  constexpr double eps = 1e-9;  // the timer adds up periods
  Output out;
  for (int i = 0; i < N; ++i) {
    const double kb = params_.gain[i];
    const double e = in.velocity_desired[i] - in.velocity[i] + in.velocity_correction[i];
    if (!(kb > 0.0) || !std::isfinite(e)) {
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
    // the drive at its clamp against the weight while the axis falls behind its command
    const double s = sign(params_.gravity[i]);
    const bool unheld =
        s != 0.0 && s * (in.current[i] + out.current[i]) >= params_.current_max[i] && s * e > e0;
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
