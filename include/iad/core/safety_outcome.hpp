#pragma once
/// SafetyOutcome: what the safety functions did over a run, for a report (simulate, replay,
/// run): each fault with the time it first latched and the axes it was seen on, and how the
/// run ended. Not RT code (it allocates); it reads the SafetyReport of each command frame.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "iad/core/safety_monitor.hpp"

namespace iad {

struct SafetyEvent {
  double time{0.0};  ///< when the fault first latched (or was first seen, for warn) [s]
  Fault fault{Fault::ForceInvalid};
  std::uint8_t axes{0};  ///< where it was seen (bit i: axis i; 0: the whole device)
  bool latched{true};    ///< false: reported only (its function is warn, or enabling)
};

class SafetyOutcome {
 public:
  /// Folds in one frame's report at time t.
  void observe(double t, const SafetyReport& r);

  const std::vector<SafetyEvent>& events() const noexcept { return events_; }
  const SafetyReport& last() const noexcept { return last_; }
  /// Lines like "  1.500 s  encoder-jump (x), latched" and the end: the mode and each axis's
  /// stop, with `names` as the axis names.
  std::string summary(const std::vector<std::string_view>& names) const;

 private:
  std::vector<SafetyEvent> events_;
  FaultSet seen_;
  SafetyReport last_;
};

}  // namespace iad
