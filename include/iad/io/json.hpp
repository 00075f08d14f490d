#pragma once
/// A small JSON writer: metrics as dotted keys ("fig5.jerk_basic") become nested objects, in
/// insertion order. Numbers are written in their shortest round-trip form; NaN and infinities
/// as null; a list of strings is an array. Not RT code.

#include <filesystem>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "iad/core/expected.hpp"

namespace iad::io {

using JsonStrings = std::vector<std::string>;  ///< written as an array of strings
using JsonScalar = std::variant<double, std::string, bool, JsonStrings>;

/// Ordered (key, value) pairs; a key's dots nest it ("a.b" is {"a": {"b": ...}}).
class JsonTree {
 public:
  void set(std::string dotted_key, JsonScalar value);
  const std::vector<std::pair<std::string, JsonScalar>>& entries() const { return entries_; }
  /// The value of a key, or nullptr.
  const JsonScalar* find(std::string_view dotted_key) const;
  /// Appends every entry of `other` under `prefix.`.
  void merge(const std::string& prefix, const JsonTree& other);
  /// Pretty-printed with two-space indents.
  std::string dump() const;

 private:
  std::vector<std::pair<std::string, JsonScalar>> entries_;
};

/// A JSON string literal with escapes.
std::string json_quote(std::string_view s);
/// A JSON number (shortest round trip), or null when not finite.
std::string json_number(double v);

Expected<void> write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace iad::io
