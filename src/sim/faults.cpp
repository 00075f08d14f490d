#include "iad/sim/faults.hpp"

#include <charconv>
#include <cmath>

namespace iad::sim {

std::string_view to_string(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::Dropout:
      return "dropout";
    case FaultKind::Nan:
      return "nan";
    case FaultKind::Spike:
      return "spike";
    case FaultKind::StuckForce:
      return "stuck-force";
    case FaultKind::EncoderGlitch:
      return "encoder-glitch";
    case FaultKind::CurrentLimit:
      return "current-limit";
    case FaultKind::PayloadDrop:
      return "payload-drop";
    case FaultKind::PayloadAdd:
      return "payload-add";
    case FaultKind::Overrun:
      return "overrun";
    case FaultKind::Release:
      return "release";
  }
  return "unknown";
}

const std::vector<FaultKind>& all_fault_kinds() {
  static const std::vector<FaultKind> kinds = {FaultKind::Dropout,       FaultKind::Nan,
                                               FaultKind::Spike,         FaultKind::StuckForce,
                                               FaultKind::EncoderGlitch, FaultKind::CurrentLimit,
                                               FaultKind::PayloadDrop,   FaultKind::PayloadAdd,
                                               FaultKind::Overrun,       FaultKind::Release};
  return kinds;
}

namespace {
bool parse_seconds(std::string_view s, double& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out) && out >= 0.0;
}
}  // namespace

Expected<FaultEvent> parse_fault(std::string_view spec) {
  const std::string what = "--fault '" + std::string(spec) + "'";
  const auto at = spec.find('@');
  if (at == std::string_view::npos) {
    return unexpected(ErrorCode::InvalidArgument, what + ": expected KIND@SECONDS[:DURATION]");
  }
  const std::string_view kind = spec.substr(0, at);
  FaultEvent e;
  bool known = false;
  std::string names;
  for (FaultKind k : all_fault_kinds()) {
    names += (names.empty() ? "" : ", ") + std::string(to_string(k));
    if (to_string(k) == kind) {
      e.kind = k;
      known = true;
    }
  }
  if (!known) {
    return unexpected(ErrorCode::InvalidArgument,
                      what + ": unknown fault '" + std::string(kind) + "' (faults: " + names + ")");
  }
  std::string_view rest = spec.substr(at + 1);
  const auto colon = rest.find(':');
  if (!parse_seconds(rest.substr(0, colon), e.start)) {
    return unexpected(ErrorCode::InvalidArgument, what + ": the start must be seconds >= 0");
  }
  if (colon != std::string_view::npos) {
    if (!parse_seconds(rest.substr(colon + 1), e.duration) || e.duration <= 0.0) {
      return unexpected(ErrorCode::InvalidArgument, what + ": the duration must be seconds > 0");
    }
  } else {
    switch (e.kind) {
      case FaultKind::Dropout:
        e.duration = 0.1;
        break;
      case FaultKind::Nan:
        e.duration = 0.02;
        break;
      case FaultKind::Spike:
        e.duration = 0.01;
        break;
      case FaultKind::Overrun:
        e.duration = 0.05;
        break;
      default:
        e.duration = -1.0;
        break;
    }
  }
  return e;
}

}  // namespace iad::sim
