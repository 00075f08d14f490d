#include "iad/device/netft_rdt.hpp"

#include <cmath>

namespace iad::device::rdt {
namespace {

void put16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}

void put32(std::uint8_t* p, std::uint32_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

std::uint16_t get16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

std::uint32_t get32(const std::uint8_t* p) noexcept {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

}  // namespace

bool Scale::valid() const noexcept {
  return std::isfinite(counts_per_force) && counts_per_force > 0.0 &&
         std::isfinite(counts_per_torque) && counts_per_torque > 0.0;
}

std::array<std::uint8_t, kRequestSize> encode_request(const Request& r) noexcept {
  std::array<std::uint8_t, kRequestSize> b{};
  put16(b.data(), kHeader);
  put16(b.data() + 2, static_cast<std::uint16_t>(r.command));
  put32(b.data() + 4, r.sample_count);
  return b;
}

std::optional<Request> decode_request(std::span<const std::uint8_t> bytes) noexcept {
  if (bytes.size() != kRequestSize || get16(bytes.data()) != kHeader) return std::nullopt;
  const std::uint16_t c = get16(bytes.data() + 2);
  switch (static_cast<Command>(c)) {
    case Command::StopStreaming:
    case Command::StartRealTime:
    case Command::StartBuffered:
    case Command::SetBias:
      return Request{static_cast<Command>(c), get32(bytes.data() + 4)};
  }
  return std::nullopt;
}

std::array<std::uint8_t, kRecordSize> encode_record(const Record& r) noexcept {
  std::array<std::uint8_t, kRecordSize> b{};
  put32(b.data(), r.rdt_sequence);
  put32(b.data() + 4, r.ft_sequence);
  put32(b.data() + 8, r.status);
  for (std::size_t i = 0; i < 6; ++i)
    put32(b.data() + 12 + 4 * i, static_cast<std::uint32_t>(r.counts[i]));
  return b;
}

std::optional<Record> decode_record(std::span<const std::uint8_t> bytes) noexcept {
  if (bytes.size() != kRecordSize) return std::nullopt;
  Record r;
  r.rdt_sequence = get32(bytes.data());
  r.ft_sequence = get32(bytes.data() + 4);
  r.status = get32(bytes.data() + 8);
  for (std::size_t i = 0; i < 6; ++i)
    r.counts[i] = static_cast<std::int32_t>(get32(bytes.data() + 12 + 4 * i));
  return r;
}

std::array<double, 6> wrench(const Record& r, const Scale& s) noexcept {
  std::array<double, 6> w{};
  for (std::size_t i = 0; i < 6; ++i) {
    w[i] = static_cast<double>(r.counts[i]) / (i < 3 ? s.counts_per_force : s.counts_per_torque);
  }
  return w;
}

void SequenceTracker::advance(std::uint32_t ahead) noexcept {
  seen_ = (ahead >= 64 ? 0 : seen_ << ahead) | 1u;
  last_ += ahead;
}

SequenceCheck SequenceTracker::observe(std::uint32_t sequence) noexcept {
  ++received_;
  SequenceCheck c;
  if (!started_) {
    started_ = true;
    last_ = sequence;
    seen_ = ~std::uint64_t{0};  // what came before the stream is no gap
    ++accepted_;
    c.accept = true;
    return c;
  }
  // the distances modulo 2^32: ahead by less than half the range is newer
  constexpr std::uint32_t kHalf = 0x80000000u;
  const std::uint32_t ahead = sequence - last_;
  if (held_) {
    const std::uint32_t after = sequence - held_sequence_;
    if (after != 0 && after < kHalf && after - 1 <= jump_max_) {
      // it continues the held record: the stream did jump; the held one is superseded
      const std::uint32_t jump = held_sequence_ - last_;
      c.missing = (jump - 1) + (after - 1);
      advance(jump);
      advance(after);
      held_ = false;
      lost_ += c.missing;
      ++stale_;
      ++accepted_;
      c.accept = true;
      c.superseded = true;
      return c;
    }
  }
  if (ahead == 0 || ahead >= kHalf) {  // not newer: a duplicate, or late (a held one stays)
    ++stale_;
    const std::uint32_t back = last_ - sequence;
    if (back < 64 && ((seen_ >> back) & 1u) == 0) {
      seen_ |= std::uint64_t{1} << back;
      if (lost_ > 0) --lost_;
      c.late = true;
    }
    return c;
  }
  if (held_) {  // this one is newer than the last accepted, and does not continue the held one
    held_ = false;
    ++refuted_;
    c.refuted = true;
  }
  if (ahead - 1 > jump_max_) {  // too far to believe alone: wait for the next record
    held_ = true;
    held_sequence_ = sequence;
    c.held = true;
    return c;
  }
  c.missing = ahead - 1;
  advance(ahead);
  lost_ += c.missing;
  ++accepted_;
  c.accept = true;
  return c;
}

}  // namespace iad::device::rdt
