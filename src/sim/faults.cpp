#include "iad/sim/faults.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "iad/core/validation.hpp"

namespace iad::sim {

namespace {

// the one table of fault kinds: the parser, the help and the docs' list come from it
constexpr FaultKindInfo kKinds[] = {
    {FaultKind::Dropout, "dropout",
     "sensor frames stop arriving: the controller gets the last frame it received again", 0.1},
    {FaultKind::Nan, "nan", "every force and position of the frame is NaN", 0.02},
    {FaultKind::Spike, "spike", "the force on x reads 10 kN, far beyond the sensor's range", 0.01},
    {FaultKind::StuckForce, "stuck-force",
     "the force reading freezes at its value in the fault's first period", -1.0},
    {FaultKind::EncoderGlitch, "encoder-glitch", "the x position reading is offset by 0.1 m", -1.0},
    {FaultKind::CurrentLimit, "current-limit", "the drives deliver 30 % of the commanded current",
     -1.0},
    {FaultKind::PayloadDrop, "payload-drop", "the payload goes to 0 kg at the start", -1.0},
    {FaultKind::PayloadAdd, "payload-add", "the payload goes to 113 kg at the start", -1.0},
    {FaultKind::Overrun, "overrun",
     "the controller misses periods: no step, the drives keep the last command", 0.05},
    {FaultKind::Release, "release", "the operator lets go of the handle: no operator force", -1.0},
};

bool parse_seconds(std::string_view s, double& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out) && out >= 0.0;
}

bool is_payload(FaultKind k) noexcept {
  return k == FaultKind::PayloadDrop || k == FaultKind::PayloadAdd;
}

}  // namespace

std::span<const FaultKindInfo> list_fault_kinds() noexcept {
  return kKinds;
}

const FaultKindInfo& fault_kind_info(FaultKind k) noexcept {
  for (const FaultKindInfo& i : kKinds) {
    if (i.kind == k) return i;
  }
  return kKinds[0];  // unreachable: the table has every kind (faults_test checks it)
}

std::string_view to_string(FaultKind k) noexcept {
  return fault_kind_info(k).name;
}

const std::vector<FaultKind>& all_fault_kinds() {
  static const std::vector<FaultKind> kinds = [] {
    std::vector<FaultKind> v;
    for (const FaultKindInfo& i : kKinds)
      v.push_back(i.kind);
    return v;
  }();
  return kinds;
}

Expected<FaultEvent> parse_fault(std::string_view spec) {
  const std::string what = "--fault '" + std::string(spec) + "'";
  const auto at = spec.find('@');
  if (at == std::string_view::npos) {
    return unexpected(ErrorCode::InvalidArgument, what + ": expected KIND@SECONDS[:DURATION]");
  }
  const std::string_view kind = spec.substr(0, at);
  const FaultKindInfo* info = nullptr;
  std::string names;
  for (const FaultKindInfo& i : kKinds) {
    names += (names.empty() ? "" : ", ") + std::string(i.name);
    if (i.name == kind) info = &i;
  }
  if (info == nullptr) {
    return unexpected(ErrorCode::InvalidArgument,
                      what + ": unknown fault '" + std::string(kind) + "' (faults: " + names + ")");
  }
  FaultEvent e;
  e.kind = info->kind;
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
    e.duration = info->default_duration;
  }
  return e;
}

Expected<FaultInjector> FaultInjector::create(std::span<const FaultEvent> events) {
  for (std::size_t j = 0; j < events.size(); ++j) {
    const FaultEvent& e = events[j];
    const std::string what =
        "fault " + std::to_string(j) + " (" + std::string(to_string(e.kind)) + ")";
    if (!(e.start >= 0.0) || !std::isfinite(e.start)) {
      return unexpected(ErrorCode::InvalidArgument,
                        what + ": start must be >= 0 s (got " + format_number(e.start) + ")");
    }
    if (std::isnan(e.duration)) {
      return unexpected(ErrorCode::InvalidArgument,
                        what + ": duration must be a number of seconds (< 0: until the end)");
    }
  }
  return FaultInjector(events);
}

void FaultInjector::begin_period(double t) noexcept {
  t_ = t;
  released_ = overrun_ = weak_drive_ = false;
  for (std::size_t j = 0; j < events_.size(); ++j) {
    const FaultEvent& e = events_[j];
    State& s = state_[j];
    s.active =
        !is_payload(e.kind) && t >= e.start && (e.duration < 0.0 || t < e.start + e.duration);
    if (!s.active) continue;
    released_ = released_ || e.kind == FaultKind::Release;
    overrun_ = overrun_ || e.kind == FaultKind::Overrun;
    weak_drive_ = weak_drive_ || e.kind == FaultKind::CurrentLimit;
  }
}

std::optional<double> FaultInjector::payload_change(double payload) noexcept {
  std::optional<double> changed;
  for (std::size_t j = 0; j < events_.size(); ++j) {
    const FaultEvent& e = events_[j];
    State& s = state_[j];
    if (!is_payload(e.kind) || s.done || !(t_ >= e.start)) continue;
    payload = e.kind == FaultKind::PayloadDrop ? 0.0 : 113.0;
    s.done = true;
    changed = payload;
  }
  return changed;
}

void FaultInjector::apply_to_frame(SensorFrame<4>& frame) noexcept {
  // apply(event, state) for each event of that kind acting in this period
  const auto each = [this](FaultKind kind, auto&& apply) {
    for (std::size_t j = 0; j < events_.size(); ++j) {
      if (state_[j].active && events_[j].kind == kind) apply(events_[j], state_[j]);
    }
  };
  // stuck-force: the force of the event's first period, held
  each(FaultKind::StuckForce, [&](const FaultEvent&, State& s) {
    if (!s.armed) s.held = frame.force;
    s.armed = true;
    frame.force = s.held;
  });
  // encoder-glitch: an offset on the position reading
  each(FaultKind::EncoderGlitch, [&](const FaultEvent&, State&) { frame.position[0] += 0.1; });
  // spike: the force reading replaced by an impulse
  each(FaultKind::Spike, [&](const FaultEvent&, State&) { frame.force[0] = 1e4; });
  // nan: every force and position
  each(FaultKind::Nan, [&](const FaultEvent&, State&) {
    frame.force.setConstant(std::numeric_limits<double>::quiet_NaN());
    frame.position.setConstant(std::numeric_limits<double>::quiet_NaN());
  });
  // dropout: the frame the controller last received, again (last: it replaces everything)
  bool dropout = false;
  each(FaultKind::Dropout, [&](const FaultEvent&, State&) { dropout = true; });
  if (dropout && has_delivered_) frame = delivered_;
}

void FaultInjector::delivered(const SensorFrame<4>& frame) noexcept {
  delivered_ = frame;
  has_delivered_ = true;
}

void FaultInjector::apply_to_command(CommandFrame<4>& command) const noexcept {
  if (weak_drive_) command.current *= 0.3;
}

}  // namespace iad::sim
