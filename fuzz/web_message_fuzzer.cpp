// The page's messages of `iadctl serve` (iad::web::parse_client_message) on arbitrary text: never
// a crash; what parses is within its contract (a force of 4 finite numbers, a set's key and
// value, a fault's spec, no more than kMessageMax bytes read).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "iad/web/message.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto m = iad::web::parse_client_message(text);
  if (!m) return 0;
  if (size > iad::web::kMessageMax) std::abort();
  if (const auto* f = std::get_if<iad::web::ForceMessage>(&*m)) {
    for (double v : f->value)
      if (!std::isfinite(v)) std::abort();
  }
  if (const auto* s = std::get_if<iad::web::SetMessage>(&*m)) {
    if (const auto* xs = std::get_if<std::vector<double>>(&s->value)) {
      for (double v : *xs)
        if (!std::isfinite(v)) std::abort();
    }
  }
  return 0;
}
