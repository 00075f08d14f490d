#pragma once
/// TimingStats: a preallocated reservoir of durations [ns] with exact count, mean, min and max,
/// and percentiles computed after the run.
///
/// record() keeps every sample while fewer than capacity() have been seen; beyond that it keeps
/// a uniform random subset of capacity() samples (reservoir sampling, Vitter's algorithm R, with
/// a fixed-seed xorshift generator), so p50 and p99 are exact up to capacity() samples and
/// estimates beyond. count, mean, min and max are always exact.
/// RT-safe: record() is noexcept and never allocates; construction and summary() allocate.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace iad::rt {

/// Statistics of one series of durations [ns]. All zero when count == 0.
struct TimingSummary {
  std::uint64_t count{0};  ///< samples recorded
  double mean_ns{0.0};
  std::int64_t min_ns{0};
  std::int64_t p50_ns{0};  ///< median (nearest rank)
  std::int64_t p99_ns{0};  ///< 99th percentile (nearest rank)
  std::int64_t max_ns{0};
  bool exact{true};  ///< false: percentiles estimated from a reservoir of the samples
};

class TimingStats {
 public:
  /// Preallocates room for capacity samples (>= 1).
  explicit TimingStats(std::size_t capacity = kDefaultCapacity);

  static constexpr std::size_t kDefaultCapacity = std::size_t{1} << 16;

  /// Adds one duration [ns]. RT-safe.
  void record(std::int64_t ns) noexcept;
  /// Forgets every sample (keeps the storage). RT-safe.
  void clear() noexcept;

  /// p50, p99, max, mean of what was recorded. Allocates: call after the run.
  TimingSummary summary() const;

  std::uint64_t count() const noexcept { return count_; }
  std::size_t capacity() const noexcept { return samples_.size(); }

 private:
  std::vector<std::int64_t> samples_;  // sized at construction, never resized
  std::size_t stored_{0};
  std::uint64_t count_{0};
  double sum_{0.0};
  std::int64_t min_{0};
  std::int64_t max_{0};
  std::uint64_t rng_{0x9E3779B97F4A7C15ull};
};

}  // namespace iad::rt
