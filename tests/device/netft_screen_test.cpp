// What NetftClient does with records that are not what the sensor sent (RDT has no checksum):
// a corrupt force is caught by the range or the rate check, a corrupt status word is a bad
// status, a corrupt sequence is lost or stale and never taken for a jump of the stream. The
// sensor is a socket of this test on loopback, sending records written byte by byte; no other
// process. Bounded waits only.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <thread>

#include "iad/device/netft_client.hpp"
#include "no_alloc.hpp"

namespace rdt = iad::device::rdt;
using iad::device::LinkHealth;
using iad::device::NetftClient;
using iad::device::NetftParams;

namespace {

using Bytes = std::array<std::uint8_t, rdt::kRecordSize>;

/// The sensor's end: a UDP socket on 127.0.0.1, which learns the client's address from its start
/// request and sends it records.
class FakeSensor {
 public:
  FakeSensor() {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  FakeSensor(const FakeSensor&) = delete;
  FakeSensor& operator=(const FakeSensor&) = delete;
  ~FakeSensor() { close(fd_); }
  int port() const { return port_; }
  /// Waits (1 s at most) for a request: true for a start request; the client's address is kept.
  bool wait_start() {
    pollfd p{fd_, POLLIN, 0};
    while (::poll(&p, 1, 1000) > 0) {
      std::array<std::uint8_t, 64> b{};
      socklen_t len = sizeof client_;
      const ssize_t n =
          recvfrom(fd_, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&client_), &len);
      const auto r = rdt::decode_request(std::span<const std::uint8_t>(b.data(), std::size_t(n)));
      if (r && r->command == rdt::Command::StartRealTime) return true;
    }
    return false;
  }
  void send(const Bytes& b) {
    sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&client_), sizeof client_);
  }

 private:
  int fd_{-1};
  int port_{0};
  sockaddr_in client_{};
};

/// A record of the sensor: sequence s, status 0, Fx = fx N (1e6 counts per N), the rest 0.
Bytes record(std::uint32_t s, double fx) {
  rdt::Record r;
  r.rdt_sequence = s;
  r.ft_sequence = s;
  r.counts[0] = static_cast<std::int32_t>(std::lround(fx * 1e6));
  return rdt::encode_record(r);
}

Bytes flip(Bytes b, std::size_t byte, std::uint8_t mask) {
  b[byte] ^= mask;
  return b;
}

struct Link {
  FakeSensor sensor;
  std::optional<NetftClient> client;
  double now{0.0};  // the loop's clock: 1 ms a step, so the client never asks for a restart

  explicit Link(NetftParams p = {}) {
    p.port = sensor.port();
    auto c = NetftClient::create(p, 0.0);
    if (c) client.emplace(std::move(*c));
  }
  bool up() { return client && sensor.wait_start(); }
  /// Sends b and polls until the client has read it (5 s at most), 1 ms later on its clock.
  void deliver(const Bytes& b) {
    const auto before = client->health().received;
    sensor.send(b);
    now += 0.001;
    const auto t0 = std::chrono::steady_clock::now();
    while (client->health().received == before &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5)) {
      client->poll(now);
      if (client->health().received == before)
        std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  }
  const LinkHealth& health() const { return client->health(); }
};

TEST(NetftScreen, AFlippedHighByteOfFxIsImplausible) {
  Link l;
  ASSERT_TRUE(l.up());
  std::uint32_t s = 0;
  for (int k = 0; k < 5; ++k)
    l.deliver(record(++s, 5.0));
  ASSERT_EQ(l.health().accepted, 5u);
  // Fx is bytes 12..15, big-endian: byte 12 is its high byte. 5 N = 0x004C4B40 counts; the
  // flipped byte makes it 0xFF4C4B40, -11.8 N: within force_max, but 16.8 N away in 1 ms
  l.deliver(flip(record(++s, 5.0), 12, 0xFF));
  EXPECT_EQ(l.health().implausible, 1u);
  EXPECT_EQ(l.client->force()[0], 5.0);
  // each bit of that byte alone (bit 31 by the range, the others by the rate), a true record
  // between them so that each is 1 ms from the last accepted one
  for (int bit = 0; bit < 8; ++bit) {
    l.deliver(record(++s, 5.0));
    l.deliver(flip(record(++s, 5.0), 12, static_cast<std::uint8_t>(1u << bit)));
    EXPECT_EQ(l.client->force()[0], 5.0) << "bit " << 24 + bit;
  }
  EXPECT_EQ(l.health().implausible, 9u);
  EXPECT_EQ(l.health().accepted, 5u + 8u);
  EXPECT_EQ(l.health().lost, 0u);
  // bit 23 (8.4 N) passes: RDT has no checksum, and the rate check allows 12 N in 1 ms
  l.deliver(record(++s, 5.0));
  l.deliver(flip(record(++s, 5.0), 13, 0x80));
  EXPECT_NEAR(l.client->force()[0], 5.0 + 8.388608, 1e-9);
}

TEST(NetftScreen, TheRateBoundIsRateMaxTimesTheSampleTimePlusTheNoise) {
  Link l;  // 1e4 N/s, 2 N, 1000 records per second: 12 N from one record to the next
  ASSERT_TRUE(l.up());
  l.deliver(record(1, 0.0));
  l.deliver(record(2, 11.9));
  EXPECT_EQ(l.health().accepted, 2u);
  l.deliver(record(3, 11.9 + 12.1));
  EXPECT_EQ(l.health().implausible, 1u);
  EXPECT_EQ(l.client->force()[0], 11.9);
  // the time is counted from the last accepted record, by the sequence: 2 records (one lost)
  // allow 22 N, 3 records 32 N
  l.deliver(record(4, 11.9));
  l.deliver(record(6, 11.9 + 22.1));
  EXPECT_EQ(l.health().implausible, 2u);
  l.deliver(record(7, 11.9 + 31.9));
  EXPECT_EQ(l.health().accepted, 4u);
  EXPECT_EQ(l.health().lost, 1u);
  EXPECT_EQ(l.client->force()[0], 43.8);
  // and in torque, N·m
  rdt::Record r;
  r.rdt_sequence = 8;
  r.counts = {43800000, 0, 0, 0, 0, 12500000};  // Tz 12.5 N·m in 1 ms
  l.deliver(rdt::encode_record(r));
  EXPECT_EQ(l.health().implausible, 3u);
  EXPECT_EQ(l.client->wrench()[5], 0.0);
}

// a true step faster than rate_max is used when the bound has grown to it: 100 N needs
// 10 records at 1 kHz (1e4 N/s x 0.01 s + 2 N >= 100 N), the 9 before are implausible
TEST(NetftScreen, ATrueStepIsUsedAsSoonAsTheRateAllowsIt) {
  Link l;
  ASSERT_TRUE(l.up());
  l.deliver(record(1, 5.0));
  for (std::uint32_t s = 2; s <= 10; ++s) {
    l.deliver(record(s, 105.0));
    EXPECT_EQ(l.client->force()[0], 5.0) << "record " << s;
  }
  l.deliver(record(11, 105.0));
  EXPECT_EQ(l.client->force()[0], 105.0);
  EXPECT_EQ(l.health().implausible, 9u);
  EXPECT_EQ(l.health().accepted, 2u);
}

TEST(NetftScreen, AnyFlippedBitOfTheStatusWordIsABadStatus) {
  Link l;
  ASSERT_TRUE(l.up());
  std::uint32_t s = 0;
  l.deliver(record(++s, 5.0));
  for (int bit = 0; bit < 32; ++bit) {
    // status is bytes 8..11, big-endian; the force it carries is 100 N: never used
    const auto b = flip(record(++s, 100.0), 8 + 3 - static_cast<std::size_t>(bit / 8),
                        static_cast<std::uint8_t>(1u << (bit % 8)));
    ASSERT_EQ(rdt::decode_record(b)->status, 1u << bit);
    l.deliver(b);
  }
  EXPECT_EQ(l.health().bad_status, 32u);
  EXPECT_EQ(l.health().accepted, 1u);
  EXPECT_EQ(l.health().implausible, 0u);
  EXPECT_EQ(l.client->force()[0], 5.0);
  l.deliver(record(++s, 5.5));  // the stream goes on
  EXPECT_EQ(l.health().accepted, 2u);
  EXPECT_EQ(l.health().lost, 0u);
}

// rdt_sequence is bytes 0..3, big-endian. Record 32 arrives with one byte of its sequence
// flipped; the true records after it must still be used (not taken as late after a jump), and
// 32 itself is lost (its true sequence never came)
TEST(NetftScreen, AFlippedSequenceByteIsLostOrStaleNotAJump) {
  struct Case {
    std::size_t byte;
    std::uint8_t mask;
    std::uint64_t stale, implausible;  // besides the loss of record 32
  };
  // byte 0: 32 + 0xFF000000 is more than 2^31 ahead, so it reads as older: stale. Bytes 1 to
  // 3 ahead by more than 8: held, and refuted by 33. Bit 2: 36, ahead by 5: accepted (its force
  // is true), 33 to 35 are then late and fill their gaps, the true 36 a duplicate
  for (const Case c : {Case{0, 0xFF, 1, 0}, Case{1, 0xFF, 0, 1}, Case{2, 0xFF, 0, 1},
                       Case{3, 0xFF, 0, 1}, Case{3, 0x04, 4, 0}}) {
    SCOPED_TRACE(testing::Message() << "byte " << c.byte << " mask " << int(c.mask));
    Link l;
    ASSERT_TRUE(l.up());
    for (std::uint32_t s = 1; s <= 31; ++s)
      l.deliver(record(s, 5.0));
    l.deliver(flip(record(32, 5.0), c.byte, c.mask));
    for (std::uint32_t s = 33; s <= 60; ++s) {
      const auto before = l.health().accepted;
      l.deliver(record(s, 5.0 + 0.01 * s));
      if (s > 36) {
        ASSERT_EQ(l.health().accepted, before + 1) << "record " << s << " not used";
      }
    }
    EXPECT_NEAR(l.client->force()[0], 5.6, 1e-12);
    EXPECT_EQ(l.health().lost, 1u);
    EXPECT_EQ(l.health().stale, c.stale);
    EXPECT_EQ(l.health().implausible, c.implausible);
    EXPECT_EQ(l.health().bad_status, 0u);
  }
}

// after a restart of the stream (no record for restart_after: the client asks again and
// forgets the sequence) the first record has no previous one: the rate cannot judge it
TEST(NetftScreen, TheFirstRecordAfterARestartIsAccepted) {
  Link l;
  ASSERT_TRUE(l.up());
  for (std::uint32_t s = 1; s <= 5; ++s)
    l.deliver(record(s, 5.0));
  l.deliver(record(6, 300.0));
  EXPECT_EQ(l.health().implausible, 1u);
  const auto restarts = l.health().restarts;
  l.now += 0.2;
  l.client->poll(l.now);
  EXPECT_EQ(l.health().restarts, restarts + 1);
  ASSERT_TRUE(l.sensor.wait_start());
  l.deliver(record(1, 300.0));  // a new stream: sequence 1
  EXPECT_EQ(l.client->force()[0], 300.0);
  EXPECT_EQ(l.health().implausible, 1u);
}

TEST(NetftScreen, PollAllocatesNothing) {
  Link l;
  ASSERT_TRUE(l.up());
  l.deliver(record(1, 5.0));
  const iad::test::AllocationCounter count;
  for (std::uint32_t s = 2; s < 200; ++s) {
    l.sensor.send(s % 7 == 0 ? flip(record(s, 5.0), 12, 0x40) : record(s, 5.0));
    l.now += 0.001;
    l.client->poll(l.now);
  }
  for (int k = 0; k < 20; ++k) {
    l.now += 0.001;
    l.client->poll(l.now);
  }
  EXPECT_EQ(count.count(), 0u);
  EXPECT_GT(l.health().accepted, 100u);
  EXPECT_GT(l.health().implausible, 10u);
}

TEST(NetftScreen, BadRateParametersAreRefused) {
  NetftParams p;
  p.record_rate = 0.0;
  EXPECT_FALSE(NetftClient::create(p, 0.0));
  p = {};
  p.rate_max = -1.0;
  EXPECT_FALSE(NetftClient::create(p, 0.0));
  p = {};
  p.step_noise = std::nan("");
  EXPECT_FALSE(NetftClient::create(p, 0.0));
  p = {};
  p.jump_max = -1;
  EXPECT_FALSE(NetftClient::create(p, 0.0));
}

}  // namespace
