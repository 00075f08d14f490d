#include "iad/core/brake_control.hpp"

#include "iad/core/validation.hpp"

namespace iad {

template <int N>
Expected<BrakeControl<N>> BrakeControl<N>::create(AxisMask has_brake, double engage_time) {
  Validator v;
  v.in_range("brake_engage_time", engage_time, 0.0, 1.0);
  if (!v.ok()) return unexpected(v.to_error("brake control"));
  BrakeControl b(has_brake, engage_time);
  b.engage_all();
  return b;
}

template <int N>
void BrakeControl<N>::engage_all() noexcept {
  commanded_ = has_brake_;
  since_.setConstant(engage_time_);
}

template <int N>
typename BrakeControl<N>::Output BrakeControl<N>::step(AxisMask wanted, bool measured,
                                                       double dt) noexcept {
  constexpr double eps = 1e-9;  // the timers add up periods
  Output out;
  for (int i = 0; i < N; ++i) {
    if (!has_brake_.test(i)) {
      out.released.set(i);
      continue;
    }
    const bool was = commanded_.test(i);
    const bool now = wanted.test(i) || (was && !measured);
    since_[i] = now == was ? since_[i] + dt : 0.0;
    if (now) {
      out.brake.set(i);
      if (since_[i] >= engage_time_ - eps) out.holds.set(i);
    } else if (since_[i] >= engage_time_ - eps) {
      out.released.set(i);
    }
  }
  commanded_ = out.brake;
  return out;
}

template class BrakeControl<1>;
template class BrakeControl<2>;
template class BrakeControl<3>;
template class BrakeControl<4>;
template class BrakeControl<6>;

}  // namespace iad
