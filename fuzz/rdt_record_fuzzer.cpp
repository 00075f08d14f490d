// The Net F/T RDT parsers on arbitrary datagrams: never a crash; what decodes re-encodes to the
// same bytes.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "iad/device/netft_rdt.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace rdt = iad::device::rdt;
  const std::span<const std::uint8_t> bytes(data, size);
  if (const auto r = rdt::decode_record(bytes)) {
    const auto again = rdt::encode_record(*r);
    if (std::memcmp(again.data(), data, rdt::kRecordSize) != 0) std::abort();
    (void)rdt::wrench(*r, {1e6, 1e6});
  }
  if (const auto q = rdt::decode_request(bytes)) {
    const auto again = rdt::encode_request(*q);
    if (std::memcmp(again.data(), data, rdt::kRequestSize) != 0) std::abort();
  }
  // the sequence trackers (without and with the hold of far jumps) on every 4-byte word: every
  // record is accounted for once, as accepted, stale, refuted or (the last) held
  rdt::SequenceTracker t, held(8);
  for (std::size_t i = 0; i + 4 <= size; i += 4) {
    const std::uint32_t s = (std::uint32_t{data[i]} << 24) | (std::uint32_t{data[i + 1]} << 16) |
                            (std::uint32_t{data[i + 2]} << 8) | data[i + 3];
    (void)t.observe(s);
    (void)held.observe(s);
  }
  for (const auto* k : {&t, &held}) {
    if (k->received() != size / 4) std::abort();
    if (k->accepted() + k->stale() + k->refuted() + (k->holding() ? 1 : 0) != k->received())
      std::abort();
  }
  if (t.holding() || t.refuted() != 0) std::abort();  // kNoHold never holds
  return 0;
}
