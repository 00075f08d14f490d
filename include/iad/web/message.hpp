#pragma once
/// The messages of `iadctl serve`'s WebSocket (docs/serve.md): the page's four kinds parsed from
/// JSON text, strictly (one object, known keys, the right types, nothing after it), and the
/// pieces of the server's JSON. Web-thread code: it allocates; never called by the loop.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "iad/core/expected.hpp"

namespace iad::web {

/// Messages longer than this are ignored unread [bytes].
inline constexpr std::size_t kMessageMax = 4096;

/// {"type":"force","value":[fx,fy,fz,tz]}: every value finite.
struct ForceMessage {
  std::array<double, 4> value{};
};

/// {"type":"set","key":K,"value":V}: V a string, a bool, a number or an array of numbers.
struct SetMessage {
  std::string key;
  std::variant<std::string, bool, double, std::vector<double>> value;
};

/// {"type":"fault","spec":"KIND@S[:D][/AXIS][=VALUE]"} (the spec is parsed by sim::parse_fault).
struct FaultMessage {
  std::string spec;
};

/// {"type":"reset_faults"}.
struct ResetMessage {};

using ClientMessage = std::variant<ForceMessage, SetMessage, FaultMessage, ResetMessage>;

/// One message of the page; an error says what was wrong (malformed JSON, an unknown type or
/// key, a wrong type, a non-finite number, more than kMessageMax bytes).
Expected<ClientMessage> parse_client_message(std::string_view text);

/// "[a,b,c]" of JSON numbers (null where not finite), in the shortest round-trip form.
std::string json_array(const double* values, std::size_t n);

}  // namespace iad::web
