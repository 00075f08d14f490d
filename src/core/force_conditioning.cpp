#include "iad/core/force_conditioning.hpp"

#include <cmath>

namespace iad {

template <int N>
void ForceConditioningParams<N>::validate(Validator& v, double period) const {
  ForceBiasParams<N>::validate(v);
  v.non_negative("deadband", deadband);
  v.cutoff("lowpass_hz", lowpass_hz, period);
  v.check(yaw_axis == -1 || (N >= 3 && yaw_axis >= 2 && yaw_axis < N), "yaw_axis",
          "must be -1 (off) or the index of a rotation axis other than 0 and 1 (got " +
              std::to_string(yaw_axis) + ")");
}

template <int N>
Expected<ForceConditioning<N>> ForceConditioning<N>::create(const Params& params, double period) {
  Validator v;
  params.validate(v, period);
  if (!v.ok()) return unexpected(v.to_error("force conditioning"));
  auto lp = Lowpass2<N>::create(params.lowpass_hz, period);
  if (!lp) return unexpected(lp.error());
  ForceConditioning fc(params, *lp);
  fc.reset();
  return fc;
}

template <int N>
void ForceConditioning<N>::reset() noexcept {
  lowpass_.reset(Vec<N>::Zero());
}

template <int N>
typename ForceConditioning<N>::Output ForceConditioning<N>::step(const Vec<N>& force,
                                                                 const Vec<N>& position) noexcept {
  Output out;
  Vec<N> f;
  // reject non-finite axes: they contribute zero force
  for (int i = 0; i < N; ++i) {
    if (std::isfinite(force[i])) {
      f[i] = force[i];
    } else {
      f[i] = 0.0;
      out.flags.invalid.set(i);
    }
  }

  // rotate the horizontal components from the sensor frame to the base frame (C1)
  if constexpr (N >= 3) {
    if (params_.yaw_axis >= 0) {
      const double yaw = position[params_.yaw_axis];
      if (std::isfinite(yaw)) {
        const double c = std::cos(yaw), s = std::sin(yaw);
        const double f0 = c * f[0] - s * f[1];
        const double f1 = s * f[0] + c * f[1];
        f[0] = f0;
        f[1] = f1;
      } else {
        f[0] = f[1] = 0.0;
        out.flags.invalid.set(0);
        out.flags.invalid.set(1);
      }
    }
  }

  // continuous dead band (C2)
  for (int i = 0; i < N; ++i) {
    const double db = params_.deadband[i];
    if (db > 0.0) f[i] = sign(f[i]) * std::fmax(std::fabs(f[i]) - db, 0.0);
  }

  // low-pass (C3); an invalid axis restarts from rest
  out.force = lowpass_.step(f);
  for (int i = 0; i < N; ++i) {
    if (out.flags.invalid.test(i)) {
      lowpass_.reset_axis(i, 0.0);
      out.force[i] = 0.0;
    }
  }
  return out;
}

template struct ForceConditioningParams<1>;
template struct ForceConditioningParams<2>;
template struct ForceConditioningParams<3>;
template struct ForceConditioningParams<4>;
template struct ForceConditioningParams<6>;
template class ForceConditioning<1>;
template class ForceConditioning<2>;
template class ForceConditioning<3>;
template class ForceConditioning<4>;
template class ForceConditioning<6>;

}  // namespace iad
