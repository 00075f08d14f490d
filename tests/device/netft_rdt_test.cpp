// The RDT packets against bytes written out by hand from the protocol's layout
// (docs/devices.md#ati-net-ft-raw-data-transfer),
// not against the encoder: big-endian, header 0x1234, 8-byte requests, 36-byte records.
#include "iad/device/netft_rdt.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "no_alloc.hpp"

namespace rdt = iad::device::rdt;

namespace {

TEST(Rdt, RequestsAreTheBytesOfTheLayout) {
  const auto start = rdt::encode_request({rdt::Command::StartRealTime, 0});
  EXPECT_EQ(std::vector<std::uint8_t>(start.begin(), start.end()),
            (std::vector<std::uint8_t>{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00}));
  const auto bias = rdt::encode_request({rdt::Command::SetBias, 0x01020304});
  EXPECT_EQ(std::vector<std::uint8_t>(bias.begin(), bias.end()),
            (std::vector<std::uint8_t>{0x12, 0x34, 0x00, 0x42, 0x01, 0x02, 0x03, 0x04}));
  const auto back = rdt::decode_request(bias);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->command, rdt::Command::SetBias);
  EXPECT_EQ(back->sample_count, 0x01020304u);
}

TEST(Rdt, AMalformedRequestIsRefused) {
  std::vector<std::uint8_t> b{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00};
  EXPECT_TRUE(rdt::decode_request(b));
  b[0] = 0x34;  // wrong header
  EXPECT_FALSE(rdt::decode_request(b));
  b[0] = 0x12;
  b[3] = 0x07;  // unknown command
  EXPECT_FALSE(rdt::decode_request(b));
  b[3] = 0x02;
  b.push_back(0);  // 9 bytes
  EXPECT_FALSE(rdt::decode_request(b));
  EXPECT_FALSE(rdt::decode_request({}));
}

TEST(Rdt, RecordsDecodeBigEndianWithSignedCounts) {
  // rdt_sequence 1, ft_sequence 0x0A0B0C0D, status 0x80000000, Fx 1000000, Fy -1, Fz -2000000,
  // Tx 0, Ty 0x7FFFFFFF, Tz INT32_MIN
  const std::vector<std::uint8_t> b{0x00, 0x00, 0x00, 0x01, 0x0A, 0x0B, 0x0C, 0x0D, 0x80,
                                    0x00, 0x00, 0x00, 0x00, 0x0F, 0x42, 0x40, 0xFF, 0xFF,
                                    0xFF, 0xFF, 0xFF, 0xE1, 0x7B, 0x80, 0x00, 0x00, 0x00,
                                    0x00, 0x7F, 0xFF, 0xFF, 0xFF, 0x80, 0x00, 0x00, 0x00};
  ASSERT_EQ(b.size(), rdt::kRecordSize);
  const auto r = rdt::decode_record(b);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->rdt_sequence, 1u);
  EXPECT_EQ(r->ft_sequence, 0x0A0B0C0Du);
  EXPECT_EQ(r->status, 0x80000000u);
  EXPECT_EQ(r->counts[0], 1000000);
  EXPECT_EQ(r->counts[1], -1);
  EXPECT_EQ(r->counts[2], -2000000);
  EXPECT_EQ(r->counts[3], 0);
  EXPECT_EQ(r->counts[4], 2147483647);
  EXPECT_EQ(r->counts[5], -2147483647 - 1);
  const auto again = rdt::encode_record(*r);
  EXPECT_EQ(std::vector<std::uint8_t>(again.begin(), again.end()), b);
  // 1e6 counts per N and per N·m: 1 N, -1 µN, -2 N
  const auto w = rdt::wrench(*r, {1e6, 1e6});
  EXPECT_DOUBLE_EQ(w[0], 1.0);
  EXPECT_DOUBLE_EQ(w[1], -1e-6);
  EXPECT_DOUBLE_EQ(w[2], -2.0);
  const auto w2 = rdt::wrench(*r, {1e6, 1e3});
  EXPECT_DOUBLE_EQ(w2[4], 2147483.647);
  // any other size is not a record
  EXPECT_FALSE(rdt::decode_record(std::span<const std::uint8_t>(b.data(), 35)));
  EXPECT_FALSE(rdt::decode_record({}));
}

TEST(Rdt, ScaleMustBePositiveAndFinite) {
  EXPECT_TRUE((rdt::Scale{1e6, 1e6}.valid()));
  EXPECT_FALSE((rdt::Scale{0.0, 1e6}.valid()));
  EXPECT_FALSE((rdt::Scale{1e6, -1.0}.valid()));
  EXPECT_FALSE((rdt::Scale{std::nan(""), 1e6}.valid()));
}

TEST(Rdt, TheSequenceCountsLostStaleAndWrapsAround) {
  rdt::SequenceTracker t;
  EXPECT_TRUE(t.observe(10).accept);
  auto c = t.observe(11);
  EXPECT_TRUE(c.accept);
  EXPECT_EQ(c.missing, 0u);
  c = t.observe(15);  // 12, 13, 14 lost
  EXPECT_TRUE(c.accept);
  EXPECT_EQ(c.missing, 3u);
  c = t.observe(15);  // duplicate
  EXPECT_FALSE(c.accept);
  EXPECT_FALSE(c.late);
  c = t.observe(13);  // late: reordered, it takes its gap back
  EXPECT_FALSE(c.accept);
  EXPECT_TRUE(c.late);
  EXPECT_FALSE(t.observe(13).late);  // and again: a duplicate now
  EXPECT_EQ(t.lost(), 2u);           // 12 and 14
  EXPECT_EQ(t.stale(), 3u);
  EXPECT_EQ(t.received(), 6u);
  t.reset();
  EXPECT_TRUE(t.observe(0xFFFFFFFEu).accept);
  c = t.observe(1);  // 0xFFFFFFFF and 0 lost across the wrap
  EXPECT_TRUE(c.accept);
  EXPECT_EQ(c.missing, 2u);
  EXPECT_FALSE(t.observe(0xFFFFFFFFu).accept);  // from before the wrap: late
}

TEST(Rdt, OnlyGapsThatNoLateRecordFilledAreLost) {
  rdt::SequenceTracker t;
  EXPECT_TRUE(t.observe(10).accept);
  auto c = t.observe(9);  // before the first: stale, and no gap of this stream
  EXPECT_FALSE(c.accept);
  EXPECT_FALSE(c.late);
  EXPECT_EQ(t.lost(), 0u);
  // adjacent swaps: 12 before 11, 14 before 13: nothing is lost in the end
  for (std::uint32_t s : {12u, 11u, 14u, 13u})
    (void)t.observe(s);
  EXPECT_EQ(t.lost(), 0u);
  EXPECT_EQ(t.stale(), 3u);
  // a gap of 80: 20 is within 64 of the newest and takes its gap back, 15 is beyond
  EXPECT_EQ(t.observe(95).missing, 80u);
  EXPECT_TRUE(t.observe(40).late);
  EXPECT_FALSE(t.observe(15).late);
  EXPECT_EQ(t.lost(), 79u);
  // across the wrap
  t.reset();
  (void)t.observe(0xFFFFFFFEu);
  EXPECT_EQ(t.observe(1).missing, 2u);
  EXPECT_TRUE(t.observe(0xFFFFFFFFu).late);
  EXPECT_TRUE(t.observe(0).late);
  EXPECT_EQ(t.lost(), 0u);
}

// a flipped bit of rdt_sequence: 6 arrives as 6 + 2^20; without the hold every true record
// after it would be late until the client restarts the stream
TEST(Rdt, AFarJumpIsHeldUntilTheNextRecordConfirmsOrRefutesIt) {
  rdt::SequenceTracker t(8);
  for (std::uint32_t s = 1; s <= 5; ++s)
    ASSERT_TRUE(t.observe(s).accept);
  auto c = t.observe(6u | (1u << 20));
  EXPECT_FALSE(c.accept);
  EXPECT_TRUE(c.held);
  EXPECT_TRUE(t.holding());
  c = t.observe(7);  // the true stream goes on (6 itself was the corrupt one: lost)
  EXPECT_TRUE(c.accept);
  EXPECT_TRUE(c.refuted);
  EXPECT_EQ(c.missing, 1u);
  EXPECT_FALSE(t.holding());
  EXPECT_TRUE(t.observe(8).accept);
  EXPECT_EQ(t.lost(), 1u);
  EXPECT_EQ(t.refuted(), 1u);
  // 8 records skipped are accepted at once, 9 wait
  c = t.observe(17);
  EXPECT_TRUE(c.accept);
  EXPECT_EQ(c.missing, 8u);
  EXPECT_TRUE(t.observe(27).held);
  // a true gap (an outage): the next record continues the held one, and confirms it
  c = t.observe(29);
  EXPECT_TRUE(c.accept);
  EXPECT_TRUE(c.superseded);
  EXPECT_EQ(c.missing, 9u + 1u);    // 18..26 and 28
  EXPECT_TRUE(t.observe(28).late);  // and 28 takes its gap back
  EXPECT_EQ(t.lost(), 1u + 8u + 9u);
  EXPECT_EQ(t.stale(), 2u);  // 27 superseded, 28 late
  // a late record while one is held leaves it held
  EXPECT_TRUE(t.observe(100).held);
  EXPECT_FALSE(t.observe(20).accept);
  EXPECT_TRUE(t.holding());
  EXPECT_TRUE(t.observe(101).superseded);
  // across the wrap
  t.reset();
  (void)t.observe(0xFFFFFFF0u);
  EXPECT_TRUE(t.observe(0x10u).held);
  c = t.observe(0x11u);
  EXPECT_TRUE(c.accept);
  EXPECT_EQ(c.missing, 0x1Fu);
  // every record once: accepted, stale, refuted or held
  EXPECT_EQ(t.accepted() + t.stale() + t.refuted() + (t.holding() ? 1u : 0u), t.received());
}

TEST(Rdt, DecodingAndTrackingAllocateNothing) {
  const auto bytes = rdt::encode_record({7, 9, 0, {1, 2, 3, 4, 5, 6}});
  rdt::SequenceTracker t;
  const std::size_t before = iad::test::allocations_so_far();
  double sum = 0.0;
  for (std::uint32_t k = 0; k < 1000; ++k) {
    const auto r = rdt::decode_record(bytes);
    sum += rdt::wrench(*r, {1e6, 1e6})[0];
    (void)t.observe(k);
    const auto req = rdt::encode_request({rdt::Command::StartRealTime, k});
    sum += static_cast<double>(rdt::decode_request(req)->sample_count);
  }
  EXPECT_EQ(iad::test::allocations_so_far(), before);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
