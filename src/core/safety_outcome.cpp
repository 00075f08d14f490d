#include "iad/core/safety_outcome.hpp"

#include <cstdio>

namespace iad {

void SafetyOutcome::observe(double t, const SafetyReport& r) {
  for (int f = 0; f < kFaultCount; ++f) {
    const auto fault = static_cast<Fault>(f);
    if (seen_.has(fault) || !(r.active.has(fault) || r.latched.has(fault))) continue;
    seen_.add(fault);
    events_.push_back({t, fault, r.axes[static_cast<std::size_t>(f)], r.latched.has(fault)});
  }
  last_ = r;
}

std::string SafetyOutcome::summary(const std::vector<std::string_view>& names) const {
  const auto axes = [&](std::uint8_t bits) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if ((bits >> i) & 1u) s += (s.empty() ? "" : ", ") + std::string(names[i]);
    }
    return s.empty() ? std::string("the device") : s;
  };
  std::string out;
  if (events_.empty()) {
    out = "safety: no fault\n";
  } else {
    out = "safety: " + std::to_string(events_.size()) + " fault" +
          (events_.size() == 1 ? "" : "s") + "\n";
    for (const SafetyEvent& e : events_) {
      char line[160];
      std::snprintf(line, sizeof line, "  %9.3f s  %-17s on %s%s\n", e.time, to_string(e.fault),
                    axes(e.axes).c_str(), e.latched ? ", latched" : ", reported");
      out += line;
    }
  }
  out += std::string("  at the end: ") + to_string(last_.mode);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int b = static_cast<int>(i);
    const char* s = last_.torque_off.test(b) ? "torque off"
                    : last_.holding.test(b)  ? "holding"
                    : last_.ramping.test(b)  ? "ramping"
                                             : nullptr;
    if (s != nullptr) out += std::string(", ") + std::string(names[i]) + " " + s;
  }
  if (last_.any_latched()) {
    out += std::string("; first latched ") + to_string(last_.first) +
           " (reset_faults() clears it once no cause persists)";
  }
  return out + "\n";
}

}  // namespace iad
