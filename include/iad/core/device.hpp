#pragma once
/// Device<N>: what the controller drives, simulated or real
/// (docs/design.md#the-parts-and-who-may-use-whom).
///
/// The real-time loop calls read() at the start of each period, runs Controller::step and
/// calls write() with the command. A simulated device also implements advance(), which moves
/// its physics on by one period; a real device moves on by itself.

#include "iad/core/frames.hpp"

namespace iad {

template <int N>
class Device {
 public:
  virtual ~Device() = default;
  /// The latest sensor frame. RT-safe.
  virtual SensorFrame<N> read() noexcept = 0;
  /// Sends a command to the drives; it takes effect as the device's drives define. RT-safe.
  virtual void write(const CommandFrame<N>& command) noexcept = 0;
  /// Control period the device expects [s].
  virtual double period() const noexcept = 0;
};

}  // namespace iad
