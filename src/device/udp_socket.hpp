#pragma once
// Sockets of the device links. connected_udp_socket: a non-blocking UDP socket connected to
// HOST:PORT (only that peer's datagrams arrive, and send() needs no address), with kernel
// receive stamps on; errors name the link (`what`). Not RT code. receive_aged: one datagram
// (or CAN frame) and how long ago the kernel received it. RT-safe.
#include <sys/types.h>

#include <cstdint>
#include <span>
#include <string>

#include "iad/core/expected.hpp"

namespace iad::device {

Expected<int> connected_udp_socket(const char* what, const std::string& host, int port);

/// Asks the kernel to stamp each received datagram (SO_TIMESTAMPNS); false if it refuses.
bool enable_receive_stamps(int fd) noexcept;

/// recv(MSG_DONTWAIT) into buf; age [s] is now minus the kernel's receive stamp (0 when the
/// socket has no stamps). Returns recv's result. RT-safe: no allocation.
ssize_t receive_aged(int fd, std::span<std::uint8_t> buf, double& age) noexcept;

}  // namespace iad::device
