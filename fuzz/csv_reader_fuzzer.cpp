// The CSV log reader on arbitrary bytes: never a crash or a hang; errors are errors.
#include <cstdint>
#include <string_view>

#include "iad/io/csv_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  iad::io::ReadOptions o;
  o.period = 0.002;
  (void)iad::io::parse_log(text, "fuzz.csv", o);
  o.required = {"time", "x_force"};
  o.period = 0.0;
  (void)iad::io::parse_log(text, "fuzz.csv", o);
  return 0;
}
