// Four CiA 402 drives over UDP against the drive emulator, a separate process (`iadctl emulate
// drives`) with the simulated device behind it: the master enables them by the profile's
// sequence, a torque command moves the device, and a silent master makes the drives' watchdog
// quick-stop them to rest and remove torque (abort connection option 3, quick stop option code
// 2), measured on the emulator's feedback; the master's quick stop of one drive with option
// code 6 stops it on its ramp and holds it in Quick stop active, whatever torque is sent, until
// enable operation takes it back (transition 16); a backlog larger than the caller's span comes
// whole. Bounded loops only.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "emulator_process.hpp"
#include "iad/core/paper_params.hpp"
#include "iad/device/cia402_drives.hpp"
#include "iad/sim/plant.hpp"
#include "socket_queue.hpp"

namespace {

namespace c4 = iad::device::cia402;

using iad::test::await_queued;
using iad::test::queued_bytes;
using iad::test::socket_bound_to;

TEST(Cia402Link, TheEmulatedDrivesEnableMoveAndQuickStopWhenTheMasterFallsSilent) {
  // this thread is the master, a cycle every 2 ms: as a loop, under SCHED_FIFO where granted (a
  // master held up for 25 cycles would be the watchdog's too early)
  const iad::test::FifoScope fifo(iad::test::kPollerPriority);
  Emulator e("drives", {"--config", IAD_SOURCE_DIR "/configs/iad4.yaml", "--watchdog-periods", "25",
                        "--quick-stop-option", "2"});
  ASSERT_GT(e.port, 0) << "the emulator printed no port";
  // the paper's controller's drives (configs/iad4.yaml), rated K_f I_max as the emulator's
  const iad::ControllerParams<4> paper = iad::paper_controller_params();
  iad::device::Cia402DriveParams p;
  p.force_constant = paper.drive.force_constant;
  p.rated_torque = paper.drive.force_constant.cwiseProduct(paper.drive.current_max);
  auto t = iad::device::UdpCanTransport::create("127.0.0.1", e.port);
  ASSERT_TRUE(t) << t.error().message;
  auto d = iad::device::Cia402Drives::create(p, std::move(*t));
  ASSERT_TRUE(d) << d.error().message;
  // z holds its weight: 150 kg at 200 N/A
  const iad::Vec<4> hold(0.0, 0.0, paper.model.mass[2] * 9.81 / paper.drive.force_constant[2], 0.0);
  // out of boot-up the nodes are pre-operational (CiA 301): RPDOs are ignored, no TPDO comes
  const auto t_pre = Clock::now();
  while (seconds_since(t_pre) < 0.1) {
    d->poll(seconds_since(t_pre));
    d->send(hold, c4::Request::Enable, seconds_since(t_pre));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  for (int i = 0; i < 4; ++i)
    EXPECT_FALSE(d->has_feedback(i)) << "no PDO before NMT start";
  ASSERT_TRUE(e.process.wait_for("listening", 0.1));
  EXPECT_EQ(e.process.output().find("nmt operational"), std::string::npos);
  d->start_nodes();
  ASSERT_TRUE(e.process.wait_for("node 4 nmt operational", 1.0)) << e.process.output();
  const auto t0 = Clock::now();
  double enabled_at = -1.0;
  iad::Vec<4> start = iad::Vec<4>::Zero();
  while (seconds_since(t0) < 3.0) {
    const double now = seconds_since(t0);
    d->poll(now);
    if (enabled_at < 0.0 && d->enabled()) {
      enabled_at = now;
      start = d->position();
    }
    iad::Vec<4> current = hold;
    if (enabled_at >= 0.0 && now - enabled_at < 1.0) current[0] = 5.0;  // 250 N on x for 1 s
    d->send(current, c4::Request::Enable, now);
    if (enabled_at >= 0.0 && now - enabled_at > 1.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_GE(enabled_at, 0.0) << "the drives never reached Operation enabled";
  EXPECT_LT(enabled_at, 0.2);
  const iad::Vec<4> moved = d->position() - start;
  EXPECT_GT(moved[0], 0.05) << "250 N for 1 s moves 507 kg against friction";
  EXPECT_GT(d->velocity()[0], 0.05);
  EXPECT_LT(std::fabs(moved[2]), 0.01) << "z holds";
  EXPECT_EQ(d->health().malformed, 0u);
  // the master falls silent (it keeps listening): quick stop, then no torque, at rest
  const double silent_from = seconds_since(t0);
  bool saw_quick_stop = false;
  const double z_before = d->position()[2];
  while (seconds_since(t0) < silent_from + 1.5) {
    d->poll(seconds_since(t0));
    saw_quick_stop = saw_quick_stop || d->state(0) == c4::State::QuickStopActive;
    if (saw_quick_stop && d->state(0) == c4::State::SwitchOnDisabled &&
        std::fabs(d->velocity()[0]) < 0.002)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(saw_quick_stop);
  EXPECT_EQ(d->state(0), c4::State::SwitchOnDisabled);
  EXPECT_LT(std::fabs(d->velocity()[0]), 0.002);
  EXPECT_LT(seconds_since(t0) - silent_from, 1.0);
  EXPECT_LT(std::fabs(d->position()[2] - z_before), 0.01) << "z on its brake";
}

// the controller hands x to its drive's quick stop (option code 6, the emulator's default):
// Quick stop active, the drive's own ramp to rest on its encoder, then it holds there with the
// target torque still 10 A; enable operation takes it back (16, never through Switch on
// disabled) and the torque drives x again
TEST(Cia402Link, OptionCodeSixHoldsInQuickStopActiveUntilEnableOperation) {
  Emulator e("drives", {"--config", IAD_SOURCE_DIR "/configs/iad4.yaml"});
  ASSERT_GT(e.port, 0) << "the emulator printed no port";
  const iad::ControllerParams<4> paper = iad::paper_controller_params();
  iad::device::Cia402DriveParams p;
  p.force_constant = paper.drive.force_constant;
  p.rated_torque = paper.drive.force_constant.cwiseProduct(paper.drive.current_max);
  auto t = iad::device::UdpCanTransport::create("127.0.0.1", e.port);
  ASSERT_TRUE(t) << t.error().message;
  auto d = iad::device::Cia402Drives::create(p, std::move(*t));
  ASSERT_TRUE(d) << d.error().message;
  const iad::Vec<4> hold(0.0, 0.0, paper.model.mass[2] * 9.81 / paper.drive.force_constant[2], 0.0);
  ASSERT_TRUE(e.process.wait_for("listening", 0.5));
  d->start_nodes();
  ASSERT_TRUE(e.process.wait_for("node 4 nmt operational", 1.0)) << e.process.output();
  using R = c4::Request;
  const auto t0 = Clock::now();
  const auto cycle = [&](const iad::Vec<4>& current, std::array<R, 4> request) {
    const double now = seconds_since(t0);
    d->poll(now);
    d->send(current, request, now);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  iad::Vec<4> push = hold;
  push[0] = 10.0;  // 500 N on x
  double enabled_at = -1.0;
  while (seconds_since(t0) < 3.0) {
    if (enabled_at < 0.0 && d->enabled()) enabled_at = seconds_since(t0);
    if (enabled_at >= 0.0 && seconds_since(t0) - enabled_at > 0.8) break;
    cycle(enabled_at >= 0.0 ? push : hold, {R::Enable, R::Enable, R::Enable, R::Enable});
  }
  ASSERT_GE(enabled_at, 0.0) << "the drives never reached Operation enabled";
  const double v0 = d->velocity()[0];
  const double x0 = d->position()[0];
  ASSERT_GT(v0, 0.2) << "500 N for 0.8 s moves x";
  // the quick stop of x, the target torque unchanged
  const double qs_from = seconds_since(t0);
  bool left = false;
  double x_rest = 0.0, rest_at = -1.0, i_rest = 0.0;
  while (seconds_since(t0) < qs_from + 2.0) {
    cycle(push, {R::QuickStop, R::Enable, R::Enable, R::Enable});
    const auto st = d->state(0);
    if (seconds_since(t0) > qs_from + 0.05) left = left || st != c4::State::QuickStopActive;
    if (rest_at < 0.0 && std::fabs(d->velocity()[0]) < 0.002 && seconds_since(t0) > qs_from + 0.1) {
      rest_at = seconds_since(t0);
      x_rest = d->position()[0];
    }
    i_rest = d->current()[0];
  }
  EXPECT_EQ(d->state(0), c4::State::QuickStopActive) << "it stays (option code 6)";
  EXPECT_FALSE(left) << "never out of Quick stop active";
  ASSERT_GE(rest_at, 0.0) << "at rest on its ramp";
  const auto& ax = iad::sim::default_axis_plant(0);
  // the ramp's distance and the command's way (the link's cycles: 20 ms at v0)
  EXPECT_LT(x_rest - x0, v0 * v0 / (2.0 * ax.quick_stop_deceleration) + v0 * 0.02 + 0.01);
  EXPECT_LT(std::fabs(d->velocity()[0]), 0.002) << "held at rest, the 10 A not followed";
  EXPECT_LT(std::fabs(d->position()[0] - x_rest), 0.005) << "where it stopped";
  EXPECT_LT(std::fabs(i_rest), 5.0) << "its own current (torque actual), not the 10 A sent";
  // taken back: Operation enabled again by transition 16, and the 10 A moves x
  const double back_from = seconds_since(t0);
  double back_at = -1.0;
  while (seconds_since(t0) < back_from + 1.0) {
    cycle(push, {R::Enable, R::Enable, R::Enable, R::Enable});
    EXPECT_NE(d->state(0), c4::State::SwitchOnDisabled) << "not through Switch on disabled";
    if (back_at < 0.0 && d->state(0) == c4::State::OperationEnabled) back_at = seconds_since(t0);
    if (back_at >= 0.0 && seconds_since(t0) > back_at + 0.5) break;
  }
  ASSERT_GE(back_at, 0.0) << "Operation enabled again";
  EXPECT_LT(back_at - back_from, 0.1);
  EXPECT_GT(d->velocity()[0], 0.05) << "the target torque is followed again";
  const std::string out = e.process.output();
  const auto qs = out.find("node 1 quick-stop-active");
  ASSERT_NE(qs, std::string::npos) << out;
  EXPECT_NE(out.find("node 1 operation-enabled", qs), std::string::npos) << out;
  EXPECT_EQ(out.find("node 1 switch-on-disabled", qs), std::string::npos) << out;
  std::printf(
      "quick stop at %.3f m/s: at rest %.3f m on after %.3f s (ramp %.3f m), held with "
      "%.2f A; enabled again %.3f s after the request\n",
      v0, x_rest - x0, rest_at - qs_from, v0 * v0 / (2.0 * ax.quick_stop_deceleration), i_rest,
      back_at - back_from);
}

TEST(Cia402Link, BadParametersAreRefused) {
  const auto transport = [] {
    return std::move(*iad::device::UdpCanTransport::create("127.0.0.1", 5000));
  };
  EXPECT_FALSE(iad::device::UdpCanTransport::create("127.0.0.1", 0));
  EXPECT_FALSE(iad::device::UdpCanTransport::create("", 5000));
  EXPECT_FALSE(iad::device::UdpCanTransport::create("no.such.host.invalid", 5000));
  iad::device::Cia402DriveParams p;
  EXPECT_TRUE(iad::device::Cia402Drives::create(p, transport()));
  EXPECT_FALSE(iad::device::Cia402Drives::create(p, nullptr));
  p.nodes = {1, 1, 2, 3};
  EXPECT_FALSE(iad::device::Cia402Drives::create(p, transport()));
  p.nodes = {1, 2, 3, 128};
  EXPECT_FALSE(iad::device::Cia402Drives::create(p, transport()));
  p.nodes = {1, 2, 3, 4};
  p.rated_torque[1] = 0.0;
  EXPECT_FALSE(iad::device::Cia402Drives::create(p, transport()));
}

// SocketCAN compiles everywhere; where the kernel has no CAN (as on this machine) the test says
// so and skips
TEST(SocketCan, CarriesFramesWhereTheKernelHasCan) {
  if (!iad::device::socketcan_supported()) {
    GTEST_SKIP() << "this kernel has no SocketCAN (AF_CAN unsupported)";
  }
  auto t = iad::device::SocketCanTransport::create("vcan0");
  if (!t) GTEST_SKIP() << "no vcan0: " << t.error().message;
  // a frame written is read by a second socket on the same bus (loopback is on by default)
  auto r = iad::device::SocketCanTransport::create("vcan0");
  ASSERT_TRUE(r) << r.error().message;
  const auto frames = iad::device::cia402::encode_feedback(1, {0x0027, 10, 5, 6, 7});
  (*t)->send(frames);
  std::array<iad::device::cia402::CanFrame, 8> in{};
  std::size_t n = 0;
  for (int k = 0; k < 100 && n < 2; ++k) {
    n += (*r)->receive(std::span<iad::device::cia402::CanFrame>(in).subspan(n));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(n, 2u);
  EXPECT_EQ(in[0].id, frames[0].id);
  EXPECT_EQ(in[1].data, frames[1].data);
}

// a backlog (a loop that was late) larger than the caller's span: every frame comes, in order,
// over several calls, each with its age since the kernel queued it; none of a datagram that did
// not fit is lost
TEST(Cia402Link, ABacklogOfDatagramsComesWholeOverSeveralReceives) {
  const iad::test::ReceiveStamps stamps;
  ASSERT_TRUE(stamps.on()) << "the kernel never stamped a datagram as it came";
  const int peer = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(peer, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(peer, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(getsockname(peer, reinterpret_cast<sockaddr*>(&a), &len), 0);
  auto t = iad::device::UdpCanTransport::create("127.0.0.1", ntohs(a.sin_port));
  ASSERT_TRUE(t) << t.error().message;
  // the transport's address, from its first datagram
  (*t)->send(std::array{c4::sync_frame()});
  std::array<std::uint8_t, c4::kMaxDatagram> buf{};
  sockaddr_in from{};
  socklen_t flen = sizeof from;
  ASSERT_GT(recvfrom(peer, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &flen),
            0);
  // 20 datagrams of 7 frames (140 frames) before the transport reads any: queued in its socket
  // and stamped there (both awaited: on a loaded machine the kernel may do either late), then
  // 20 ms old
  const int fd = socket_bound_to(from);
  ASSERT_GE(fd, 0) << "the transport's socket";
  std::uint32_t one = 0;  // the receive memory of one datagram
  for (std::uint32_t d = 0; d < 20; ++d) {
    std::array<c4::CanFrame, 7> frames{};
    for (std::size_t f = 0; f < frames.size(); ++f) {
      frames[f].id = static_cast<std::uint16_t>(0x181);
      frames[f].length = 2;
      frames[f].data[0] = static_cast<std::uint8_t>(d);
      frames[f].data[1] = static_cast<std::uint8_t>(f);
    }
    const std::size_t n = c4::encode_datagram(d + 1, frames, buf);
    ASSERT_EQ(sendto(peer, buf.data(), n, 0, reinterpret_cast<sockaddr*>(&from), flen),
              static_cast<ssize_t>(n));
    if (d == 0) {
      ASSERT_TRUE(await_queued(fd, 1)) << "the first datagram never reached the transport";
      one = queued_bytes(fd);
    }
  }
  ASSERT_TRUE(await_queued(fd, 20 * one))
      << "20 datagrams of " << one << " bytes each: " << queued_bytes(fd) << " bytes queued";
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::vector<c4::CanFrame> got;
  std::array<c4::CanFrame, 16> span{};
  std::array<double, 16> ages{};
  for (int call = 0; call < 100; ++call) {
    const std::size_t n = (*t)->receive(span, ages);
    for (std::size_t k = 0; k < n; ++k) {
      got.push_back(span[k]);
      EXPECT_GE(ages[k], 0.0199) << "received at least 20 ms ago";
      EXPECT_LE(ages[k], 1.0);
    }
    if (n < span.size()) break;
  }
  ASSERT_EQ(got.size(), 140u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].data[0], k / 7) << k;
    EXPECT_EQ(got[k].data[1], k % 7) << k;
  }
  EXPECT_EQ((*t)->health().lost, 0u);
  close(peer);
}

TEST(SocketCan, ABadInterfaceNameIsRefused) {
  EXPECT_FALSE(iad::device::SocketCanTransport::create(""));
  EXPECT_FALSE(iad::device::SocketCanTransport::create(std::string(40, 'x')));
}

}  // namespace
