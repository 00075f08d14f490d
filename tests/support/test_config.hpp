#pragma once
// Configs for the tests: configs/iad4.yaml as shipped, or with a line changed (any key, at any
// depth).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "fixtures.hpp"

namespace {

/// The config text with the line of `key` (at any depth, its first occurrence) set to `value`;
/// a key the text does not have is a test failure (the edit would do nothing).
inline std::string with_line(std::string text, const std::string& key, const std::string& value) {
  std::size_t at = 0;
  while ((at = text.find(key + ":", at)) != std::string::npos) {
    const auto line = text.rfind('\n', at);
    const auto start = line == std::string::npos ? 0 : line + 1;
    if (text.find_first_not_of(' ', start) == at) break;  // the key starts its line
    at += key.size();
  }
  if (at == std::string::npos) {
    ADD_FAILURE() << "the config has no line '" << key << ":': the edit would do nothing";
    return text;
  }
  const auto end = text.find('\n', at);
  return text.replace(at, end - at, key + ": " + value);
}

/// The config the product ships (its path; iad::test::shipped_config() is it loaded), which the
/// tests that run the real-time loop in a process of its own (`run --device hw`, `serve`) use as it
/// is: on a loaded machine their overruns latch `overrun`, and they assert what the product does
/// then (loaded_machine.hpp).
inline std::string shipped_config_path() {
  return IAD_SOURCE_DIR "/configs/iad4.yaml";
}

}  // namespace
