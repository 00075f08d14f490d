#include "udp_socket.hpp"

#include <netdb.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace iad::device {

Expected<int> connected_udp_socket(const char* what, const std::string& host, int port) {
  const std::string name(what);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const std::string p = std::to_string(port);
  if (const int rc = getaddrinfo(host.c_str(), p.c_str(), &hints, &found); rc != 0) {
    return unexpected(ErrorCode::InvalidArgument,
                      name + ": " + host + ": " + std::string(gai_strerror(rc)));
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    freeaddrinfo(found);
    return unexpected(ErrorCode::IoError, name + ": socket: " + std::strerror(errno));
  }
  const int rc = connect(fd, found->ai_addr, found->ai_addrlen);
  const int err = errno;
  freeaddrinfo(found);
  if (rc != 0) {
    close(fd);
    return unexpected(ErrorCode::IoError,
                      name + ": connect " + host + ":" + p + ": " + std::strerror(err));
  }
  (void)enable_receive_stamps(fd);  // without them a sample's age counts from the poll
  return fd;
}

bool enable_receive_stamps(int fd) noexcept {
  const int on = 1;
  return setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0;
}

ssize_t receive_aged(int fd, std::span<std::uint8_t> buf, double& age) noexcept {
  iovec io{buf.data(), buf.size()};
  alignas(cmsghdr) std::uint8_t control[CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &io;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd, &msg, MSG_DONTWAIT);
  age = 0.0;
  if (n < 0) return n;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
    timespec stamp{}, now{};
    std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
    clock_gettime(CLOCK_REALTIME, &now);  // the stamps' clock
    const double a = static_cast<double>(now.tv_sec - stamp.tv_sec) +
                     1e-9 * static_cast<double>(now.tv_nsec - stamp.tv_nsec);
    age = std::clamp(a, 0.0, 1.0);  // a stepped wall clock gives no absurd age
  }
  return n;
}

}  // namespace iad::device
