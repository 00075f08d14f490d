// Four CiA 402 drives over UDP against the drive emulator, a separate process (`iadctl emulate
// drives`) with the simulated device behind it: the master enables them by the profile's
// sequence, a torque command moves the device, and a silent master makes the drives' watchdog
// quick-stop them to rest and remove torque (abort connection option 3), measured on the
// emulator's feedback. Bounded loops only.
#include <gtest/gtest.h>

#include <cmath>

#include "emulator_process.hpp"
#include "iad/device/cia402_drives.hpp"

namespace {

namespace c4 = iad::device::cia402;

TEST(Cia402Link, TheEmulatedDrivesEnableMoveAndQuickStopWhenTheMasterFallsSilent) {
  Emulator e("drives",
             {"--config", IAD_SOURCE_DIR "/configs/iad4.yaml", "--watchdog-periods", "25"});
  ASSERT_GT(e.port, 0) << "the emulator printed no port";
  iad::device::Cia402DriveParams p;
  p.force_constant = {50, 50, 200, 5};
  p.rated_torque = {1500, 1500, 6000, 150};  // K_f I_max, as the emulator's drives
  auto t = iad::device::UdpCanTransport::create("127.0.0.1", e.port);
  ASSERT_TRUE(t) << t.error().message;
  auto d = iad::device::Cia402Drives::create(p, std::move(*t));
  ASSERT_TRUE(d) << d.error().message;
  // z holds its weight: 150 kg at 200 N/A
  const iad::Vec<4> hold(0.0, 0.0, 150.0 * 9.81 / 200.0, 0.0);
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

TEST(SocketCan, ABadInterfaceNameIsRefused) {
  EXPECT_FALSE(iad::device::SocketCanTransport::create(""));
  EXPECT_FALSE(iad::device::SocketCanTransport::create(std::string(40, 'x')));
}

}  // namespace
