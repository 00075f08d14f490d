#pragma once
// What a socket of this process that the test does not own holds (a link's, which the link does
// not show): found by its address, its queued bytes read without taking any datagram. For the
// tests that age a datagram: on a loaded machine the kernel may queue a datagram sent on
// loopback well after the send, so a test awaits it in the socket before it lets time pass; and
// it may turn receive stamps on late (ReceiveStamps). Bounded waits only.
#include <arpa/inet.h>
#include <linux/sock_diag.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

namespace iad::test {

/// The descriptor of this process's socket bound to `address` (IPv4), or -1.
inline int socket_bound_to(const sockaddr_in& address) {
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) {
    const int fd = std::atoi(e.path().filename().c_str());
    sockaddr_in a{};
    socklen_t len = sizeof a;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0 && a.sin_family == AF_INET &&
        a.sin_port == address.sin_port && a.sin_addr.s_addr == address.sin_addr.s_addr)
      return fd;
  }
  return -1;
}

/// The receive memory the datagrams queued in socket `fd` take (SO_MEMINFO), in bytes.
inline std::uint32_t queued_bytes(int fd) {
  std::array<std::uint32_t, SK_MEMINFO_VARS> m{};
  socklen_t len = sizeof m;
  if (getsockopt(fd, SOL_SOCKET, SO_MEMINFO, m.data(), &len) != 0) return 0;
  return m[SK_MEMINFO_RMEM_ALLOC];
}

/// Waits (5 s at most) until socket `fd` holds at least `bytes` of datagrams.
inline bool await_queued(int fd, std::uint32_t bytes) {
  const auto t0 = std::chrono::steady_clock::now();
  while (queued_bytes(fd) < bytes &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  return queued_bytes(fd) >= bytes;
}

/// While it lives the kernel stamps datagrams as they arrive (SO_TIMESTAMPNS), which it has
/// awaited: a socket that asks for stamps turns them on for the whole system, but the kernel does
/// that later, from a worker that a loaded machine holds up, and until then a datagram is stamped
/// when it is read (its age 0). It keeps a stamping socket of its own open meanwhile.
class ReceiveStamps {
 public:
  ReceiveStamps() {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    const int on = 1;
    if (fd_ < 0 || setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0 ||
        bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0)
      return;
    const auto t0 = std::chrono::steady_clock::now();
    while (!on_ && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5)) {
      const char probe = 1;
      sendto(fd_, &probe, 1, 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
      if (!await_queued(fd_, 1)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      on_ = age_of_next() >= 0.001;  // stamped when it came, not when read
    }
  }
  ~ReceiveStamps() {
    if (fd_ >= 0) close(fd_);
  }
  ReceiveStamps(const ReceiveStamps&) = delete;
  ReceiveStamps& operator=(const ReceiveStamps&) = delete;
  bool on() const { return on_; }

 private:
  double age_of_next() {
    char byte = 0;
    iovec io{&byte, 1};
    alignas(cmsghdr) std::uint8_t control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_iov = &io;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    if (recvmsg(fd_, &msg, MSG_DONTWAIT) < 0) return 0.0;
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      return static_cast<double>(now.tv_sec - stamp.tv_sec) +
             1e-9 * static_cast<double>(now.tv_nsec - stamp.tv_nsec);
    }
    return 0.0;
  }
  int fd_{-1};
  bool on_{false};
};

}  // namespace iad::test
