// The YAML config loader on arbitrary text: never a crash or a hang; errors are errors.
#include <cstdint>
#include <string_view>

#include "iad/io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto c = iad::io::parse_config(text, "fuzz.yaml");
  if (c) (void)iad::io::to_yaml(*c);  // a config that loads also writes
  return 0;
}
