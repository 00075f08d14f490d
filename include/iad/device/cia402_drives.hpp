#pragma once
/// Four CiA 402 drives (x, y, z, theta) on a CAN transport (can_transport.hpp: UDP or
/// SocketCAN): the master's side for the real-time loop.
///
/// Each period: poll(now) takes the frames that arrived (TPDO1/2 of each node: statusword,
/// torque, position, velocity); send(current, request, now) runs each drive's DriveMaster on its
/// newest statusword and sends every node's RPDO1/2: the controlword, CST, the target torque in
/// per mille of the rated torque (torque = K_f i), then a SYNC. Positions and velocities come
/// back in counts; counts_per_unit converts them. start_nodes() sends NMT "start remote node"
/// to each (CiA 301: PDOs flow only in Operational); no SDO is sent: the drives' PDO mapping,
/// CST mode support and 0x6007 are configured beforehand (docs/devices.md).
///
/// RT-safe after create(): poll, send and the accessors are noexcept and allocation-free.

#include <array>
#include <memory>

#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"
#include "iad/device/can_transport.hpp"
#include "iad/device/cia402.hpp"

namespace iad::device {

struct Cia402DriveParams {
  std::array<int, 4> nodes{1, 2, 3, 4};           ///< CANopen node ids of x, y, z, theta (1..127)
  Vec<4> force_constant{Vec<4>::Constant(50.0)};  ///< K_f [N/A, N·m/A]
  Vec<4> rated_torque{Vec<4>::Constant(1500.0)};  ///< 0x6076 [N, N·m]: 1000 per mille
  Vec<4> counts_per_unit{Vec<4>::Constant(1e5)};  ///< encoder counts per m (rad)
  /// CST (the current as target torque) or CSV (v_d as target velocity, the current as
  /// torque offset: the fallback for a drive without CST).
  cia402::Mode mode{cia402::Mode::CyclicSynchronousTorque};
  void validate(Validator& v) const;
};

class Cia402Drives {
 public:
  static Expected<Cia402Drives> create(const Cia402DriveParams& params,
                                       std::unique_ptr<CanTransport> transport);

  /// Takes every frame that arrived. RT-safe.
  void poll(double now) noexcept;
  /// One period's commands: the motor current per axis [A], the desired velocity [m/s, rad/s]
  /// (CSV's target), and what each drive should be.
  void send(const Vec<4>& current, const Vec<4>& velocity,
            const std::array<cia402::Request, 4>& request, double now) noexcept;
  void send(const Vec<4>& current, const std::array<cia402::Request, 4>& request,
            double now) noexcept {
    send(current, Vec<4>::Zero(), request, now);
  }
  /// The same request for every drive.
  void send(const Vec<4>& current, cia402::Request request, double now) noexcept {
    send(current, {request, request, request, request}, now);
  }
  /// Ask every drive in Fault for one fault reset.
  void reset_faults() noexcept;
  /// NMT start remote node for each drive's node. RT-safe.
  void start_nodes() noexcept;

  bool has_feedback(int axis) const noexcept { return seen_[static_cast<std::size_t>(axis)]; }
  /// Seconds since axis's newest position feedback, TPDO2 (infinite before the first).
  double feedback_age(int axis, double now) const noexcept;
  Vec<4> position() const noexcept;  ///< [m, rad]
  Vec<4> velocity() const noexcept;  ///< [m/s, rad/s]
  /// The motor current from each drive's torque actual value (TPDO1): ‰ of rated over K_f [A].
  Vec<4> current() const noexcept;
  cia402::State state(int axis) const noexcept;
  /// Every drive is in Operation enabled.
  bool enabled() const noexcept;
  const LinkHealth& health() const noexcept { return transport_->health(); }

 private:
  Cia402Drives(const Cia402DriveParams& p, std::unique_ptr<CanTransport> t)
      : params_(p), transport_(std::move(t)) {}
  Cia402DriveParams params_;
  std::unique_ptr<CanTransport> transport_;
  std::array<cia402::DriveMaster, 4> masters_{};
  std::array<cia402::DriveFeedback, 4> feedback_{};
  std::array<bool, 4> seen_{};
  std::array<double, 4> arrived_{};
  double drained_at_{-1.0};  // when a poll last took every frame waiting (-1: never)
};

}  // namespace iad::device
