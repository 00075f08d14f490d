#include "iad/io/replay.hpp"

#include "iad/core/types.hpp"
#include "iad/io/config.hpp"

namespace iad::io {

std::vector<std::string> replay_required_columns() {
  std::vector<std::string> names{"time"};
  for (const auto a : kIadAxisNames) {
    names.push_back(axis_column(a, "force"));
    names.push_back(axis_column(a, "position"));
  }
  return names;
}

Expected<LogTable> replay(const LogTable& log, const ControllerParams<4>& params,
                          SafetyOutcome* safety) {
  if (auto r = log.require(replay_required_columns()); !r) return unexpected(r.error());
  auto controller = Controller<4>::create(params);
  if (!controller) return unexpected(controller.error());

  bool has_velocity = true;
  for (const auto a : kIadAxisNames)
    has_velocity = has_velocity && log.has(axis_column(a, "velocity"));

  std::vector<std::string> names = log.names();
  const std::size_t inputs = names.size();
  for (const auto a : kIadAxisNames) {
    names.push_back(axis_column(a, "velocity_desired"));
    names.push_back(axis_column(a, "acceleration_desired"));
    names.push_back(axis_column(a, "command"));
  }
  names.push_back("status");
  names.push_back("safety_mode");
  LogTable out(log.source(), names);

  const auto& time = log.column("time");
  std::array<const std::vector<double>*, 4> force{}, position{}, velocity{};
  for (int i = 0; i < 4; ++i) {
    force[i] = &log.column(axis_column(kIadAxisNames[i], "force"));
    position[i] = &log.column(axis_column(kIadAxisNames[i], "position"));
    if (has_velocity) velocity[i] = &log.column(axis_column(kIadAxisNames[i], "velocity"));
  }
  std::vector<double> row(names.size());
  for (std::size_t k = 0; k < log.rows(); ++k) {
    SensorFrame<4> f;
    f.time = time[k];
    f.has_velocity = has_velocity;
    for (int i = 0; i < 4; ++i) {
      f.force[i] = (*force[i])[k];
      f.position[i] = (*position[i])[k];
      if (has_velocity) f.velocity[i] = (*velocity[i])[k];
    }
    const CommandFrame<4> c = controller->step(f);
    if (safety != nullptr) safety->observe(f.time, c.safety);
    for (std::size_t j = 0; j < inputs; ++j)
      row[j] = log.column(static_cast<int>(j))[k];
    std::size_t j = inputs;
    for (int i = 0; i < 4; ++i) {
      row[j++] = c.velocity_desired[i];
      row[j++] = c.acceleration_desired[i];
      row[j++] = c.current[i];
    }
    row[j++] = static_cast<double>(static_cast<int>(c.status));
    row[j] = static_cast<double>(static_cast<int>(c.safety.mode));
    out.add_row(row);
  }
  return out;
}

}  // namespace iad::io
