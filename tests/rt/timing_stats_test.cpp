// TimingStats: exact percentiles while the reservoir holds every sample, exact moments always.
#include <gtest/gtest.h>

#include <cmath>

#include "iad/rt/timing_stats.hpp"
#include "no_alloc.hpp"

using iad::rt::TimingStats;

TEST(TimingStats, EmptySummaryIsZero) {
  TimingStats s(16);
  const auto t = s.summary();
  EXPECT_EQ(t.count, 0u);
  EXPECT_EQ(t.max_ns, 0);
  EXPECT_EQ(t.p99_ns, 0);
  EXPECT_EQ(t.mean_ns, 0.0);
}

TEST(TimingStats, NearestRankPercentilesOfOneToHundred) {
  TimingStats s(1000);
  for (int i = 100; i >= 1; --i)
    s.record(i);  // order does not matter
  const auto t = s.summary();
  EXPECT_EQ(t.count, 100u);
  EXPECT_EQ(t.min_ns, 1);
  EXPECT_EQ(t.p50_ns, 50);
  EXPECT_EQ(t.p99_ns, 99);
  EXPECT_EQ(t.max_ns, 100);
  EXPECT_DOUBLE_EQ(t.mean_ns, 50.5);
  EXPECT_TRUE(t.exact);
}

TEST(TimingStats, SingleSampleIsEveryPercentile) {
  TimingStats s(4);
  s.record(1234);
  const auto t = s.summary();
  EXPECT_EQ(t.p50_ns, 1234);
  EXPECT_EQ(t.p99_ns, 1234);
  EXPECT_EQ(t.max_ns, 1234);
}

TEST(TimingStats, BeyondCapacityMomentsStayExactAndPercentilesAreClose) {
  TimingStats s(2000);
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i)
    s.record((i * 7919) % kN);  // a permutation of 0 .. kN-1
  const auto t = s.summary();
  EXPECT_EQ(t.count, static_cast<std::uint64_t>(kN));
  EXPECT_FALSE(t.exact);
  EXPECT_EQ(t.min_ns, 0);
  EXPECT_EQ(t.max_ns, kN - 1);
  EXPECT_DOUBLE_EQ(t.mean_ns, (kN - 1) / 2.0);
  EXPECT_NEAR(static_cast<double>(t.p50_ns), kN * 0.50, kN * 0.05);
  EXPECT_NEAR(static_cast<double>(t.p99_ns), kN * 0.99, kN * 0.01);
}

TEST(TimingStats, ClearForgetsSamples) {
  TimingStats s(8);
  s.record(5);
  s.clear();
  s.record(9);
  const auto t = s.summary();
  EXPECT_EQ(t.count, 1u);
  EXPECT_EQ(t.min_ns, 9);
}

TEST(TimingStats, RecordDoesNotAllocate) {
  TimingStats s(1024);
  iad::test::AllocationCounter counter;
  for (int i = 0; i < 100000; ++i)
    s.record(i);  // fills the reservoir, then samples into it
  EXPECT_EQ(counter.count(), 0u);
}
