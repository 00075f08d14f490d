#include "iad/sim/faults.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "iad/core/validation.hpp"
#include "iad/sim/simulated_device.hpp"

namespace iad::sim {

namespace {

using E = FaultEvent;

// the one table of fault kinds: the parser, the defaults, the help, --list and the docs' list
// come from it. Columns: kind, name, what it does; takes :D, default D [s] (< 0: to the end);
// takes /AXIS, default axis; takes =VALUE, default VALUE, its unit, VALUE > 0
constexpr FaultKindInfo kKinds[] = {
    {FaultKind::Dropout, "dropout",
     "sensor frames stop arriving: the controller gets the last frame it received again", true, 0.1,
     false, E::kDefaultAxis, false, 0.0, "", false},
    {FaultKind::Nan, "nan", "every force and position of the frame is NaN", true, 0.02, false,
     E::kDefaultAxis, false, 0.0, "", false},
    {FaultKind::Spike, "spike",
     "the force reading on AXIS is VALUE (by default far beyond the sensor's range)", true, 0.01,
     true, 0, true, 1e4, "N", false},
    {FaultKind::StuckForce, "stuck-force",
     "the force reading on AXIS (by default every axis) keeps its value of the first period", true,
     -1.0, true, E::kEveryAxis, false, 0.0, "", false},
    {FaultKind::EncoderGlitch, "encoder-glitch", "the position reading on AXIS is offset by VALUE",
     true, -1.0, true, 0, true, 0.1, "m", false},
    {FaultKind::CurrentLimit, "current-limit",
     "the drive on AXIS (by default every drive) delivers 30 % of the commanded current", true,
     -1.0, true, E::kEveryAxis, false, 0.0, "", false},
    {FaultKind::PayloadDrop, "payload-drop", "the payload goes to 0 kg", false, -1.0, false,
     E::kDefaultAxis, false, 0.0, "", false},
    {FaultKind::PayloadAdd, "payload-add",
     "VALUE is added to the payload, the total capped at the plant's maximum (the default)", false,
     -1.0, false, E::kDefaultAxis, true, PlantParams::kPayloadMax, "kg", true},
    {FaultKind::Overrun, "overrun",
     "the controller misses periods: no step, the drives keep the last command", true, 0.05, false,
     E::kDefaultAxis, false, 0.0, "", false},
    {FaultKind::Release, "release", "the operator lets go of the handle: no operator force", true,
     -1.0, false, E::kDefaultAxis, false, 0.0, "", false},
    {FaultKind::TimeJump, "time-jump", "the frame's time is VALUE ahead of the true time", true,
     0.0, false, E::kDefaultAxis, true, 1.0, "s", true},
    {FaultKind::TimeReverse, "time-reverse",
     "the frame's time is one period before the previous frame's: time runs backward", true, 0.0,
     false, E::kDefaultAxis, false, 0.0, "", false},
    {FaultKind::Estop, "estop", "the emergency-stop input is pressed", true, -1.0, false,
     E::kDefaultAxis, false, 0.0, "", false},
    {FaultKind::EnablingRelease, "enabling-release", "the enabling (dead-man) input is let go",
     true, -1.0, false, E::kDefaultAxis, false, 0.0, "", false},
};

constexpr std::string_view kSyntax = "KIND@S[:D][/AXIS][=VALUE]";

// a finite number, the whole of s
bool parse_number(std::string_view s, double& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

bool is_payload(FaultKind k) noexcept {
  return k == FaultKind::PayloadDrop || k == FaultKind::PayloadAdd;
}

// "a, b and c": the names of the kinds that take an axis / a value
template <class Pred>
std::string kinds_that(Pred pred) {
  std::vector<std::string_view> names;
  for (const FaultKindInfo& i : kKinds) {
    if (pred(i)) names.push_back(i.name);
  }
  std::string s;
  for (std::size_t j = 0; j < names.size(); ++j) {
    s += (j == 0 ? "" : (j + 1 == names.size() ? " and " : ", ")) + std::string(names[j]);
  }
  return s;
}

std::string axis_name(int axis) {
  if (axis == E::kEveryAxis) return "every axis";
  if (axis >= 0 && axis < kIadAxes)
    return std::string(kIadAxisNames[static_cast<std::size_t>(axis)]);
  return "axis " + std::to_string(axis);
}

std::string duration_text(double d) {
  if (d < 0.0) return "until the end";
  return d == 0.0 ? "one period" : format_number(d) + " s";
}

}  // namespace

std::span<const FaultKindInfo> list_fault_kinds() noexcept {
  return kKinds;
}

const FaultKindInfo& fault_kind_info(FaultKind k) noexcept {
  for (const FaultKindInfo& i : kKinds) {
    if (i.kind == k) return i;
  }
  return kKinds[0];  // unreachable: the table has every kind (fault_parse_test checks it)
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

std::string format_fault_kinds() {
  std::string s = "--fault " + std::string(kSyntax) +
                  ": S the start [s] >= 0, D the duration [s] > 0, AXIS x, y,\n"
                  "z or theta, VALUE in SI units (on theta rad for m, N·m for N). Each kind's "
                  "form and defaults:\n";
  for (const FaultKindInfo& i : kKinds) {
    std::string form = std::string(i.name) + "@S";
    if (i.takes_duration) form += "[:D]";
    if (i.takes_axis) form += "[/AXIS]";
    if (i.takes_value) form += "[=VALUE]";
    std::string defaults = i.takes_duration ? "D " + duration_text(i.default_duration) : "at S";
    if (i.takes_axis) defaults += ", AXIS " + axis_name(i.default_axis);
    if (i.takes_value) {
      defaults += ", VALUE " + format_number(i.default_value) + " " + std::string(i.unit);
    }
    form.resize(std::max<std::size_t>(form.size() + 2, 38), ' ');
    s += "  " + form + defaults + "\n      " + std::string(i.description) + "\n";
  }
  return s;
}

FaultEvent with_defaults(FaultEvent e) noexcept {
  const FaultKindInfo& i = fault_kind_info(e.kind);
  if (i.takes_axis && e.axis == FaultEvent::kDefaultAxis) e.axis = i.default_axis;
  if (i.takes_value && std::isnan(e.value)) e.value = i.default_value;
  return e;
}

Expected<FaultEvent> parse_fault(std::string_view spec) {
  const std::string what = "--fault '" + std::string(spec) + "'";
  const auto fail = [&](const std::string& message) {
    return unexpected(ErrorCode::InvalidArgument, what + ": " + message);
  };
  const auto at = spec.find('@');
  if (at == std::string_view::npos) return fail("expected " + std::string(kSyntax));
  const std::string_view kind = spec.substr(0, at);
  const FaultKindInfo* info = nullptr;
  std::string names;
  for (const FaultKindInfo& i : kKinds) {
    names += (names.empty() ? "" : ", ") + std::string(i.name);
    if (i.name == kind) info = &i;
  }
  if (info == nullptr) {
    return fail("unknown fault '" + std::string(kind) + "' (faults: " + names + ")");
  }
  FaultEvent e;
  e.kind = info->kind;
  // split S[:D][/AXIS][=VALUE] from the right
  std::string_view rest = spec.substr(at + 1);
  std::optional<std::string_view> duration, axis, value;
  if (const auto eq = rest.find('='); eq != std::string_view::npos) {
    value = rest.substr(eq + 1);
    rest = rest.substr(0, eq);
  }
  if (const auto slash = rest.find('/'); slash != std::string_view::npos) {
    axis = rest.substr(slash + 1);
    rest = rest.substr(0, slash);
  }
  if (const auto colon = rest.find(':'); colon != std::string_view::npos) {
    duration = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
  }
  // S, then D
  if (!parse_number(rest, e.start) || e.start < 0.0) {
    return fail("the start S must be a number of seconds >= 0 (got '" + std::string(rest) + "')");
  }
  if (duration) {
    if (!info->takes_duration) {
      return fail(std::string(info->name) + " takes no duration (it acts once, at S)");
    }
    if (!parse_number(*duration, e.duration) || e.duration <= 0.0) {
      return fail("the duration D must be a number of seconds > 0 (got '" + std::string(*duration) +
                  "')");
    }
  } else {
    e.duration = info->default_duration;
  }
  // AXIS
  if (axis) {
    if (!info->takes_axis) {
      return fail(std::string(info->name) + " takes no /AXIS (only " +
                  kinds_that([](const FaultKindInfo& i) { return i.takes_axis; }) + " do)");
    }
    for (std::size_t i = 0; i < kIadAxisNames.size(); ++i) {
      if (*axis == kIadAxisNames[i]) e.axis = static_cast<int>(i);
    }
    if (e.axis == FaultEvent::kDefaultAxis) {
      return fail("the axis must be x, y, z or theta (got '" + std::string(*axis) + "')");
    }
  }
  // VALUE
  if (value) {
    if (!info->takes_value) {
      return fail(std::string(info->name) + " takes no =VALUE (only " +
                  kinds_that([](const FaultKindInfo& i) { return i.takes_value; }) + " do)");
    }
    const std::string unit(info->unit);
    if (!parse_number(*value, e.value)) {
      return fail("the value must be a finite number [" + unit + "] (got '" + std::string(*value) +
                  "')");
    }
    if (info->value_positive && !(e.value > 0.0)) {
      return fail("the value must be > 0 " + unit + " (got '" + std::string(*value) + "')");
    }
  }
  return with_defaults(e);
}

Expected<FaultInjector> FaultInjector::create(std::span<const FaultEvent> events, double period) {
  if (!(period > 0.0) || !std::isfinite(period)) {
    return unexpected(ErrorCode::InvalidArgument,
                      "faults: the period must be > 0 s (got " + format_number(period) + ")");
  }
  std::vector<FaultEvent> resolved;
  resolved.reserve(events.size());
  for (std::size_t j = 0; j < events.size(); ++j) {
    const FaultEvent e = with_defaults(events[j]);
    const FaultKindInfo& info = fault_kind_info(e.kind);
    const std::string what = "fault " + std::to_string(j) + " (" + std::string(info.name) + " at " +
                             format_number(e.start) + " s)";
    const auto fail = [&](const std::string& message) {
      return unexpected(ErrorCode::InvalidArgument, what + ": " + message);
    };
    if (!(e.start >= 0.0) || !std::isfinite(e.start)) {
      return fail("start must be >= 0 s (got " + format_number(e.start) + ")");
    }
    if (std::isnan(e.duration)) {
      return fail("duration must be a number of seconds (< 0: until the end)");
    }
    if (!info.takes_axis && e.axis != FaultEvent::kDefaultAxis) {
      return fail("takes no axis (got " + std::to_string(e.axis) + ")");
    }
    if (info.takes_axis && !(e.axis >= 0 && e.axis < kIadAxes) &&
        !(e.axis == FaultEvent::kEveryAxis && info.default_axis == FaultEvent::kEveryAxis)) {
      return fail("axis must be 0 (x) to 3 (theta) (got " + std::to_string(e.axis) + ")");
    }
    if (!info.takes_value && !std::isnan(e.value)) {
      return fail("takes no value (got " + format_number(e.value) + ")");
    }
    if (info.takes_value &&
        (!std::isfinite(e.value) || (info.value_positive && !(e.value > 0.0)))) {
      return fail("value must be a finite number" +
                  std::string(info.value_positive ? " > 0 " : " ") + std::string(info.unit) +
                  " (got " + format_number(e.value) + ")");
    }
    resolved.push_back(e);
  }
  return FaultInjector(std::move(resolved), period);
}

void FaultInjector::begin_period(double t) noexcept {
  t_ = t;
  released_ = overrun_ = false;
  weak_drive_ = AxisMask{};
  for (std::size_t j = 0; j < events_.size(); ++j) {
    const FaultEvent& e = events_[j];
    State& s = state_[j];
    if (e.duration == 0.0) {
      s.active = !is_payload(e.kind) && !s.fired && t >= e.start;  // one period
      s.fired = s.fired || s.active;
    } else {
      s.active =
          !is_payload(e.kind) && t >= e.start && (e.duration < 0.0 || t < e.start + e.duration);
    }
    if (!s.active) continue;
    released_ = released_ || e.kind == FaultKind::Release;
    overrun_ = overrun_ || e.kind == FaultKind::Overrun;
    if (e.kind == FaultKind::CurrentLimit) {
      weak_drive_.bits |= e.axis == FaultEvent::kEveryAxis ? 0xFu : 1u << e.axis;
    }
  }
}

std::optional<double> FaultInjector::payload_change(double payload) noexcept {
  std::optional<double> changed;
  for (std::size_t j = 0; j < events_.size(); ++j) {
    const FaultEvent& e = events_[j];
    State& s = state_[j];
    if (!is_payload(e.kind) || s.done || !(t_ >= e.start)) continue;
    payload = e.kind == FaultKind::PayloadDrop
                  ? 0.0
                  : std::min(payload + e.value, PlantParams::kPayloadMax);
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
  // stuck-force: the force of the event's first acting period, held on its axis (or all)
  each(FaultKind::StuckForce, [&](const FaultEvent& e, State& s) {
    if (!s.armed) s.held = frame.force;
    s.armed = true;
    if (e.axis == FaultEvent::kEveryAxis) {
      frame.force = s.held;
    } else {
      frame.force[e.axis] = s.held[e.axis];
    }
  });
  // encoder-glitch: an offset on the position reading
  each(FaultKind::EncoderGlitch,
       [&](const FaultEvent& e, State&) { frame.position[e.axis] += e.value; });
  // spike: the force reading replaced by an impulse
  each(FaultKind::Spike, [&](const FaultEvent& e, State&) { frame.force[e.axis] = e.value; });
  // nan: every force and position
  each(FaultKind::Nan, [&](const FaultEvent&, State&) {
    frame.force.setConstant(std::numeric_limits<double>::quiet_NaN());
    frame.position.setConstant(std::numeric_limits<double>::quiet_NaN());
  });
  // time-jump: the time ahead of the truth
  each(FaultKind::TimeJump, [&](const FaultEvent& e, State&) { frame.time += e.value; });
  // time-reverse: one period before the previous frame's
  const double previous = has_emitted_ ? last_time_ : t_ - period_;
  each(FaultKind::TimeReverse, [&](const FaultEvent&, State&) { frame.time = previous - period_; });
  // the operator's inputs
  each(FaultKind::Estop, [&](const FaultEvent&, State&) { frame.estop = true; });
  each(FaultKind::EnablingRelease, [&](const FaultEvent&, State&) { frame.enabling = false; });
  // dropout: the frame the controller last received, again (last: it replaces everything)
  bool dropout = false;
  each(FaultKind::Dropout, [&](const FaultEvent&, State&) { dropout = true; });
  if (dropout && has_delivered_) frame = delivered_;
  last_time_ = frame.time;
  has_emitted_ = true;
}

void FaultInjector::delivered(const SensorFrame<4>& frame) noexcept {
  delivered_ = frame;
  has_delivered_ = true;
}

void FaultInjector::apply_to_command(CommandFrame<4>& command) const noexcept {
  for (int i = 0; i < 4; ++i) {
    if (weak_drive_.test(i)) command.current[i] *= 0.3;
  }
}

}  // namespace iad::sim
