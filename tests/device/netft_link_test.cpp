// The Net F/T client against the RDT emulator, a separate process (`iadctl emulate netft`), over
// real UDP sockets on loopback: the forces the emulator sends arrive as counts / counts per
// force, mapped to the device's axes; a killed sensor is seen as an ageing sample; a bad status
// word is never used. Bounded loops only.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "emulator_process.hpp"
#include "iad/device/netft_client.hpp"

namespace {

/// Polls the client every 2 ms until `done` or `limit` seconds.
template <class Done>
void poll_until(iad::device::NetftClient& c, Clock::time_point t0, double limit, Done done) {
  while (seconds_since(t0) < limit) {
    c.poll(seconds_since(t0));
    if (done()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

TEST(NetftLink, ForcesArriveFromTheEmulatorProcessAndADeadSensorIsSeen) {
  Emulator e("netft",
             {"--noise", "0", "--force-after", "0", "--force", "12.5,-3.25,40,0.5,-0.25,1.75",
              "--counts-per-force", "1000000", "--counts-per-torque", "1000000", "--rate", "1000"});
  ASSERT_GT(e.port, 0) << "the emulator printed no port";
  iad::device::NetftParams p;
  p.port = e.port;
  p.scale = {1e6, 1e6};
  const auto t0 = Clock::now();
  auto c = iad::device::NetftClient::create(p, 0.0);
  ASSERT_TRUE(c) << c.error().message;
  poll_until(*c, t0, 3.0, [&] { return c->health().accepted >= 200; });
  ASSERT_GE(c->health().accepted, 200u);
  // counts / counts per force, exactly (the emulator rounds F * 1e6 to counts)
  EXPECT_EQ(c->force()[0], 12.5);
  EXPECT_EQ(c->force()[1], -3.25);
  EXPECT_EQ(c->force()[2], 40.0);
  EXPECT_EQ(c->force()[3], 1.75);  // theta <- Tz
  EXPECT_EQ(c->wrench()[3], 0.5);
  EXPECT_EQ(c->health().malformed, 0u);
  EXPECT_EQ(c->health().bad_status, 0u);
  EXPECT_LT(c->sample_age(seconds_since(t0)), 0.05);
  // the sensor dies: the newest sample ages, and the client keeps asking it to start again
  e.kill_now();
  const auto restarts = c->health().restarts;
  const auto t_kill = seconds_since(t0);
  poll_until(*c, t0, t_kill + 0.3, [] { return false; });
  EXPECT_GT(c->sample_age(seconds_since(t0)), 0.25);
  EXPECT_GT(c->health().restarts, restarts);
}

TEST(NetftLink, ARecordWithABadStatusIsNeverUsed) {
  Emulator e("netft", {"--force-after", "0", "--force", "5,0,0,0,0,0", "--status", "2147483648"});
  ASSERT_GT(e.port, 0);
  iad::device::NetftParams p;
  p.port = e.port;
  const auto t0 = Clock::now();
  auto c = iad::device::NetftClient::create(p, 0.0);
  ASSERT_TRUE(c) << c.error().message;
  poll_until(*c, t0, 3.0, [&] { return c->health().bad_status >= 50; });
  EXPECT_GE(c->health().bad_status, 50u);
  EXPECT_FALSE(c->has_sample());
  EXPECT_EQ(c->force()[0], 0.0);
}

TEST(NetftLink, ImplausibleForcesAreCountedNotUsed) {
  Emulator e("netft",
             {"--force-after", "0", "--force", "1500,0,0,0,0,0", "--counts-per-force", "1000"});
  ASSERT_GT(e.port, 0);
  iad::device::NetftParams p;
  p.port = e.port;
  p.scale = {1000.0, 1000.0};
  p.force_max = 1000.0;
  const auto t0 = Clock::now();
  auto c = iad::device::NetftClient::create(p, 0.0);
  ASSERT_TRUE(c) << c.error().message;
  poll_until(*c, t0, 3.0, [&] { return c->health().implausible >= 50; });
  EXPECT_GE(c->health().implausible, 50u);
  EXPECT_FALSE(c->has_sample());
}

TEST(NetftLink, BadParametersAreRefused) {
  iad::device::NetftParams p;
  p.port = 0;
  EXPECT_FALSE(iad::device::NetftClient::create(p, 0.0));
  p.port = 49152;
  p.scale.counts_per_force = 0.0;
  EXPECT_FALSE(iad::device::NetftClient::create(p, 0.0));
  p.scale.counts_per_force = 1e6;
  p.host = "no.such.host.invalid";
  EXPECT_FALSE(iad::device::NetftClient::create(p, 0.0));
}

}  // namespace
