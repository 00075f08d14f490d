#pragma once
/// The names of an enumeration, spelled once: a table of (value, name) beside each enum, read by
/// its to_string, by from_string and by the config (loader, writer, reference). An enum takes
/// part by declaring `constexpr std::span<const EnumName<E>> enum_names(E)` (found by ADL)
/// beside its table.
///
/// RT-safe: lookups are constexpr, noexcept and allocation-free.

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace iad {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The name of `e` in `table`, or "unknown".
template <class E>
constexpr const char* name_in(std::span<const EnumName<E>> table, E e) noexcept {
  for (const auto& n : table) {
    if (n.value == e) return n.name;
  }
  return "unknown";
}

/// The value named `name`, or nullopt (names are case-sensitive).
template <class E>
constexpr std::optional<E> from_string(std::string_view name) noexcept {
  for (const auto& n : enum_names(E{})) {
    if (name == n.name) return n.value;
  }
  return std::nullopt;
}

/// "a, b or c": the names of E, for messages.
template <class E>
std::string enum_choices(std::string_view last_separator = " or ") {
  std::string s;
  const auto names = enum_names(E{});
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? std::string(last_separator) : std::string(", ");
    s += names[i].name;
  }
  return s;
}

}  // namespace iad
