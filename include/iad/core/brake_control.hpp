#pragma once
/// BrakeControl<N>: SBC of IEC 61800-5-2, the holding-brake outputs (docs/safety.md).
///
/// <pre>
///   brake_i = has_brake_i and wanted_i          (wanted: the controller's reasons, below)
///   holds_i    = brake commanded for >= t_b      (the brake holds: the current may go)
///   released_i = brake released for >= t_b      (the brake is open: the axis may move)
/// </pre>
/// The controller wants a brake in STO, while frames are invalid or the axis unmeasured, at
/// once on an axis that moves by itself in a stop, before the current of a braked SS1 axis
/// goes, and before enable until the drive holds the model's gravity. A brake is never
/// released in a period whose frame was not measured. t_b = brake_engage_time [s].
/// RT-safe.

#include "iad/core/expected.hpp"
#include "iad/core/status.hpp"
#include "iad/core/types.hpp"

namespace iad {

template <int N>
class BrakeControl {
 public:
  struct Output {
    AxisMask brake;     ///< commanded this period
    AxisMask holds;     ///< commanded for at least brake_engage_time
    AxisMask released;  ///< not commanded for at least brake_engage_time
  };

  /// has_brake: the axes with a brake; engage_time: t_b [s], in [0, 1].
  static Expected<BrakeControl> create(AxisMask has_brake, double engage_time);

  /// wanted: the axes that need their brake; measured: the frame was measured (a brake is
  /// never released otherwise); dt: the time since the last step [s].
  [[nodiscard]] Output step(AxisMask wanted, bool measured, double dt) noexcept;

  /// Every brake engaged and holding (a device at power-up).
  void engage_all() noexcept;

  AxisMask has_brake() const noexcept { return has_brake_; }
  AxisMask commanded() const noexcept { return commanded_; }

 private:
  BrakeControl(AxisMask has_brake, double t) : has_brake_(has_brake), engage_time_(t) {}
  AxisMask has_brake_;
  double engage_time_;
  AxisMask commanded_;
  Vec<N> since_{Vec<N>::Zero()};  // time in the current brake state [s]
};

}  // namespace iad
