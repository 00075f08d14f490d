#pragma once
/// CAN frames in and out, without knowing what they carry: the transports the CiA 402 drives
/// sit on (cia402_drives.hpp). Non-blocking: send() never waits, receive() returns what arrived.
///
/// - UdpCanTransport: every cycle's frames in one datagram (cia402_pdo.hpp's framing, with a
///   sequence) to one endpoint that serves several nodes: a gateway or `iadctl emulate drives`.
/// - SocketCanTransport: Linux SocketCAN (CAN_RAW), one write per frame; compiled everywhere,
///   usable where the kernel has CAN (socketcan_supported()).
///
/// RT-safe after create(): send, receive and health are noexcept and allocation-free.

#include <cstddef>
#include <memory>
#include <span>
#include <string>

#include "iad/core/expected.hpp"
#include "iad/device/cia402_pdo.hpp"
#include "iad/device/netft_client.hpp"
#include "iad/device/netft_rdt.hpp"

namespace iad::device {

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  /// This cycle's frames. RT-safe.
  virtual void send(std::span<const cia402::CanFrame> frames) noexcept = 0;
  /// The frames that arrived since the last call, at most out.size(), in order: how many (fewer
  /// than out.size() when no more are waiting; the rest come at the next call, none is lost);
  /// ages[k] (when ages has room) is how long ago frame k was received [s], by the kernel's
  /// stamp. RT-safe.
  virtual std::size_t receive(std::span<cia402::CanFrame> out, std::span<double> ages) noexcept = 0;
  std::size_t receive(std::span<cia402::CanFrame> out) noexcept { return receive(out, {}); }
  /// Datagrams or frames received, lost, stale, malformed.
  virtual const LinkHealth& health() const noexcept = 0;
};

class UdpCanTransport final : public CanTransport {
 public:
  static Expected<std::unique_ptr<UdpCanTransport>> create(const std::string& host, int port);
  ~UdpCanTransport() override;
  void send(std::span<const cia402::CanFrame> frames) noexcept override;
  using CanTransport::receive;
  std::size_t receive(std::span<cia402::CanFrame> out, std::span<double> ages) noexcept override;
  const LinkHealth& health() const noexcept override { return health_; }

 private:
  explicit UdpCanTransport(int fd) : fd_(fd) {}
  int fd_{-1};
  std::uint32_t sequence_{0};
  // the frames of a datagram that did not fit the caller's span: the next receive's first
  std::array<cia402::CanFrame, cia402::kMaxFrames> pending_{};
  std::size_t pending_begin_{0}, pending_end_{0};
  double pending_age_{0.0};
  rdt::SequenceTracker incoming_;
  LinkHealth health_;
};

/// Whether this kernel has SocketCAN (PF_CAN raw sockets); false where AF_CAN is unsupported.
bool socketcan_supported() noexcept;

class SocketCanTransport final : public CanTransport {
 public:
  /// A raw CAN socket bound to `interface` (e.g. "can0"), non-blocking. Errors: no SocketCAN
  /// in the kernel, no such interface.
  static Expected<std::unique_ptr<SocketCanTransport>> create(const std::string& interface);
  ~SocketCanTransport() override;
  void send(std::span<const cia402::CanFrame> frames) noexcept override;
  using CanTransport::receive;
  std::size_t receive(std::span<cia402::CanFrame> out, std::span<double> ages) noexcept override;
  const LinkHealth& health() const noexcept override { return health_; }

 private:
  explicit SocketCanTransport(int fd) : fd_(fd) {}
  int fd_{-1};
  LinkHealth health_;
};

}  // namespace iad::device
