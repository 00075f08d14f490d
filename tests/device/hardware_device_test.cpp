// HardwareDevice over real loopback sockets, the two peers played by this test: read() and
// write() allocate nothing with traffic on both links; the frame carries the sensor's force
// and the drives' positions with their ages (since the kernel received them); a drive that
// reports Fault is the frame's drive_fault. What the peers send is awaited in the device's
// sockets (bounded) before the test reads or lets time pass.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "iad/device/hardware_device.hpp"
#include "no_alloc.hpp"
#include "socket_queue.hpp"

namespace {

namespace c4 = iad::device::cia402;
namespace rdt = iad::device::rdt;

/// A UDP socket on loopback at an ephemeral port, and the address of whoever last wrote to it.
struct Peer {
  Peer() {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~Peer() { close(fd); }
  /// Waits (bounded) for a datagram, to learn the other side's address.
  bool learn() {
    timeval tv{1, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    std::array<std::uint8_t, 512> buf{};
    socklen_t len = sizeof other;
    return recvfrom(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&other), &len) > 0;
  }
  /// Reads every datagram waiting: how many there were.
  int drain() {
    std::array<std::uint8_t, 512> buf{};
    int n = 0;
    while (recv(fd, buf.data(), buf.size(), MSG_DONTWAIT) > 0)
      ++n;
    return n;
  }
  void send(std::span<const std::uint8_t> bytes) {
    sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&other), sizeof other);
  }
  int fd{-1};
  int port{0};
  sockaddr_in other{};
};

struct Rig {
  Rig() {
    iad::device::NetftParams sp;
    sp.port = sensor.port;
    auto client = iad::device::NetftClient::create(sp, 0.0);
    auto transport = iad::device::UdpCanTransport::create("127.0.0.1", drives.port);
    auto set = iad::device::Cia402Drives::create({}, std::move(*transport));
    device.emplace(std::move(*client), std::move(*set), 0.002);
    device->write({});  // the drives' peer learns the master's address from its first datagram
  }
  /// One record of force (fx N) from the sensor, feedback from the drives (x at `x` m, its
  /// statusword and torque actual [‰] as given).
  void send(std::uint32_t k, double fx, double x, std::uint16_t y_statusword = 0x0027,
            std::uint16_t x_statusword = 0x0027, std::int16_t x_torque = 0) {
    rdt::Record r;
    r.rdt_sequence = r.ft_sequence = k;
    r.counts[0] = static_cast<std::int32_t>(std::lround(fx * 1e6));
    sensor.send(rdt::encode_record(r));
    std::array<c4::CanFrame, 8> frames{};
    for (int node = 1; node <= 4; ++node) {
      c4::DriveFeedback f;
      f.statusword = node == 2 ? y_statusword : node == 1 ? x_statusword : 0x0027;
      f.torque_actual = node == 1 ? x_torque : 0;
      f.mode_display = 10;
      f.position_actual = node == 1 ? static_cast<std::int32_t>(std::lround(x * 1e5)) : 0;
      const auto fr = c4::encode_feedback(node, f);
      frames[static_cast<std::size_t>(2 * node - 2)] = fr[0];
      frames[static_cast<std::size_t>(2 * node - 1)] = fr[1];
    }
    std::array<std::uint8_t, c4::kMaxDatagram> buf{};
    const std::size_t n = c4::encode_datagram(k, frames, buf);
    drives.send(std::span<const std::uint8_t>(buf.data(), n));
  }
  /// Waits (bounded) until what send() sent is queued in the device's two sockets, so that its
  /// stamp is older than what follows (on a loaded machine the kernel may queue a datagram late).
  bool delivered() {
    if (sensor_fd < 0) sensor_fd = iad::test::socket_bound_to(sensor.other);
    if (drives_fd < 0) drives_fd = iad::test::socket_bound_to(drives.other);
    return sensor_fd >= 0 && drives_fd >= 0 && iad::test::await_queued(sensor_fd, 1) &&
           iad::test::await_queued(drives_fd, 1);
  }
  /// x's controlword in the newest command the drives' peer received (0xFFFF: none).
  std::uint16_t x_controlword() {
    std::uint16_t cw = 0xFFFF;
    std::array<std::uint8_t, c4::kMaxDatagram> buf{};
    for (;;) {
      const ssize_t n = recv(drives.fd, buf.data(), buf.size(), MSG_DONTWAIT);
      if (n <= 0) break;
      std::array<c4::CanFrame, c4::kMaxFrames> frames{};
      const auto d =
          c4::decode_datagram(std::span<const std::uint8_t>(buf.data(), std::size_t(n)), frames);
      for (std::size_t f = 0; d && f < d->frames; ++f) {
        const auto id = c4::pdo_id(frames[f].id);
        c4::DriveCommand c;
        if (id && id->node == 1 && id->function == c4::kRpdo1 &&
            c4::apply_command_frame(frames[f], c))
          cw = c.controlword;
      }
    }
    return cw;
  }
  Peer sensor, drives;
  std::optional<iad::device::HardwareDevice> device;
  int sensor_fd{-1}, drives_fd{-1};
};

TEST(HardwareDevice, ReadAndWriteOverRealSocketsAllocateNothingAndStampTheSamplesAges) {
  const iad::test::ReceiveStamps stamps;
  ASSERT_TRUE(stamps.on()) << "the kernel never stamped a datagram as it came";
  Rig rig;
  ASSERT_TRUE(rig.sensor.learn()) << "the client's start request";
  ASSERT_TRUE(rig.drives.learn()) << "the master's first datagram";
  rig.send(1, 10.0, 1.0);
  ASSERT_TRUE(rig.delivered());
  iad::SensorFrame<4> f = rig.device->read();  // warm up
  ASSERT_EQ(f.force[0], 10.0);
  iad::CommandFrame<4> cmd;
  cmd.current[0] = 1.0;
  std::size_t allocations = 0;
  for (std::uint32_t k = 2; k < 300; ++k) {
    rig.send(k, 10.0 + k * 1e-3, 1.0 + k * 1e-4);
    rig.drives.drain();  // the commands
    ASSERT_TRUE(rig.delivered()) << k;
    const std::size_t before = iad::test::allocations_so_far();
    f = rig.device->read();
    rig.device->write(cmd);
    allocations += iad::test::allocations_so_far() - before;
    ASSERT_NEAR(f.force[0], 10.0 + k * 1e-3, 1e-9) << k;
    ASSERT_NEAR(f.position[0], 1.0 + k * 1e-4, 1e-9) << k;
    ASSERT_GE(f.force_age, 0.0);
    ASSERT_LT(f.force_age, 0.1);
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.device->sensor().health().accepted, 299u);
  // a sample read 20 ms after it came is 20 ms old, whatever the loop's clock says
  rig.send(300, 5.0, 1.5);
  ASSERT_TRUE(rig.delivered());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  f = rig.device->read();
  EXPECT_GE(f.force_age, 0.019);
  EXPECT_GE(f.position_age[0], 0.019);
  EXPECT_LT(f.position_age[0], 0.2);
  EXPECT_FALSE(f.drive_fault.any());
  // nothing new: the same sample, older
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto g = rig.device->read();
  EXPECT_EQ(g.position[0], f.position[0]);
  EXPECT_GE(g.position_age[0], f.position_age[0] + 0.004);
  // y's drive goes to Fault (statusword 0x0008): its axis is the frame's drive_fault, and it
  // stays so while the drive stays in Fault
  for (std::uint32_t k = 301; k < 305; ++k) {
    rig.send(k, 5.0, 1.5, 0x0008);
    ASSERT_TRUE(rig.delivered()) << k;
    f = rig.device->read();
    rig.device->write(cmd);
  }
  EXPECT_EQ(f.drive_fault.bits, 0b0010u);
  EXPECT_EQ(rig.device->drives().state(1), c4::State::Fault);
  // reset by the operator, the drive is in Switch on disabled (0x0040); the controller keeps y
  // disabled (STO): no longer a drive fault, so the controller's reset can be granted
  rig.device->reset_drive_faults();
  iad::CommandFrame<4> sto = cmd;
  sto.current[1] = 0.0;
  sto.safety.torque_off.set(1);
  for (std::uint32_t k = 305; k < 309; ++k) {
    rig.device->write(sto);
    rig.send(k, 5.0, 1.5, 0x0040);
    ASSERT_TRUE(rig.delivered()) << k;
    f = rig.device->read();
  }
  EXPECT_FALSE(f.drive_fault.any());
  // TPDO1 only (statusword, no position) for 25 ms: the position's age grows, it is not
  // refreshed by frames that do not carry it
  for (int k = 0; k < 25; ++k) {
    const auto fr = c4::encode_feedback(1, {0x0027, 10, 0, 0, 0});
    std::array<std::uint8_t, c4::kMaxDatagram> buf{};
    const std::size_t n = c4::encode_datagram(static_cast<std::uint32_t>(400 + k),
                                              std::span<const c4::CanFrame>(fr.data(), 1), buf);
    rig.drives.send(std::span<const std::uint8_t>(buf.data(), n));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  f = rig.device->read();
  EXPECT_GE(f.position_age[0], 0.024);
}

// after the bring-up the drives get its command every period until the loop's first read(): the
// loop's real-time setup (mlockall, its threads' stacks) takes longer than a communication
// watchdog of 25 periods (measured: 60 to 90 ms); from the first read() on only the loop sends
TEST(HardwareDevice, TheDrivesAreKeptFedFromTheBringUpToTheLoopsFirstRead) {
  Rig rig;
  ASSERT_TRUE(rig.sensor.learn()) << "the client's start request";
  ASSERT_TRUE(rig.drives.learn()) << "the master's first datagram";
  rig.send(1, 10.0, 1.0);  // a force, and every drive in Operation enabled
  ASSERT_TRUE(rig.delivered());
  ASSERT_TRUE(rig.device->bring_up(iad::Vec<4>(0.0, 0.0, 7.36, 0.0), 1.0));
  EXPECT_TRUE(rig.device->keeping());
  rig.drives.drain();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the loop's setup
  const int kept = rig.drives.drain();
  std::printf("100 ms after the bring-up: %d datagrams to the drives\n", kept);
  EXPECT_GE(kept, 10) << "the drives were fed meanwhile (50 periods)";
  EXPECT_LE(kept, 60);
  (void)rig.device->read();  // the loop's first period
  EXPECT_FALSE(rig.device->keeping());
  rig.drives.drain();  // what was on its way
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(rig.drives.drain(), 0) << "only the loop sends now";
  rig.device->write({});
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(rig.drives.drain(), 1);
}

// an axis the controller hands to its drive's quick stop is sent quick stop (0x0002); in Quick
// stop active, asked for, it is no drive fault; the frame carries each drive's current from its
// torque actual value (100 ‰ of 1500 N over 50 N/A: 3 A); taken back, it is sent enable
// operation (transition 16, option code 6)
TEST(HardwareDevice, AnAxisHandedToItsDriveIsSentQuickStopAndEnableOperationWhenTakenBack) {
  Rig rig;
  ASSERT_TRUE(rig.sensor.learn()) << "the client's start request";
  ASSERT_TRUE(rig.drives.learn()) << "the master's first datagram";
  iad::CommandFrame<4> cmd;
  iad::SensorFrame<4> f;
  for (std::uint32_t k = 1; k < 4; ++k) {
    rig.send(k, 10.0, 1.0, 0x0027, 0x0027, 100);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    f = rig.device->read();
    rig.device->write(cmd);
  }
  EXPECT_TRUE(f.has_current);
  EXPECT_DOUBLE_EQ(f.current[0], 3.0);
  EXPECT_EQ(f.current[1], 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  (void)rig.x_controlword();  // the commands so far: enable operation
  cmd.quick_stop.set(0);
  rig.device->write(cmd);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(rig.x_controlword(), c4::controlword::kQuickStop);
  const std::uint16_t quick = c4::statusword_of(c4::State::QuickStopActive);
  for (std::uint32_t k = 4; k < 8; ++k) {
    rig.send(k, 10.0, 1.0, 0x0027, quick, -50);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    f = rig.device->read();
    rig.device->write(cmd);
  }
  EXPECT_FALSE(f.drive_fault.any()) << "in Quick stop active as asked";
  EXPECT_DOUBLE_EQ(f.current[0], -1.5);
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(rig.x_controlword(), c4::controlword::kQuickStop);
  cmd.quick_stop = iad::AxisMask{};
  rig.device->write(cmd);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(rig.x_controlword(), c4::controlword::kEnableOperation);
  rig.send(8, 10.0, 1.0, 0x0027, quick, -50);  // one cycle on its way back
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  f = rig.device->read();
  EXPECT_FALSE(f.drive_fault.any()) << "not a fault while it goes back to Operation enabled";
}

}  // namespace
