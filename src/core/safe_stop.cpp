#include "iad/core/safe_stop.hpp"

#include <cmath>

namespace iad {

template <int N>
Expected<SafeStop<N>> SafeStop<N>::create(const Params& params) {
  Validator v;
  v.non_negative("standstill_velocity", params.standstill_velocity);
  v.non_negative("stop_settle_time", params.settle_time);
  v.positive("sos_window", params.sos_window);
  if (!v.ok()) return unexpected(v.to_error("safe stop"));
  return SafeStop(params);
}

template <int N>
void SafeStop<N>::reset() noexcept {
  state_.fill(AxisStop::Normal);
  function_.fill(StopFunction::Warn);
  settle_.setZero();
  restart_ = runaway_ = engaged_ = AxisMask{};
}

template <int N>
typename SafeStop<N>::Output SafeStop<N>::step(const Input& in) noexcept {
  Output out;
  for (int i = 0; i < N; ++i) {
    const auto a = static_cast<std::size_t>(i);
    const StopFunction req = in.request[a];
    AxisStop& s = state_[a];
    const bool measured = in.measured.test(i);
    const bool restart = restart_.test(i);
    auto start_ramp = [&] {
      s = AxisStop::Ramping;
      settle_[i] = 0.0;
      if (measured) {
        out.started.set(i);
        if (restart) out.resync.set(i);
        restart_.bits &= ~(1u << i);
      } else {
        restart_.set(i);  // started once the axis is measured again
      }
    };

    if (req == StopFunction::Warn) {
      if (s != AxisStop::Normal) out.resumed.set(i);
      s = AxisStop::Normal;
    } else if (req == StopFunction::STO) {
      s = AxisStop::TorqueOff;
    } else {
      function_[a] = req > function_[a] || s == AxisStop::Normal ? req : function_[a];
      const bool still = measured && std::fabs(in.velocity[i]) <= params_.standstill_velocity[i];
      switch (s) {
        case AxisStop::Normal:
          start_ramp();
          break;
        case AxisStop::Ramping:
          if (restart && measured) {
            start_ramp();
          } else if (measured && in.ramp_done.test(i)) {
            // the ramp has come to zero: hold the position where the device is
            s = AxisStop::Holding;
            hold_position_[i] = in.position[i];
            settle_[i] = 0.0;
            engaged_.bits &= ~(1u << i);
          }
          break;
        case AxisStop::Holding:
          if (restart && measured) {
            start_ramp();
            break;
          }
          // at rest for the settle time: SOS is engaged (its window watched), SS1 goes on
          settle_[i] = still ? settle_[i] + in.dt : 0.0;
          if (settle_[i] >= params_.settle_time) engaged_.set(i);
          if (engaged_.test(i) && measured &&
              std::fabs(in.position[i] - hold_position_[i]) > params_.sos_window[i]) {
            out.sos_violation.set(i);
            start_ramp();  // pushed out of its window: resist again, from the measured state
          }
          break;
        case AxisStop::TorqueOff:
        case AxisStop::Unmeasured:  // a report's state, never the stop's
          break;
      }
      // SS1 ends in STO once SOS is engaged, a braked axis when its brake holds; an axis that
      // carries a weight without a brake keeps its SOS
      if (s == AxisStop::Holding && engaged_.test(i) && function_[a] == StopFunction::SS1 &&
          !params_.keep_power.test(i)) {
        if (!params_.brake.test(i)) {
          s = AxisStop::TorqueOff;
        } else {
          out.brake.set(i);
          if (in.brake_holds.test(i)) s = AxisStop::TorqueOff;
        }
      }
    }
    if (s == AxisStop::Normal || s == AxisStop::TorqueOff) restart_.bits &= ~(1u << i);
    if (s == AxisStop::Normal) {
      function_[a] = StopFunction::Warn;
      runaway_.bits &= ~(1u << i);
    } else if (in.moved.test(i)) {
      runaway_.set(i);
    }
    if (runaway_.test(i) && params_.brake.test(i)) out.brake.set(i);
    if (runaway_.test(i)) out.runaway.set(i);
    out.state[a] = s;
  }
  out.hold_position = hold_position_;
  return out;
}

template class SafeStop<1>;
template class SafeStop<2>;
template class SafeStop<3>;
template class SafeStop<4>;
template class SafeStop<6>;

}  // namespace iad
