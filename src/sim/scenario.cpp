#include "iad/sim/scenario.hpp"

#include "iad/core/log_schema.hpp"
#include "iad/core/paper_params.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <string>

namespace iad::sim {

namespace {

constexpr ScenarioInfo kScenarios[] = {
    {"sine", "sine force on the axes of operators.sine (default 70 N, 0.4 Hz on x; Fig. 5)", 2.5},
    {"back-and-forth-x", "40 N sine force at 0.25 Hz on x alone (Figs 7/8)", 12.0},
    {"back-and-forth-y", "40 N sine force at 0.25 Hz on y alone (Figs 7/8)", 12.0},
    {"maze", "path-following human draws the maze of Fig. 11", 0.0},
    {"circles", "path-following human traces circles in mid air (paper 7.3, Fig. 12)", 0.0},
    {"rotating-force", "open-loop rotating force on x-y, 35 N, 3 s period (Fig. 12)", 12.0},
    {"pick-place",
     "carry to a point, hold (attach a payload there: --fault payload-add@4=KG), lift z, carry "
     "back, lower z (operators.pick_place)",
     0.0},
    {"replay", "replays a recorded operator force sequence", 0.0},
    {"identify-x", "multisine excitation tracked by a PD loop on x, others held (2.7)", 0.0},
    {"identify-y", "multisine excitation tracked by a PD loop on y, others held (2.7)", 0.0},
    {"identify-z", "multisine excitation tracked by a PD loop on z, others held (2.7)", 0.0},
    {"identify-theta", "multisine excitation tracked by a PD loop on theta, others held (2.7)",
     0.0},
};

int identify_axis(std::string_view name) {
  for (std::size_t i = 0; i < kIadAxisNames.size(); ++i) {
    if (name == "identify-" + std::string(kIadAxisNames[i])) return static_cast<int>(i);
  }
  return -1;
}

template <class T>
Expected<std::unique_ptr<Operator>> boxed(Expected<T> op) {
  if (!op) return unexpected(op.error());
  return std::unique_ptr<Operator>(std::make_unique<T>(std::move(*op)));
}

// a silent operator (identification: no human in the loop)
class NoForce final : public Operator {
 public:
  Vec<4> force(const PlantState&) noexcept override { return Vec<4>::Zero(); }
};

}  // namespace

void BackAndForthParams::validate(Validator& v) const {
  v.in_range("amplitude", amplitude, 0.0, 1000.0);
  v.check(frequency_hz > 0.0 && frequency_hz <= 50.0, "frequency_hz",
          "must be in (0, 50] (got " + format_number(frequency_hz) + ")");
}

void OperatorParams::validate(Validator& v) const {
  {
    Validator c = v.child("sine");
    sine.validate(c);
  }
  {
    Validator c = v.child("back_and_forth");
    back_and_forth.validate(c);
  }
  {
    Validator c = v.child("rotating");
    rotating.validate(c);
  }
  {
    Validator c = v.child("human");
    human.validate(c);
  }
  {
    Validator c = v.child("pick_place");
    pick_place.validate(c);
  }
}

void SimParams::validate(Validator& v) const {
  {
    Validator c = v.child("device");
    device.validate(c);
  }
  {
    Validator c = v.child("operators");
    operators.validate(c);
  }
  {
    Validator c = v.child("excitation");
    excitation.validate(c);
  }
}

const std::vector<double>* Recording::column(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return &columns[i];
  }
  return nullptr;
}

std::span<const ScenarioInfo> list_scenarios() noexcept {
  return kScenarios;
}

ControllerParams<4> matched_controller_params(const SimulatedDeviceParams& device,
                                              ControllerType type) {
  ControllerParams<4> p = paper_controller_params();
  p.period = device.period;
  p.type = type;
  for (int i = 0; i < 4; ++i) {
    const AxisPlantParams& a = device.plant.axes[static_cast<std::size_t>(i)];
    p.model.mass[i] = a.mass;
    p.model.viscous[i] = a.viscous;
    p.model.coulomb[i] = a.coulomb;
    p.model.gravity[i] = a.gravity;
    p.model.payload_inertia[i] = a.payload_inertia;
    p.drive.force_constant[i] = a.force_constant;
    p.drive.current_max[i] = a.current_max;
    p.drive.current_time_constant[i] = a.current_time_constant;
  }
  return p;
}

Expected<Recording> run_scenario(const SimParams& sim, const ControllerParams<4>& controller,
                                 const RunOptions& options) {
  const ScenarioInfo* info = nullptr;
  for (const ScenarioInfo& s : kScenarios) {
    if (s.name == options.scenario) info = &s;
  }
  if (info == nullptr) {
    std::string known;
    for (const ScenarioInfo& s : kScenarios)
      known += (known.empty() ? "" : ", ") + std::string(s.name);
    return unexpected(ErrorCode::InvalidArgument,
                      "unknown scenario '" + options.scenario + "' (known: " + known + ")");
  }

  // effective parameters
  SimParams s = sim;
  if (options.payload) s.device.plant.payload = *options.payload;
  {
    Validator v;
    s.validate(v);
    v.check(options.subject >= 0, "subject", "must be >= 0");
    if (options.pre_roll) {
      v.check(*options.pre_roll >= 0 && *options.pre_roll <= 1000000, "pre_roll",
              "must be in [0, 1e6] periods (got " + std::to_string(*options.pre_roll) + ")");
    }
    if (options.seconds) {
      v.check(*options.seconds > 0.0 && *options.seconds <= 1e6, "seconds",
              "must be in (0, 1e6] (got " + format_number(*options.seconds) + ")");
    }
    if (!v.ok()) return unexpected(v.to_error("simulation"));
  }
  ControllerParams<4> cp = controller;
  if (options.controller) cp.type = *options.controller;
  const double period = s.device.period;
  if (std::fabs(cp.period - period) > 1e-12 * period) {
    return unexpected(ErrorCode::InvalidArgument, "controller period " + format_number(cp.period) +
                                                      " s differs from the device period " +
                                                      format_number(period) + " s");
  }

  auto device = SimulatedDevice::create(s.device, options.seed, options.engine);
  if (!device) return unexpected(device.error());

  // the operator (or the excitation loop) and the default duration
  const std::string_view name = info->name;
  const int excited_axis = identify_axis(name);
  double seconds = info->default_seconds;
  Expected<std::unique_ptr<Operator>> op = std::unique_ptr<Operator>(std::make_unique<NoForce>());
  if (name == "sine") {
    op = boxed(SineForce::create(s.operators.sine));
  } else if (name == "back-and-forth-x" || name == "back-and-forth-y") {
    SineForceParams p;
    p.amplitude = Vec<4>::Zero();
    const int axis = name == "back-and-forth-x" ? 0 : 1;
    p.amplitude[axis] = s.operators.back_and_forth.amplitude;
    p.frequency_hz = Vec<4>::Constant(s.operators.back_and_forth.frequency_hz);
    op = boxed(SineForce::create(p));
  } else if (name == "maze" || name == "circles") {
    const HumanParams& h = s.operators.human;
    const SubjectParams subject = draw_subject(h, options.subject);
    auto motion =
        name == "maze"
            ? polyline_motion(maze_centreline(), subject.speed, h.min_segment_time, h.hold, period)
            : circle_motion(h.circle_radius, h.circle_period, h.circle_revolutions, h.circle_spin,
                            h.hold, period);
    if (!motion) return unexpected(motion.error());
    seconds = motion->duration();
    // the subjects practised with the device first: they expect the admittance it renders
    LearnedLoad load;
    load.mass = controller.admittance.mass.head<2>();
    load.damping = controller.admittance.damping.head<2>();
    op = boxed(PathFollowingHuman::create(subject, std::move(*motion), load, options.seed));
  } else if (name == "pick-place") {
    auto pp = PickPlace::create(s.operators.pick_place, controller.admittance.mass.head<3>(),
                                controller.admittance.damping.head<3>(), period);
    if (pp) seconds = pp->duration();
    op = boxed(std::move(pp));
  } else if (name == "rotating-force") {
    op = boxed(RotatingForce::create(s.operators.rotating));
  } else if (name == "replay") {
    if (options.replay_force.empty()) {
      return unexpected(ErrorCode::InvalidArgument,
                        "scenario 'replay' needs a force sequence (RunOptions::replay_force)");
    }
    seconds = static_cast<double>(options.replay_force.size()) * period;
    op = boxed(ReplayForce::create(options.replay_force, period));
  } else if (excited_axis >= 0) {
    seconds = s.excitation.duration;
  }
  if (!op) return unexpected(op.error());
  if (options.seconds) seconds = *options.seconds;

  // the loop that commands the drives: the admittance controller, or the excitation
  std::optional<Controller<4>> ctl;
  std::optional<ExcitationController> excitation;
  std::string driver;
  if (excited_axis >= 0) {
    Vec<4> imax, hold;
    for (int i = 0; i < 4; ++i) {
      const AxisPlantParams& a = s.device.plant.axes[static_cast<std::size_t>(i)];
      imax[i] = a.current_max;
      hold[i] = a.gravity * a.mass / a.force_constant;  // nominal, zero payload
    }
    auto e = ExcitationController::create(s.excitation, excited_axis, imax, hold, period);
    if (!e) return unexpected(e.error());
    excitation.emplace(std::move(*e));
    driver = "excitation";
  } else {
    auto c = Controller<4>::create(cp);
    if (!c) return unexpected(c.error());
    ctl.emplace(std::move(*c));
    driver = to_string(cp.type);
  }

  // the tare at rest first: the operator starts after the controller's tare window (t < 0)
  const std::size_t pre =
      !ctl ? 0 : static_cast<std::size_t>(options.pre_roll.value_or(cp.force.tare_samples));
  // the recording: the log schema's columns, allocated up front (or streamed to the sink)
  const auto n = pre + static_cast<std::size_t>(std::llround(seconds / period));
  const std::size_t first = options.record_pre_roll ? 0 : pre;  // the first row recorded
  Recording rec;
  rec.scenario = std::string(name);
  rec.controller = driver;
  rec.seed = options.seed;
  rec.subject = options.subject;
  rec.payload = s.device.plant.payload;
  rec.period = period;
  rec.pre_roll = pre - first;
  rec.names = log_schema::log_columns(
      {log_schema::Source::Sensor, log_schema::Source::Controller, log_schema::Source::Plant});
  if (rec.names.size() != kRecordingColumns) {
    return unexpected(ErrorCode::InvalidArgument,
                      "internal: the recording's row does not match the log schema");
  }
  const bool stream = static_cast<bool>(options.row_sink);
  if (!stream) rec.columns.assign(rec.names.size(), std::vector<double>(n - first, 0.0));
  std::array<double, kRecordingColumns> row{};
  auto injector = FaultInjector::create(options.faults, period);
  if (!injector) return unexpected(injector.error());

  SimulatedDevice& dev = *device;
  Operator& oper = **op;
  FaultInjector& faults = *injector;
  const std::size_t every = n / 100 + 1;
  CommandFrame<4> cmd;
  int missed = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // the operator's time: 0 at the end of the tare (k = pre)
    const double t = (static_cast<double>(k) - static_cast<double>(pre)) * period;
    const bool at_rest = k < pre;
    // the faults of this period: payload, operator, sensors, controller, drives
    faults.begin_period(t);
    if (const std::optional<double> m = faults.payload_change(dev.params().plant.payload)) {
      dev.set_payload(*m);
    }
    PlantState before = dev.state();
    before.time = t;  // the operator's clock starts after the tare
    dev.apply_operator_force(at_rest || faults.released() ? Vec<4>::Zero() : oper.force(before));
    SensorFrame<4> frame = dev.read();
    faults.apply_to_frame(frame);
    if (faults.skips_controller() && ctl) {
      ++missed;  // the controller does not run; the drives keep the last command
    } else {
      if (missed > 0 && ctl) ctl->notify_overrun(missed);
      missed = 0;
      cmd = ctl ? ctl->step(frame) : excitation->step(frame);
      faults.delivered(frame);
    }
    CommandFrame<4> to_drive = cmd;
    faults.apply_to_command(to_drive);
    dev.write(to_drive);
    const PlantState st = dev.state();
    if (ctl) rec.safety.observe(t, cmd.safety);

    // the row, in the schema's order (log_schema.hpp): time, per axis, the global columns
    std::size_t j = 0;
    row[j++] = t;  // the true time (a dropped-out frame repeats its own)
    for (int i = 0; i < 4; ++i) {
      const AxisState& a = st.axes[static_cast<std::size_t>(i)];
      row[j++] = frame.force[i];
      row[j++] = frame.position[i];
      row[j++] = cmd.velocity_measured[i];
      row[j++] = cmd.velocity_desired[i];
      row[j++] = cmd.acceleration_desired[i];
      row[j++] = cmd.position_reference[i];
      row[j++] = cmd.current[i];
      row[j++] = cmd.brake.test(i) ? 1.0 : 0.0;
      row[j++] = static_cast<double>(axis_stop(cmd.safety, i));
      row[j++] = a.drive_position;
      row[j++] = a.drive_velocity;
      row[j++] = a.structure_position;
      row[j++] = a.structure_velocity;
      row[j++] = a.current;
      row[j++] = st.operator_force[i];
      row[j++] = a.brake_engaged ? 1.0 : 0.0;
    }
    row[j++] = static_cast<double>(static_cast<int>(cmd.status));
    row[j++] = static_cast<double>(static_cast<int>(cmd.safety.mode));
    row[j++] = static_cast<double>(cmd.safety.active.bits);
    row[j++] = static_cast<double>(cmd.safety.latched.bits);
    row[j++] = cmd.payload_estimate;
    row[j++] = st.payload;
    row[j] = static_cast<double>(cmd.quick_stop.bits);
    if (k < first) {
      // the tare at rest, not recorded
    } else if (stream) {
      options.row_sink(row);
    } else {
      for (std::size_t c = 0; c < kRecordingColumns; ++c)
        rec.columns[c][k - first] = row[c];
    }
    dev.advance();
    if (options.progress && (k + 1) % every == 0) {
      options.progress(static_cast<double>(k + 1) / static_cast<double>(n));
    }
  }
  if (options.progress) options.progress(1.0);
  return rec;
}

}  // namespace iad::sim
