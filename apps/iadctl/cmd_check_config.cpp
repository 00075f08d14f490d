/// iadctl check-config FILE: validates a config, prints every error with file, line and key.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "command.hpp"
#include "iad/io/config.hpp"
#include "iad/io/log_format.hpp"
#include "iad/sim/coupled_stability.hpp"

namespace {

using Vec4 = iad::Vec<4>;

std::string axes(const iad::Vec<4>& v) {
  std::string s = "[";
  for (int i = 0; i < 4; ++i)
    s += (i ? ", " : "") + iad::format_number(v[i]);
  return s + "]";
}

int run(const std::string& file, bool reference, bool log_reference) {
  if (reference) {
    std::fputs(iad::io::config_reference_markdown().c_str(), stdout);
    return iadctl::kExitOk;
  }
  if (log_reference) {
    std::fputs(iad::io::log_reference().c_str(), stdout);
    return iadctl::kExitOk;
  }
  if (file.empty()) {
    std::fprintf(stderr, "iadctl check-config: give a config FILE (or --reference)\n");
    return iadctl::kExitBadInput;
  }
  const auto diagnostics = iad::io::check_config(file);
  if (!diagnostics.empty()) {
    for (const auto& d : diagnostics)
      std::fprintf(stderr, "%s\n", d.to_string().c_str());
    std::fprintf(stderr, "%s: %zu error%s\n", file.c_str(), diagnostics.size(),
                 diagnostics.size() == 1 ? "" : "s");
    return iadctl::kExitBadInput;
  }
  const auto config = iad::io::load_config(file);
  const auto& c = config->controller;
  std::printf("%s: ok\n", file.c_str());
  std::printf("  controller        %s, period %s s\n", iad::to_string(c.type),
              iad::format_number(c.period).c_str());
  std::printf("  admittance mass   %s\n", axes(c.admittance.mass).c_str());
  std::printf("  admittance damp.  %s\n", axes(c.admittance.damping).c_str());
  std::printf("  v_sat / delta     %s / %s\n", axes(c.saturation.limit).c_str(),
              axes(c.saturation.delta).c_str());
  std::printf("  a+ / a-           %s / %s\n", axes(c.acceleration.accel).c_str(),
              axes(c.acceleration.decel).c_str());
  std::printf("  virtual limits    %s\n", c.virtual_limits.enabled ? "on" : "off");
  std::printf("  K_P / K_fb        %s / %s\n", axes(c.pid.kp).c_str(),
              axes(c.computed_torque.feedback_gain).c_str());
  std::printf("  model mass        %s\n", axes(c.model.mass).c_str());
  std::printf("  current max       %s A\n", axes(c.drive.current_max).c_str());
  Vec4 stop, lag, distance;
  for (int i = 0; i < 4; ++i) {
    stop[i] = c.stop_deceleration(i);
    lag[i] = c.loop_lag(i);
    distance[i] = c.stopping_distance(i, c.saturation.limit[i]);
  }
  std::printf("  jerk cap / stop   %s / %s\n", axes(c.jerk.jerk_limit).c_str(),
              axes(c.safety.stop_jerk).c_str());
  std::printf("  stop decel.       %s (at %s kg)\n", axes(stop).c_str(),
              iad::format_number(c.model.payload_max).c_str());
  std::printf("  loop lag          %s s\n", axes(lag).c_str());
  std::printf("  stop from v_sat   %s\n", axes(distance).c_str());
  // the coupled loop with the simulated subjects' least damped arm (linear, conservative), on
  // x and y: the arm of operators.human acts in the horizontal plane
  std::string coupled_note;
  if (config->simulation &&
      (c.type == iad::ControllerType::Pid || c.type == iad::ControllerType::ComputedTorque)) {
    const auto& h = config->simulation->operators.human;
    std::array<double, 2> onset{};
    for (int i = 0; i < 2; ++i) {
      onset[static_cast<std::size_t>(i)] = std::numeric_limits<double>::infinity();
      for (double m_a : {h.mass_min, h.mass_max}) {
        const auto l =
            iad::sim::coupled_loop(c, config->simulation->device, i, c.type, h.damping_min, m_a);
        if (l)
          onset[static_cast<std::size_t>(i)] =
              std::min(onset[static_cast<std::size_t>(i)], l->onset_stiffness);
      }
      if (onset[static_cast<std::size_t>(i)] <= h.stiffness_max && coupled_note.empty()) {
        coupled_note = "the linear model of the coupled loop is unstable on " +
                       std::string(iad::kIadAxisNames[static_cast<std::size_t>(i)]) +
                       " from an arm of " +
                       iad::format_number(std::round(onset[static_cast<std::size_t>(i)])) +
                       " N/m, inside the simulated subjects' stiffness (up to " +
                       iad::format_number(h.stiffness_max) +
                       " N/m); the model is conservative (docs/safety.md#the-coupled-loop-linear)";
      }
    }
    std::printf(
        "  coupled loop      %s with an arm of %s N·s/m, %s-%s kg: unstable from x %s, "
        "y %s N/m (linear, conservative: docs/safety.md#the-coupled-loop-linear)\n",
        iad::to_string(c.type), iad::format_number(h.damping_min).c_str(),
        iad::format_number(h.mass_min).c_str(), iad::format_number(h.mass_max).c_str(),
        iad::format_number(std::round(onset[0])).c_str(),
        iad::format_number(std::round(onset[1])).c_str());
  }
  // what holds, but only in part
  for (const auto& a : c.advisories())
    std::printf("%s: note: controller.%s: %s\n", file.c_str(), a.path.c_str(), a.message.c_str());
  if (!coupled_note.empty()) std::printf("%s: note: %s\n", file.c_str(), coupled_note.c_str());
  return iadctl::kExitOk;
}

const iadctl::Register reg{
    "check-config", "validate a config and print every error with file, line and key",
    [](CLI::App& sub) -> iadctl::Runner {
      auto file = std::make_shared<std::string>();
      auto reference = std::make_shared<bool>(false);
      sub.add_option("FILE", *file, "the YAML config");
      auto log_reference = std::make_shared<bool>(false);
      sub.add_flag("--reference", *reference,
                   "print the reference of every key (docs/config_reference.md)");
      sub.add_flag("--log-reference", *log_reference,
                   "print the reference of every log column (docs/log_format.md)");
      return [=] { return run(*file, *reference, *log_reference); };
    }};

}  // namespace
