#pragma once
/// configs/iad4.yaml as the tests load it: read once per test executable, a failure to read it
/// the end of the program (no test means anything without it). For tests that link iad::io.
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "iad/io/config.hpp"

namespace iad::test {

inline const io::Config& shipped_config() {
  static const io::Config c = [] {
    auto r = io::load_config(IAD_SOURCE_DIR "/configs/iad4.yaml");
    if (!r) {
      std::fprintf(stderr, "configs/iad4.yaml: %s\n", r.error().message.c_str());
      std::abort();
    }
    return std::move(*r);
  }();
  return c;
}

}  // namespace iad::test
