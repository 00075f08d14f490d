#pragma once
/// IdealDevice<N>: the device that is exactly what the controller commands, with no dynamics of
/// its own. After a command it is where the command puts it: the next frame's position is the
/// command's reference x_ref and its velocity v_d (or the velocity the chain plans for the next
/// period, v_d + T a_d). Frames are taken at t_k = k T; the operator's force is the caller's.
///
/// One period, as with SimulatedDevice:
/// <pre>
///   apply_operator_force(f[k]);  frame = read();  command = controller.step(frame);
///   write(command);              x = x_ref, v = v_d (Desired) or v_d + T a_d (Planned)
///   advance();                   t = (k + 1) T
/// </pre>
/// For what looks at the controller's own chain without a plant: the shaping experiments, the
/// variable admittance's push, the tests and the benchmarks of the controller.
/// RT-safe: header-only, noexcept, allocation-free.

#include <cstdint>

#include "iad/core/device.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/types.hpp"

namespace iad::sim {

/// The velocity an ideal device measures after a command.
enum class IdealVelocity {
  Desired,  ///< v_d[k], the command's
  Planned,  ///< v_d[k] + T a_d[k] = v_d[k + 1], the chain's next velocity
};

template <int N>
class IdealDevice final : public Device<N> {
 public:
  /// At rest at `position` [m or rad], at t = 0, with a measured velocity.
  explicit IdealDevice(double period, const Vec<N>& position = Vec<N>::Zero(),
                       IdealVelocity velocity = IdealVelocity::Desired) noexcept
      : period_(period), velocity_(velocity) {
    frame_.position = position;
    frame_.has_velocity = true;
  }

  SensorFrame<N> read() noexcept override { return frame_; }
  /// The device goes where the command puts it: x = x_ref, v = v_d (or v_d + T a_d).
  void write(const CommandFrame<N>& command) noexcept override {
    frame_.position = command.position_reference;
    frame_.velocity =
        velocity_ == IdealVelocity::Desired
            ? command.velocity_desired
            : Vec<N>(command.velocity_desired + period_ * command.acceleration_desired);
  }
  double period() const noexcept override { return period_; }

  /// The operator's force in the coming frames [N or N·m per axis].
  void apply_operator_force(const Vec<N>& force) noexcept { frame_.force = force; }
  /// The next period: t = (k + 1) T.
  void advance() noexcept {
    ++periods_;
    frame_.time = static_cast<double>(periods_) * period_;
  }

  /// The frame read() gives, for a caller that spoils or ages it (a NaN, an old sample).
  SensorFrame<N>& frame() noexcept { return frame_; }
  const SensorFrame<N>& frame() const noexcept { return frame_; }
  /// k, the periods advanced.
  std::int64_t periods() const noexcept { return periods_; }

 private:
  double period_;
  IdealVelocity velocity_;
  SensorFrame<N> frame_;
  std::int64_t periods_{0};
};

}  // namespace iad::sim
