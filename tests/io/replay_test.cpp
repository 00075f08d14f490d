#include "iad/io/replay.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "iad/io/config.hpp"

namespace {

// the shipped config's tare at enable: 0.5 s with nobody at the handle, then the push
constexpr std::size_t kTare = 250;

// x's reading at row k: a live sensor never repeats itself exactly (the monitor's stuck-sensor
// detector)
double reading(std::size_t k, double force_x) {
  return (k < kTare ? 0.0 : force_x) + 0.01 * std::sin(0.7 * static_cast<double>(k));
}

iad::io::LogTable make_log(std::size_t rows, double force_x) {
  auto names = iad::io::replay_required_columns();
  iad::io::LogTable t("mem.csv", names);
  std::vector<double> row(names.size(), 0.0);
  for (std::size_t k = 0; k < rows; ++k) {
    row[0] = 0.002 * static_cast<double>(k);
    row[static_cast<std::size_t>(t.index("x_force"))] = reading(k, force_x);
    t.add_row(row);
  }
  return t;
}

}  // namespace

TEST(Replay, MatchesTheControllerRunDirectly) {
  const auto config = iad::io::load_config(std::string(IAD_SOURCE_DIR) + "/configs/iad4.yaml");
  ASSERT_TRUE(config);
  const auto log = make_log(kTare + 500, 30.0);
  const auto out = iad::io::replay(log, config->controller);
  ASSERT_TRUE(out) << out.error().message;
  ASSERT_EQ(out->rows(), kTare + 500u);
  for (const char* c : {"x_velocity_desired", "x_acceleration_desired", "x_command", "status",
                        "theta_command", "x_force", "time"}) {
    EXPECT_TRUE(out->has(c)) << c;
  }
  auto ctl = iad::Controller<4>::create(config->controller);
  ASSERT_TRUE(ctl);
  for (std::size_t k = 0; k < kTare + 500; ++k) {
    iad::SensorFrame<4> f;
    f.time = 0.002 * static_cast<double>(k);
    f.force[0] = reading(k, 30.0);
    const auto c = ctl->step(f);
    ASSERT_EQ(out->column("x_velocity_desired")[k], c.velocity_desired[0]);
    ASSERT_EQ(out->column("x_command")[k], c.current[0]);
  }
  // a constant push accelerates the admittance forward
  EXPECT_GT(out->column("x_velocity_desired").back(), 0.1);
}

TEST(Replay, NanInTheLogGivesAFiniteCommandAndAnInvalidStatus) {
  const auto config = iad::io::load_config(std::string(IAD_SOURCE_DIR) + "/configs/iad4.yaml");
  ASSERT_TRUE(config);
  auto log = make_log(100, 10.0);
  log.column(log.index("y_position"))[50] = std::nan("");
  const auto out = iad::io::replay(log, config->controller);
  ASSERT_TRUE(out);
  // invalid input that latches a fault: the status says the device stops
  EXPECT_EQ(out->column("status")[50], static_cast<double>(iad::Status::Fault));
  for (const char* c : {"x_command", "y_command", "z_command", "theta_command"}) {
    for (double v : out->column(c))
      ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(Replay, MissingColumnIsAnError) {
  iad::io::LogTable t("m.csv", {"time", "x_force"});
  const double row[] = {0.0, 1.0};
  t.add_row(row);
  const auto config = iad::io::load_config(std::string(IAD_SOURCE_DIR) + "/configs/iad4.yaml");
  const auto out = iad::io::replay(t, config->controller);
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().message.find("x_position"), std::string::npos);
}
