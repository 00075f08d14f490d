/// iadctl demo --config FILE: the shaping chain's response to a sine force, as a table
/// (the setting of paper Fig. 5, docs/reproduce.md#fig-5-velocity-saturation), with the jerk of
/// each saturation shape.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "iad/experiments/shaping.hpp"
#include "iad/io/config.hpp"

namespace {

struct Options {
  std::string config{iadctl::kDefaultConfig};
  double amplitude{70.0};
  double frequency{0.4};
  double seconds{2.5};
};

int run(const Options& o) {
  const auto config = iad::io::load_config(o.config);
  if (!config) return iadctl::bad_config(config.error());
  if (!iadctl::flag_in_range("demo", "--amplitude", o.amplitude, 0.0, 1e4, "N", false) ||
      !iadctl::flag_in_range("demo", "--frequency", o.frequency, 0.0, 100.0, "Hz") ||
      !iadctl::flag_in_range("demo", "--seconds", o.seconds, 0.0, 600.0, "s")) {
    return iadctl::kExitBadInput;
  }
  if (o.seconds / config->controller.period > 1e6) {
    std::fprintf(stderr, "iadctl demo: --seconds %g: at most 1e6 periods of %g s\n", o.seconds,
                 config->controller.period);
    return iadctl::kExitBadInput;
  }
  // Fig. 5: admittance and velocity saturation only; the jerk cap, the virtual limits and the
  // safety functions are off, since the unshaped chain shows on purpose what they prevent
  iad::ControllerParams<4> p = config->controller;
  p.acceleration.mode = iad::AccelerationLimitMode::Off;
  p.jerk.jerk_limit.setZero();
  p.virtual_limits.enabled = false;
  p.safety.enabled = false;
  p.saturation.anti_windup = false;
  p.force.deadband.setZero();
  p.force.lowpass_hz.setZero();
  const iad::experiments::ShapingInput in{0, o.amplitude, o.frequency, o.seconds};

  // every shape, named as in the config (controller.saturation.shape)
  const auto shapes = iad::enum_names(iad::SaturationShape{});
  std::vector<iad::experiments::ShapingSeries> runs;
  for (const auto& s : shapes) {
    p.saturation.shape = s.value;
    auto r = iad::experiments::run_shaping(p, in);
    if (!r) return iadctl::fail("demo", r.error());
    runs.push_back(std::move(*r));
  }

  std::printf(
      "iadctl demo: f = %g sin(2π %g t) N on x through admittance m = %g kg, c = %g N·s/m\n",
      o.amplitude, o.frequency, p.admittance.mass[0], p.admittance.damping[0]);
  std::printf("and velocity saturation v_sat = %g m/s, δ = %g m/s (paper Fig. 5; config %s)\n\n",
              p.saturation.limit[0], p.saturation.delta[0], o.config.c_str());
  std::printf("%6s %8s |", "t [s]", "f [N]");
  for (const auto& s : shapes)
    std::printf(" %9s", ("v " + std::string(s.name)).c_str());
  std::printf(" | %9s %9s\n", ("a " + std::string(shapes[1].name)).c_str(),
              ("a " + std::string(shapes[2].name)).c_str());
  // a row every 0.1 s, or every period when the period is longer
  const std::size_t every =
      std::max<std::size_t>(1, static_cast<std::size_t>(0.1 / p.period + 0.5));
  for (std::size_t k = 0; k < runs[0].time.size(); k += every) {
    std::printf("%6.2f %8.2f | %9.4f %9.4f %9.4f %9.4f | %9.4f %9.4f\n", runs[0].time[k],
                runs[0].force[k], runs[0].velocity_desired[k], runs[1].velocity_desired[k],
                runs[2].velocity_desired[k], runs[3].velocity_desired[k],
                runs[1].acceleration_desired[k], runs[2].acceleration_desired[k]);
  }
  std::printf("\n%-8s %12s %12s %12s\n", "shape", "max|v| m/s", "max|a| m/s²", "max|j| m/s³");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::printf("%-8s %12.4f %12.4f %12.1f\n", shapes[i].name, runs[i].velocity_max,
                runs[i].acceleration_max, runs[i].jerk_max);
  }
  std::printf(
      "\npaper Fig. 5: jerk about 270 m/s³ with the hard clamp (the paper's basic saturation), "
      "about 40 with cubic\n");
  return iadctl::kExitOk;
}

const iadctl::Register reg{
    "demo", "the shaping chain's response to a sine force, as a table (paper Fig. 5)",
    [](CLI::App& sub) -> iadctl::Runner {
      auto o = std::make_shared<Options>();
      sub.add_option("--config", o->config,
                     "the YAML config (left out: configs/iad4.yaml here, else beside the binary or "
                     "in a share/iadctl above it, README.md)")
          ->capture_default_str();
      sub.add_option("--amplitude", o->amplitude, "force amplitude F [N]")->capture_default_str();
      sub.add_option("--frequency", o->frequency, "force frequency [Hz]")->capture_default_str();
      sub.add_option("--seconds", o->seconds, "duration [s]")->capture_default_str();
      return [=] { return run(*o); };
    }};

}  // namespace
