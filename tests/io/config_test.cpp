#include "iad/io/config.hpp"

#include "fixtures.hpp"
#include "iad/core/paper_params.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numbers>
#include <regex>
#include <sstream>

namespace {

using iad::test::read_file;

const std::string kConfig = std::string(IAD_SOURCE_DIR) + "/configs/iad4.yaml";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

bool has_diagnostic(const std::vector<iad::io::ConfigDiagnostic>& d, const std::string& path,
                    const std::string& message_part, int line = -1) {
  for (const auto& x : d) {
    if (x.path == path && x.message.find(message_part) != std::string::npos &&
        (line < 0 || x.line == line)) {
      return true;
    }
  }
  return false;
}

}  // namespace

TEST(Config, ShippedConfigLoadsWithThePapersValues) {
  const auto c = iad::io::load_config(kConfig);
  ASSERT_TRUE(c) << c.error().message;
  const auto& p = c->controller;
  EXPECT_EQ(p.period, 0.002);
  EXPECT_EQ(p.type, iad::ControllerType::ComputedTorque);
  EXPECT_EQ(p.admittance.mass[0], 36.0);
  EXPECT_EQ(p.admittance.damping[1], 60.0);
  EXPECT_EQ(p.saturation.shape, iad::SaturationShape::Cubic);
  EXPECT_EQ(p.saturation.limit[0], 0.7);
  EXPECT_EQ(p.saturation.delta[0], 0.23);
  EXPECT_EQ(p.pid.kp[0], 50.0);
  EXPECT_EQ(p.pid.kp[1], 60.0);
  EXPECT_EQ(p.computed_torque.feedback_gain[0], 40.0);
  EXPECT_EQ(p.computed_torque.beta_inertia[0], 0.9);
  EXPECT_EQ(p.model.mass[0], 507.0);
  EXPECT_EQ(p.model.mass[1], 356.0);
  EXPECT_EQ(p.model.viscous[0], 369.0);
  EXPECT_EQ(p.model.coulomb[1], 71.0);
}

// the paper's controller is in one place: paper_controller_params() is the controller section of
// the shipped config, key by key (its YAML, every key written, is the same text)
TEST(Config, TheShippedControllerIsPaperControllerParams) {
  const auto shipped = iad::io::load_config(kConfig);
  ASSERT_TRUE(shipped) << shipped.error().message;
  iad::io::Config a;
  a.controller = shipped->controller;
  iad::io::Config b;
  b.controller = iad::paper_controller_params();
  EXPECT_EQ(iad::io::to_yaml(a), iad::io::to_yaml(b));
  EXPECT_GT(iad::io::to_yaml(a).size(), 2000u);  // the whole section, not an empty document
}

// the simulated device's defaults in code are the shipped config's simulation.device (the plant
// of the paper's measured row on x and y, its sensors), key by key
TEST(Config, TheShippedSimulatedDeviceIsTheCodeDefaults) {
  const auto shipped = iad::io::load_config(kConfig);
  ASSERT_TRUE(shipped) << shipped.error().message;
  ASSERT_TRUE(shipped->simulation);
  iad::io::Config a;
  a.simulation.emplace();
  a.simulation->device = shipped->simulation->device;
  iad::io::Config b;
  b.simulation.emplace();
  EXPECT_EQ(iad::io::to_yaml(a), iad::io::to_yaml(b));
  EXPECT_EQ(a.simulation->device.plant.axes[0].mass, 507.0) << "the whole section, not defaults";
}

TEST(Config, EveryValueOfTheShippedConfigHasASourceComment) {
  std::istringstream in(read_file(kConfig));
  std::string line;
  int n = 0;
  const std::regex value(R"(^\s+[a-z_]+:\s*[^\s#].*$)");  // "key: value", not a section
  while (std::getline(in, line)) {
    ++n;
    if (std::regex_match(line, value) && line.find('#') == std::string::npos) {
      // keys of the same block may share the comment of the line above only for pairs
      // written as a group; the shipped file comments every value
      ADD_FAILURE() << "configs/iad4.yaml:" << n << ": no source comment: " << line;
    }
  }
}

TEST(Config, ScalarBroadcastsAndListGivesPerAxis) {
  auto text = replace(read_file(kConfig), "mass: [36, 36, 36, 3.6]", "mass: 40");
  auto c = iad::io::parse_config(text, "t.yaml");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->controller.admittance.mass, iad::Vec<4>::Constant(40.0));
}

TEST(Config, PerAxisBooleansTakeOneValueOrAListOfFour) {
  const std::string shipped = "brake: [false, false, true, false]";
  auto c = iad::io::parse_config(replace(read_file(kConfig), shipped, "brake: true"), "t.yaml");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->controller.safety.brake, (std::array<bool, 4>{true, true, true, true}));
  c = iad::io::parse_config(read_file(kConfig), "t.yaml");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->controller.safety.brake, (std::array<bool, 4>{false, false, true, false}));
  auto d = iad::io::check_config_text(
      replace(read_file(kConfig), shipped, "brake: [false, true, false]"), "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.safety.brake", "list of 4 (x, y, z, theta) (got 3"));
  d = iad::io::check_config_text(
      replace(read_file(kConfig), shipped, "brake: [false, false, yes please, false]"), "b.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.safety.brake[2]", "expected true or false"));
  EXPECT_EQ(d.size(), 1u);
}

TEST(Config, UnknownMissingMistypedAndOutOfRangeKeysAreAllReportedWithLines) {
  std::string text = read_file(kConfig);
  text = replace(text, "    gamma: 25 ", "    gama: 25 ");
  text = replace(text, "shape: cubic", "shape: cubical");
  text = replace(text, "kp: [50, 60, 15, 30]", "kp: [50, 60, 15]");
  text = replace(text, "mass: [36, 36, 36, 3.6]", "mass: [36, 0, 36, 3.6]");
  text = replace(text, "ki: 0 ", "ki: zero ");
  text = replace(text, "enabled: true ", "enabled: maybe ");  // the first: virtual_limits
  const auto d = iad::io::check_config_text(text, "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.acceleration.gamma", "missing key"));
  EXPECT_TRUE(
      has_diagnostic(d, "controller.acceleration.gama", "unknown key (did you mean 'gamma'?)"));
  EXPECT_TRUE(has_diagnostic(d, "controller.saturation.shape", "expected one of none, clamp"));
  EXPECT_TRUE(has_diagnostic(d, "controller.pid.kp", "list of 4"));
  EXPECT_TRUE(has_diagnostic(d, "controller.admittance.mass[1]", "must be > 0"));
  EXPECT_TRUE(has_diagnostic(d, "controller.pid.ki", "expected a number"));
  EXPECT_TRUE(has_diagnostic(d, "controller.virtual_limits.enabled", "expected true or false"));
  EXPECT_EQ(d.size(), 7u);
  for (const auto& x : d) {
    EXPECT_EQ(x.file, "bad.yaml");
    EXPECT_GT(x.line, 0) << x.to_string();
  }
  // the out-of-range element is located on its own line
  std::istringstream in(text);
  std::string line;
  int n = 0, mass_line = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find("mass: [36, 0, 36, 3.6]") != std::string::npos) mass_line = n;
  }
  EXPECT_TRUE(has_diagnostic(d, "controller.admittance.mass[1]", "must be > 0", mass_line));
}

TEST(Config, NonFiniteAndDuplicateKeysAreErrors) {
  std::string text = read_file(kConfig);
  text = replace(text, "period: 0.002", "period: .nan");
  text = replace(text, "    ki: 0 ", "    ki: 0\n    ki: 1 ");
  const auto d = iad::io::check_config_text(text, "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.period", "must be finite"));
  EXPECT_TRUE(has_diagnostic(d, "controller.pid.ki", "duplicate key"));
}

TEST(Config, CrossSectionChecksAreReported) {
  std::string text = read_file(kConfig);
  text = replace(text, "mode: smooth", "mode: off");
  const auto d = iad::io::check_config_text(text, "bad.yaml");
  ASSERT_FALSE(d.empty());
  bool found = false;
  for (const auto& x : d)
    found = found || x.path.find("controller.virtual_limits") == 0;
  EXPECT_TRUE(found) << (d.empty() ? "" : d[0].to_string());
}

TEST(Config, SyntaxErrorAndNonMapAreErrors) {
  auto d = iad::io::check_config_text("controller: [1, 2\n", "s.yaml");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].message.find("YAML syntax"), std::string::npos);
  EXPECT_GT(d[0].line, 0);
  d = iad::io::check_config_text("- 1\n- 2\n", "s.yaml");
  ASSERT_EQ(d.size(), 1u);
  d = iad::io::check_config_text("controller: 3\n", "s.yaml");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].message.find("expected a map"), std::string::npos);
  d = iad::io::check_config_text("controller: {}\nextra: 1\n", "s.yaml");
  EXPECT_TRUE(has_diagnostic(d, "extra", "unknown key"));
  EXPECT_TRUE(has_diagnostic(d, "controller.period", "missing key"));
}

TEST(Config, MissingFileIsAnError) {
  const auto c = iad::io::load_config("/nonexistent/iad.yaml");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("/nonexistent/iad.yaml"), std::string::npos);
}

TEST(Config, EffectiveConfigRoundTripsExactly) {
  const auto c = iad::io::load_config(kConfig);
  ASSERT_TRUE(c);
  const std::string yaml = iad::io::to_yaml(*c);
  const auto back = iad::io::parse_config(yaml, "effective.yaml");
  ASSERT_TRUE(back) << back.error().message << "\n" << yaml;
  const auto body = [](const std::string& y) { return y.substr(y.find('\n')); };
  EXPECT_EQ(body(iad::io::to_yaml(*back)), body(yaml));
  EXPECT_NE(yaml.find("limit: [0.7, 0.7, 0.35, 1]"), std::string::npos) << yaml;
  EXPECT_EQ(back->controller.model.mass, c->controller.model.mass);
  EXPECT_EQ(back->controller.acceleration.gamma, c->controller.acceleration.gamma);
}

TEST(Config, ReferenceDocIsUpToDate) {
  const std::string doc = read_file(std::string(IAD_SOURCE_DIR) + "/docs/config_reference.md");
  EXPECT_EQ(doc, iad::io::config_reference_markdown())
      << "regenerate: iadctl check-config --reference > docs/config_reference.md";
}

TEST(Config, ShippedConfigHasVirtualLimitsOnAndSaysWhereALimitHoldsOnlyForLightPayloads) {
  const auto c = iad::io::load_config(kConfig);
  ASSERT_TRUE(c) << c.error().message;
  const auto& p = c->controller;
  EXPECT_TRUE(p.virtual_limits.enabled);
  // x: a- = 3 m/s² holds at zero payload, (1500 + 92) / 507 = 3.14, not at 113 kg:
  // (1500 + 92) / 620 = 2.568; the stops plan with the feasible value
  EXPECT_NEAR(p.drive_deceleration(0), 1592.0 / 620.0, 1e-12);
  EXPECT_NEAR(p.stop_deceleration(0), 1592.0 / 620.0, 1e-12);
  EXPECT_EQ(p.stop_deceleration(1), 3.0);  // y: (1500 + 71) / 469 = 3.35 >= 3
  bool x_noted = false;
  for (const auto& a : p.advisories())
    x_noted = x_noted || a.path == "acceleration.decel[0]";
  EXPECT_TRUE(x_noted);
}

TEST(Config, LimitsTheDrivesCannotMeetAreErrors) {
  std::string text = read_file(kConfig);
  text = replace(text, "decel: [3.0, 3.0, 3.0, 4.5]", "decel: [3.5, 3.0, 3.0, 4.5]");
  auto d = iad::io::check_config_text(text, "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.acceleration.decel[0]", "even at zero payload"));
  // STO on z would drop its load once z has no brake
  text = replace(read_file(kConfig), "brake: [false, false, true, false]",
                 "brake: [false, false, false, false]");
  text = replace(text, "estop: ss1", "estop: [ss1, ss1, sto, ss1]");
  d = iad::io::check_config_text(text, "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.safety.functions.estop[2]", "drop the load"));
  // the encoders' range holds the virtual bounds with their tolerance
  text = replace(read_file(kConfig), "position_max: [3.35, 2.2, 0.57, 1.1]",
                 "position_max: [3.31, 2.2, 0.57, 1.1]");
  d = iad::io::check_config_text(text, "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.input.position_max[0]", ">= virtual_limits.upper"));
  // SLS leaves room for the saturation
  text = replace(read_file(kConfig), "speed_limit: [0.77, 0.77, 0.385, 1.1]",
                 "speed_limit: [0.7, 0.77, 0.385, 1.1]");
  d = iad::io::check_config_text(text, "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.safety.speed_limit[0]", "must exceed"));
}

TEST(Config, TheOldReactionKeysNameTheirReplacement) {
  std::string text = read_file(kConfig);
  text = replace(text, "    functions:",
                 "    on_stale_frame: stop\n    on_missed_periods: hold\n    functions:");
  const auto d = iad::io::check_config_text(text, "old.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.safety.on_stale_frame",
                             "replaced by controller.safety.functions.stale_frame"));
  EXPECT_TRUE(has_diagnostic(d, "controller.safety.on_missed_periods",
                             "replaced by controller.safety.functions.time_jump"));
}

TEST(Config, StopFunctionsAreReadPerAxis) {
  const auto c = iad::io::load_config(kConfig);
  ASSERT_TRUE(c);
  const auto& fn = c->controller.safety.function(iad::Fault::EncoderJump);
  EXPECT_EQ(fn[0], iad::StopFunction::SS2);
  EXPECT_EQ(fn[2], iad::StopFunction::SS1);
  EXPECT_EQ(c->controller.safety.function(iad::Fault::StopRamp)[3], iad::StopFunction::Warn);
  std::string text = replace(read_file(kConfig), "encoder_jump: [ss2, ss2, ss1, ss2]",
                             "encoder_jump: [ss2, hold, ss1, ss2]");
  const auto d = iad::io::check_config_text(text, "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "controller.safety.functions.encoder_jump[1]",
                             "expected one of warn, ss2, ss1, sto"));
}

TEST(Config, SimulationSectionLoadsThePlant) {
  const auto c = iad::io::load_config(kConfig);
  ASSERT_TRUE(c);
  ASSERT_TRUE(c->simulation.has_value());
  const auto& d = c->simulation->device;
  EXPECT_EQ(d.substeps, 20);
  EXPECT_EQ(d.plant.axes[0].mass, 507.0);
  EXPECT_EQ(d.plant.axes[1].coulomb, 51.0);  // the paper's measured row
  EXPECT_EQ(d.plant.axes[2].force_constant, 200.0);
  EXPECT_EQ(d.plant.axes[2].gravity, 9.81);
  EXPECT_EQ(d.sensors.axes[0].encoder_resolution, 1e-5);
  EXPECT_EQ(c->simulation->excitation.phase_seed, 2012u);
  // the controller's drives are the plant's
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c->controller.drive.force_constant[i],
              d.plant.axes[static_cast<std::size_t>(i)].force_constant);
  }
}

TEST(Config, SimulationErrorsNameTheirKeyAndLine) {
  std::string text = read_file(kConfig);
  text = replace(text, "        mass: 328 ", "        mass: -328 ");
  text = replace(text, "    substeps: 20 ", "    substeps: 0 ");
  text = replace(text, "      stiffness_max: 800 ", "      stiffnes_max: 800 ");
  text = replace(text, "      mass_max: 2.0 ", "      mass_max: 0.5 ");
  text = replace(text, "      correction_max: 0.5 ", "      correction_max: 1.5 ");
  const auto d = iad::io::check_config_text(text, "sim.yaml");
  EXPECT_TRUE(has_diagnostic(d, "simulation.device.plant.y.mass", ""));
  EXPECT_TRUE(has_diagnostic(d, "simulation.device.substeps", "must be in [1, 10000]"));
  EXPECT_TRUE(has_diagnostic(d, "simulation.operators.human.stiffnes_max", "unknown key"));
  EXPECT_TRUE(has_diagnostic(d, "simulation.operators.human.stiffness_max", "missing key"));
  EXPECT_TRUE(has_diagnostic(d, "simulation.operators.human.mass_min", "must be <="));
  EXPECT_TRUE(has_diagnostic(d, "simulation.operators.human.correction_max", "must be in [0, 1]"));
  for (const auto& x : d)
    EXPECT_GT(x.line, 0) << x.to_string();
}

TEST(Config, SimulationPeriodMustEqualTheControllers) {
  std::string text = read_file(kConfig);
  text = replace(text, "    period: 0.002               # the controller period",
                 "    period: 0.001               # the controller period");
  const auto d = iad::io::check_config_text(text, "sim.yaml");
  EXPECT_TRUE(has_diagnostic(d, "simulation.device.period", "must equal controller.period"));
}

TEST(Config, SimulationSectionIsOptional) {
  std::string text = read_file(kConfig);
  text = text.substr(0, text.find("\nsimulation:"));
  const auto c = iad::io::parse_config(text, "real.yaml");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_FALSE(c->simulation.has_value());
}

// with_value: one key set as a sweep sets it, validated as a file; a typo or a section is an error
TEST(Config, WithValueSetsOneKeyAndValidatesIt) {
  const auto c = iad::io::load_config(kConfig);
  ASSERT_TRUE(c);
  auto d = iad::io::with_value(*c, "controller.admittance.mass", "[30, 30, 30, 3]");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->controller.admittance.mass[0], 30.0);
  EXPECT_EQ(d->controller.admittance.mass[3], 3.0);
  EXPECT_EQ(d->controller.admittance.damping, c->controller.admittance.damping);
  EXPECT_EQ(c->controller.admittance.mass[0], 36.0);  // the original is unchanged
  d = iad::io::with_value(*c, "simulation.device.plant.y.mass", "300");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->simulation->device.plant.axes[1].mass, 300.0);
  EXPECT_EQ(d->simulation->device.plant.axes[0].mass, c->simulation->device.plant.axes[0].mass);
  d = iad::io::with_value(*c, "controller.type", "pid");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->controller.type, iad::ControllerType::Pid);
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"controller.admittance.mas", "30"},
                                                        {"controller.admittance", "30"},
                                                        {"controller.admittance.mass", "-1"},
                                                        {"controller.admittance.mass", "[1, 2"}}) {
    const auto bad = iad::io::with_value(*c, key, value);
    ASSERT_FALSE(bad) << key << "=" << value;
    EXPECT_EQ(bad.error().code, iad::ErrorCode::InvalidArgument);
  }
}

// `simulation:` with nothing after it (a file cut there) is an error, not a config without one
TEST(Config, AnEmptySectionIsAnError) {
  std::string text = read_file(kConfig);
  const auto at = text.find("\nsimulation:");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "\nsimulation:\n";
  const auto d = iad::io::check_config_text(text, "cut.yaml");
  EXPECT_TRUE(has_diagnostic(d, "simulation", "is empty")) << d.size();
}

// the hardware section: the links' addresses and the sensor's and encoders' numbers, checked
// at load with their lines, written back as read
TEST(Config, HardwareSectionLoadsChecksAndRoundTrips) {
  const std::string text = read_file(kConfig);
  const auto c = iad::io::parse_config(text, "iad4.yaml");
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_TRUE(c->hardware.has_value());
  EXPECT_EQ(c->hardware->sensor, "netft://127.0.0.1:49152");
  EXPECT_EQ(c->hardware->nodes, (std::array<int, 4>{1, 2, 3, 4}));
  EXPECT_EQ(c->hardware->counts_per_unit, iad::Vec<4>::Constant(1e5));
  const auto back = iad::io::parse_config(iad::io::to_yaml(*c), "effective.yaml");
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_TRUE(back->hardware.has_value());
  EXPECT_EQ(back->hardware->drives, c->hardware->drives);
  EXPECT_EQ(back->hardware->sensor_axes, c->hardware->sensor_axes);

  const auto line_of = [&](const std::string& what) {
    return 1 + static_cast<int>(std::count(
                   text.begin(), text.begin() + static_cast<long>(text.find(what)), '\n'));
  };
  std::string bad = replace(text, "\"netft://127.0.0.1:49152\"", "\"netft://127.0.0.1\"");
  bad = replace(bad, "nodes: [1, 2, 3, 4]", "nodes: [1, 2, 2, 400]");
  bad = replace(bad, "sensor_axes: [fx, fy, fz, tz]", "sensor_axes: [fx, fy, fz, yaw]");
  bad = replace(bad, "\"cia402+udp://127.0.0.1:5000\"", "\"canopen://can0\"");
  const auto d = iad::io::check_config_text(bad, "bad.yaml");
  EXPECT_TRUE(has_diagnostic(d, "hardware.sensor", "no host or no port", line_of("  sensor: ")))
      << d.size();
  EXPECT_TRUE(has_diagnostic(d, "hardware.drives", "unknown scheme 'canopen'"));
  EXPECT_TRUE(has_diagnostic(d, "hardware.sensor_axes[3]", "expected one of fx, fy, fz"));
  EXPECT_TRUE(has_diagnostic(d, "hardware.nodes[2]", "must differ"));
  EXPECT_TRUE(has_diagnostic(d, "hardware.nodes[3]", "[1, 127]"));
}

TEST(Config, HardwareSensorAxesMapTheWrenchWithSignAndMountingAngle) {
  iad::io::HardwareConfig h;
  Eigen::Matrix<double, 6, 1> w;
  w << 10, 20, 30, 1, 2, 3;  // Fx Fy Fz Tx Ty Tz
  EXPECT_EQ(h.axis_map() * w, iad::Vec<4>(10, 20, 30, 3));
  // mounted turned 90° about z: the sensor's x lies along the device's y
  h.sensor_angle = std::numbers::pi / 2;
  const iad::Vec<4> f = h.axis_map() * w;
  EXPECT_NEAR(f[0], -20, 1e-12);
  EXPECT_NEAR(f[1], 10, 1e-12);
  EXPECT_NEAR(f[3], 3, 1e-12);
  h.sensor_angle = 0;
  h.sensor_axes = {iad::io::WrenchComponent::Fy, iad::io::WrenchComponent::Fx,
                   iad::io::WrenchComponent::Fz, iad::io::WrenchComponent::Tz};
  h.sensor_signs = iad::Vec<4>(1, -1, 1, -1);
  EXPECT_EQ(h.axis_map() * w, iad::Vec<4>(20, -10, 30, -3));
}

TEST(Config, LinkAddressesParseOrSayWhatTheyExpect) {
  const auto a = iad::io::parse_link_address("cia402+udp://gw.local:5000", {"cia402+udp"});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->host, "gw.local");
  EXPECT_EQ(a->port, 5000);
  const auto s = iad::io::parse_link_address("cia402+socketcan://can0", {"cia402+socketcan"});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->host, "can0");
  EXPECT_EQ(s->port, 0);
  for (const char* bad : {"netft://h:0", "netft://h:65536", "netft://:1", "netft://h:12x",
                          "netft:/h:1", "udp://h:1", ""}) {
    const auto r = iad::io::parse_link_address(bad, {"netft"});
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find("expected netft://HOST:PORT"), std::string::npos)
        << r.error().message;
  }
}
