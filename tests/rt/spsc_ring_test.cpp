// SpscRing: FIFO order, full and empty, wrap-around, two threads, no allocation in push and pop.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "iad/rt/spsc_ring.hpp"
#include "no_alloc.hpp"

using iad::rt::SpscRing;

TEST(SpscRing, PopsInPushOrder) {
  SpscRing<int, 16> ring;
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(ring.try_push(i));
  EXPECT_EQ(ring.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    int v = -1;
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_TRUE(ring.empty());
}

TEST(SpscRing, EmptyRingPopsNothing) {
  SpscRing<int, 4> ring;
  int v = 42;
  EXPECT_FALSE(ring.try_pop(v));
  EXPECT_EQ(v, 42);
  EXPECT_EQ(ring.write_available(), 4u);
}

TEST(SpscRing, FullRingDropsAndCountsWithoutOverwriting) {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 8; ++i)
    ASSERT_TRUE(ring.try_push(i));
  EXPECT_EQ(ring.write_available(), 0u);
  EXPECT_FALSE(ring.try_push(100));
  EXPECT_FALSE(ring.try_push(101));
  EXPECT_EQ(ring.dropped(), 2u);
  EXPECT_EQ(ring.pushed(), 8u);
  // the dropped items never appear; the kept ones are intact
  for (int i = 0; i < 8; ++i) {
    int v = -1;
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, i);
  }
  int v = -1;
  EXPECT_FALSE(ring.try_pop(v));
  // room again after popping
  EXPECT_TRUE(ring.try_push(7));
}

TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<std::uint64_t, 4> ring;
  std::uint64_t next_in = 0;
  std::uint64_t next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int burst = 1 + round % 4;  // 1..4 items, so the indices cross the end at every phase
    for (int i = 0; i < burst; ++i)
      ASSERT_TRUE(ring.try_push(next_in++));
    for (int i = 0; i < burst; ++i) {
      std::uint64_t v = 0;
      ASSERT_TRUE(ring.try_pop(v));
      ASSERT_EQ(v, next_out++);
    }
  }
  EXPECT_EQ(next_out, next_in);
  EXPECT_EQ(ring.dropped(), 0u);
}

TEST(SpscRing, TwoThreadsPassAMillionItemsInOrderWithoutLoss) {
  constexpr std::uint64_t kItems = 1'000'000;
  auto ring = std::make_unique<SpscRing<std::uint64_t, 1024>>();
  std::uint64_t received = 0;
  std::uint64_t out_of_order = 0;
  std::thread consumer([&] {
    std::uint64_t expected = 0;
    while (expected < kItems) {
      std::uint64_t v = 0;
      if (!ring->try_pop(v)) {
        std::this_thread::yield();
        continue;
      }
      if (v != expected) ++out_of_order;
      expected = v + 1;
      ++received;
    }
  });
  // the producer retries when full (it never blocks inside try_push)
  std::uint64_t full = 0;
  for (std::uint64_t i = 0; i < kItems; ++i) {
    while (!ring->try_push(i)) {
      ++full;
      std::this_thread::yield();
    }
  }
  consumer.join();
  EXPECT_EQ(received, kItems);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(ring->dropped(), full);  // every refused push was counted
  EXPECT_TRUE(ring->empty());
}

TEST(SpscRing, TwoThreadsWithDropsKeepOrderAndAccountForEveryItem) {
  constexpr std::uint64_t kItems = 1'000'000;
  auto ring = std::make_unique<SpscRing<std::uint64_t, 64>>();
  std::uint64_t received = 0;
  std::uint64_t not_increasing = 0;
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    std::uint64_t last = 0;
    bool first = true;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      std::uint64_t v = 0;
      while (ring->try_pop(v)) {
        if (!first && v <= last) ++not_increasing;
        first = false;
        last = v;
        ++received;
      }
      if (finished) break;
      std::this_thread::yield();
    }
  });
  for (std::uint64_t i = 0; i < kItems; ++i)
    (void)ring->try_push(i);  // drop when full, as the real-time loop does
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_EQ(not_increasing, 0u);
  EXPECT_EQ(received + ring->dropped(), kItems);
}

TEST(SpscRing, PushAndPopDoNotAllocate) {
  struct Record {
    double values[16];
  };
  auto ring = std::make_unique<SpscRing<Record, 256>>();
  Record in{};
  Record out{};
  iad::test::AllocationCounter counter;
  double sink = 0.0;
  for (int k = 0; k < 100000; ++k) {
    in.values[0] = k;
    (void)ring->try_push(in);
    if (k % 3 != 0 && ring->try_pop(out)) sink += out.values[0];
  }
  while (ring->try_pop(out))
    sink += out.values[0];
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(sink, 0.0);
}
