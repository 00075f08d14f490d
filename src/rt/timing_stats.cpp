#include "iad/rt/timing_stats.hpp"

#include <algorithm>
#include <cmath>

namespace iad::rt {

TimingStats::TimingStats(std::size_t capacity) : samples_(std::max<std::size_t>(capacity, 1)) {}

void TimingStats::record(std::int64_t ns) noexcept {
  // exact moments
  if (count_ == 0) {
    min_ = ns;
    max_ = ns;
  } else {
    min_ = std::min(min_, ns);
    max_ = std::max(max_, ns);
  }
  sum_ += static_cast<double>(ns);
  ++count_;

  // reservoir: keep every sample until full, then replace a random slot with probability cap/n
  if (stored_ < samples_.size()) {
    samples_[stored_++] = ns;
    return;
  }
  rng_ ^= rng_ << 13;
  rng_ ^= rng_ >> 7;
  rng_ ^= rng_ << 17;
  const std::uint64_t j = rng_ % count_;
  if (j < samples_.size()) samples_[static_cast<std::size_t>(j)] = ns;
}

void TimingStats::clear() noexcept {
  stored_ = 0;
  count_ = 0;
  sum_ = 0.0;
  min_ = 0;
  max_ = 0;
  rng_ = 0x9E3779B97F4A7C15ull;
}

TimingSummary TimingStats::summary() const {
  TimingSummary s;
  s.count = count_;
  if (count_ == 0) return s;
  s.mean_ns = sum_ / static_cast<double>(count_);
  s.min_ns = min_;
  s.max_ns = max_;
  s.exact = count_ <= samples_.size();

  // nearest-rank percentiles of the kept samples: the smallest value with >= q of them at or below
  std::vector<std::int64_t> v(samples_.begin(),
                              samples_.begin() + static_cast<std::ptrdiff_t>(stored_));
  std::sort(v.begin(), v.end());
  const auto rank = [&](double q) {
    const double r = std::ceil(q * static_cast<double>(v.size()));
    const auto i = static_cast<std::size_t>(std::max(r, 1.0)) - 1;
    return v[std::min(i, v.size() - 1)];
  };
  s.p50_ns = rank(0.50);
  s.p99_ns = rank(0.99);
  return s;
}

}  // namespace iad::rt
