#pragma once
/// SpscRing<T, Capacity>: a preallocated, lock-free, single-producer single-consumer ring.
///
/// Indices are free-running 64-bit counters: tail_ (written by the producer) and head_ (written
/// by the consumer), each on its own cache line; slot = index & (Capacity - 1). The producer
/// publishes a slot with a release store of tail_ and the consumer sees it with an acquire load;
/// the consumer frees a slot with a release store of head_. Each side caches the other's index
/// and reloads it only when the ring looks full (producer) or empty (consumer).
/// When the ring is full try_push() drops the item and counts it: the producer never blocks.
/// RT-safe: try_push(), try_pop() and the queries are noexcept, never allocate or lock.
/// Exactly one producer thread and one consumer thread at a time.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace iad::rt {

/// Size of a cache line for index separation (fixed, so the layout does not depend on flags).
inline constexpr std::size_t kCacheLine = 64;

template <class T, std::size_t Capacity>
class SpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0,
                "SpscRing capacity must be a power of two >= 2");
  static_assert(std::is_nothrow_copy_assignable_v<T> && std::is_nothrow_default_constructible_v<T>,
                "SpscRing items must be nothrow default-constructible and copy-assignable");

 public:
  static constexpr std::size_t kCapacity = Capacity;

  SpscRing() noexcept = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer: appends item, or drops it and counts it in dropped() when the ring is full.
  bool try_push(const T& item) noexcept {
    const std::uint64_t tail = tail_.value.load(std::memory_order_relaxed);
    if (tail - head_cache_ >= Capacity) {
      head_cache_ = head_.value.load(std::memory_order_acquire);
      if (tail - head_cache_ >= Capacity) {
        dropped_.value.store(dropped_.value.load(std::memory_order_relaxed) + 1,
                             std::memory_order_relaxed);
        return false;
      }
    }
    slots_[tail & kMask] = item;
    tail_.value.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: takes the oldest item into out; false when the ring is empty.
  bool try_pop(T& out) noexcept {
    const std::uint64_t head = head_.value.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.value.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = slots_[head & kMask];
    head_.value.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Producer: free slots now (the consumer may free more at any time).
  std::size_t write_available() const noexcept {
    const std::uint64_t tail = tail_.value.load(std::memory_order_relaxed);
    return Capacity - static_cast<std::size_t>(tail - head_.value.load(std::memory_order_acquire));
  }
  /// Items in the ring at some instant (exact when called by either side with the other idle).
  std::size_t size() const noexcept {
    const std::uint64_t head = head_.value.load(std::memory_order_acquire);
    return static_cast<std::size_t>(tail_.value.load(std::memory_order_acquire) - head);
  }
  bool empty() const noexcept { return size() == 0; }
  /// Items pushed successfully since construction.
  std::uint64_t pushed() const noexcept { return tail_.value.load(std::memory_order_acquire); }
  /// Items dropped because the ring was full, since construction.
  std::uint64_t dropped() const noexcept { return dropped_.value.load(std::memory_order_relaxed); }
  static constexpr std::size_t capacity() noexcept { return Capacity; }

 private:
  static constexpr std::uint64_t kMask = Capacity - 1;

  struct alignas(kCacheLine) Index {
    std::atomic<std::uint64_t> value{0};
  };

  // producer side: its index, its cache of the consumer's, and the drop counter
  Index tail_;
  alignas(kCacheLine) std::uint64_t head_cache_{0};
  Index dropped_;
  // consumer side
  Index head_;
  alignas(kCacheLine) std::uint64_t tail_cache_{0};
  alignas(kCacheLine) std::array<T, Capacity> slots_{};
};

}  // namespace iad::rt
