#include "iad/io/replay.hpp"

#include <unordered_map>

#include "iad/core/log_schema.hpp"
#include "iad/core/types.hpp"
#include "iad/io/log_format.hpp"

namespace iad::io {

namespace {

/// The recomputed columns, in the order computed() fills them.
std::vector<std::string> recomputed_names() {
  return log_schema::log_columns({log_schema::Source::Controller});
}

/// The controller's columns of one frame, in recomputed_names()' order.
void fill(const CommandFrame<4>& c, std::vector<double>& v) {
  std::size_t j = 0;
  for (int i = 0; i < 4; ++i) {
    v[j++] = c.velocity_measured[i];
    v[j++] = c.velocity_desired[i];
    v[j++] = c.acceleration_desired[i];
    v[j++] = c.position_reference[i];
    v[j++] = c.current[i];
    v[j++] = c.brake.test(i) ? 1.0 : 0.0;
    v[j++] = static_cast<double>(axis_stop(c.safety, i));
  }
  v[j++] = static_cast<double>(static_cast<int>(c.status));
  v[j++] = static_cast<double>(static_cast<int>(c.safety.mode));
  v[j++] = static_cast<double>(c.safety.active.bits);
  v[j++] = static_cast<double>(c.safety.latched.bits);
  v[j++] = c.payload_estimate;
  v[j] = static_cast<double>(c.quick_stop.bits);
}

}  // namespace

std::vector<std::string> replay_required_columns() {
  std::vector<std::string> names{"time"};
  for (const auto a : kIadAxisNames) {
    names.push_back(axis_column(a, "force"));
    names.push_back(axis_column(a, "position"));
  }
  return names;
}

Expected<Replayer> Replayer::create(std::span<const std::string> input_names,
                                    const ControllerParams<4>& params) {
  std::unordered_map<std::string, int> in;
  for (std::size_t c = 0; c < input_names.size(); ++c)
    in.emplace(input_names[c], static_cast<int>(c));
  for (const auto& n : replay_required_columns()) {
    if (in.count(n) == 0) {
      return unexpected(ErrorCode::ParseError, "missing column '" + n + "' (the header has " +
                                                   std::to_string(input_names.size()) +
                                                   " columns)");
    }
  }
  auto controller = Controller<4>::create(params);
  if (!controller) return unexpected(controller.error());
  Replayer r(std::move(*controller));

  const std::vector<std::string> computed = recomputed_names();
  if (computed.size() != 4 * 7 + 6) {
    return unexpected(ErrorCode::InvalidArgument,
                      "internal: the replay's columns do not match the log schema");
  }
  std::unordered_map<std::string, int> comp;
  for (std::size_t c = 0; c < computed.size(); ++c)
    comp.emplace(computed[c], static_cast<int>(c));
  std::vector<std::string> all(input_names.begin(), input_names.end());
  all.insert(all.end(), computed.begin(), computed.end());
  r.names_ = canonical_order(all);
  for (const auto& n : r.names_) {
    const auto c = comp.find(n);
    r.from_command_.push_back(c == comp.end() ? -1 : c->second);
    const auto i = in.find(n);
    r.from_input_.push_back(c == comp.end() && i != in.end() ? i->second : -1);
  }
  r.computed_.assign(computed.size(), 0.0);
  r.time_ = in.at("time");
  r.has_velocity_ = true;
  for (int i = 0; i < 4; ++i) {
    const auto a = kIadAxisNames[static_cast<std::size_t>(i)];
    r.force_[i] = in.at(axis_column(a, "force"));
    r.position_[i] = in.at(axis_column(a, "position"));
    const auto v = in.find(axis_column(a, "velocity"));
    r.velocity_[i] = v == in.end() ? -1 : v->second;
    r.has_velocity_ = r.has_velocity_ && v != in.end();
  }
  return r;
}

void Replayer::step(std::span<const double> in, std::span<double> out, SafetyOutcome* safety) {
  SensorFrame<4> f;
  f.time = in[static_cast<std::size_t>(time_)];
  f.has_velocity = has_velocity_;
  for (int i = 0; i < 4; ++i) {
    f.force[i] = in[static_cast<std::size_t>(force_[i])];
    f.position[i] = in[static_cast<std::size_t>(position_[i])];
    if (has_velocity_) f.velocity[i] = in[static_cast<std::size_t>(velocity_[i])];
  }
  const CommandFrame<4> c = controller_.step(f);
  if (safety != nullptr) safety->observe(f.time, c.safety);
  fill(c, computed_);
  for (std::size_t j = 0; j < names_.size(); ++j) {
    out[j] = from_command_[j] >= 0 ? computed_[static_cast<std::size_t>(from_command_[j])]
                                   : in[static_cast<std::size_t>(from_input_[j])];
  }
}

Expected<LogTable> replay(const LogTable& log, const ControllerParams<4>& params,
                          SafetyOutcome* safety) {
  auto r = Replayer::create(log.names(), params);
  if (!r) return unexpected(r.error().code, log.source() + ": " + r.error().message);
  LogTable out(log.source(), r->names());
  std::vector<double> in(log.names().size());
  std::vector<double> row(r->names().size());
  for (std::size_t k = 0; k < log.rows(); ++k) {
    for (std::size_t j = 0; j < in.size(); ++j)
      in[j] = log.column(static_cast<int>(j))[k];
    r->step(in, row, safety);
    out.add_row(row);
  }
  return out;
}

}  // namespace iad::io
