#include "iad/device/can_transport.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "udp_socket.hpp"

namespace iad::device {

// ---- UDP
Expected<std::unique_ptr<UdpCanTransport>> UdpCanTransport::create(const std::string& host,
                                                                   int port) {
  if (host.empty() || port < 1 || port > 65535) {
    return unexpected(ErrorCode::InvalidArgument,
                      "cia402+udp: needs a host and a port in [1, 65535] (got '" + host + "', " +
                          std::to_string(port) + ")");
  }
  auto fd = connected_udp_socket("cia402+udp", host, port);
  if (!fd) return unexpected(fd.error());
  return std::unique_ptr<UdpCanTransport>(new UdpCanTransport(*fd));
}

UdpCanTransport::~UdpCanTransport() {
  if (fd_ >= 0) close(fd_);
}

void UdpCanTransport::send(std::span<const cia402::CanFrame> frames) noexcept {
  std::array<std::uint8_t, cia402::kMaxDatagram> buf{};
  const std::size_t n = cia402::encode_datagram(++sequence_, frames, buf);
  if (n > 0) (void)::send(fd_, buf.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL);
}

std::size_t UdpCanTransport::receive(std::span<cia402::CanFrame> out,
                                     std::span<double> ages) noexcept {
  std::array<std::uint8_t, cia402::kMaxDatagram> buf{};
  std::size_t count = 0;
  // the frames a full span left over, then every datagram waiting, until the span is full
  const auto take = [&]() {
    for (; pending_begin_ < pending_end_ && count < out.size(); ++pending_begin_) {
      if (count < ages.size()) ages[count] = pending_age_;
      out[count++] = pending_[pending_begin_];
    }
  };
  take();
  for (int k = 0; k < 256 && count < out.size(); ++k) {  // bounded: a flood cannot hold the loop
    double age = 0.0;
    const ssize_t n = receive_aged(fd_, buf, age);
    if (n < 0) break;
    ++health_.received;
    const auto d = cia402::decode_datagram(
        std::span<const std::uint8_t>(buf.data(), std::size_t(n)), pending_);
    if (!d) {
      ++health_.malformed;
      continue;
    }
    const auto seq = incoming_.observe(d->sequence);
    if (!seq.accept) {
      ++health_.stale;
      if (seq.late && health_.lost > 0) --health_.lost;  // it filled a gap: not lost
      continue;
    }
    health_.lost += seq.missing;
    ++health_.accepted;
    pending_begin_ = 0;
    pending_end_ = d->frames;
    pending_age_ = age;
    take();
  }
  return count;
}

// ---- SocketCAN
bool socketcan_supported() noexcept {
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return false;  // EAFNOSUPPORT (no AF_CAN), EPROTONOSUPPORT (no can-raw)
  close(fd);
  return true;
}

Expected<std::unique_ptr<SocketCanTransport>> SocketCanTransport::create(
    const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    return unexpected(ErrorCode::InvalidArgument,
                      "cia402+socketcan: '" + interface + "' is not an interface name");
  }
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    return unexpected(ErrorCode::IoError, std::string("cia402+socketcan: this kernel has no "
                                                      "SocketCAN (socket: ") +
                                              std::strerror(errno) + ")");
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface.c_str(), interface.size());
  if (ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    const int err = errno;
    close(fd);
    return unexpected(ErrorCode::InvalidArgument,
                      "cia402+socketcan: " + interface + ": " + std::strerror(err));
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    close(fd);
    return unexpected(ErrorCode::IoError,
                      "cia402+socketcan: bind " + interface + ": " + std::strerror(err));
  }
  (void)enable_receive_stamps(fd);
  return std::unique_ptr<SocketCanTransport>(new SocketCanTransport(fd));
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) close(fd_);
}

void SocketCanTransport::send(std::span<const cia402::CanFrame> frames) noexcept {
  for (const auto& f : frames) {
    can_frame c{};
    c.can_id = f.id & CAN_SFF_MASK;
    c.can_dlc = f.length;
    std::memcpy(c.data, f.data.data(), 8);
    (void)::write(fd_, &c, sizeof c);
  }
}

std::size_t SocketCanTransport::receive(std::span<cia402::CanFrame> out,
                                        std::span<double> ages) noexcept {
  std::size_t count = 0;
  while (count < out.size()) {
    can_frame c{};
    double age = 0.0;
    const ssize_t n = receive_aged(
        fd_, std::span<std::uint8_t>(reinterpret_cast<std::uint8_t*>(&c), sizeof c), age);
    if (n < 0) break;
    ++health_.received;
    // extended, remote and error frames are no PDOs of this profile
    if (n != static_cast<ssize_t>(sizeof c) ||
        (c.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) || c.can_dlc > 8) {
      ++health_.malformed;
      continue;
    }
    ++health_.accepted;
    cia402::CanFrame f;
    f.id = static_cast<std::uint16_t>(c.can_id & CAN_SFF_MASK);
    f.length = c.can_dlc;
    std::memcpy(f.data.data(), c.data, 8);
    if (count < ages.size()) ages[count] = age;
    out[count++] = f;
  }
  return count;
}

}  // namespace iad::device
