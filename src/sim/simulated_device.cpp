#include "iad/sim/simulated_device.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

namespace iad::sim {

void AxisSensorParams::validate(Validator& v) const {
  v.in_range("encoder_resolution", encoder_resolution, 0.0, 1e-2);
  v.in_range("force_noise", force_noise, 0.0, 100.0);
  v.in_range("force_resolution", force_resolution, 0.0, 10.0);
  v.in_range("force_bias", force_bias, -1000.0, 1000.0);
  v.in_range("force_offset_max", force_offset_max, 0.0, 1000.0);
  v.in_range("force_drift_rate", force_drift_rate, -10.0, 10.0);
  v.in_range("force_drift_noise", force_drift_noise, 0.0, 10.0);
}

AxisSensorParams default_axis_sensor(int axis) noexcept {
  AxisSensorParams p;
  if (axis == 3) {
    p.force_noise = 0.03;
    p.force_resolution = 0.005;
  }
  return p;
}

void PlantParams::validate(Validator& v) const {
  for (int i = 0; i < 4; ++i) {
    Validator c = v.child(kIadAxisNames[static_cast<std::size_t>(i)]);
    axes[static_cast<std::size_t>(i)].validate(c);
  }
  v.in_range("payload", payload, 0.0, kPayloadMax);
  v.check(command_delay >= 0 && command_delay <= SimulatedDevice::kMaxCommandDelay, "command_delay",
          "must be in [0, " + std::to_string(SimulatedDevice::kMaxCommandDelay) + "] (got " +
              std::to_string(command_delay) + ")");
}

void SensorParams::validate(Validator& v) const {
  for (int i = 0; i < 4; ++i) {
    Validator c = v.child(kIadAxisNames[static_cast<std::size_t>(i)]);
    axes[static_cast<std::size_t>(i)].validate(c);
  }
}

void SimulatedDeviceParams::validate(Validator& v) const {
  v.check(period > 0.0 && period <= 1.0, "period",
          "must be in (0, 1] s (got " + format_number(period) + ")");
  v.check(substeps >= 1 && substeps <= 10000, "substeps",
          "must be in [1, 10000] (got " + std::to_string(substeps) + ")");
  {
    Validator c = v.child("plant");
    plant.validate(c);
  }
  {
    Validator c = v.child("sensors");
    sensors.validate(c);
  }
  if (!v.ok()) return;
  // stability of the explicit coupling and of the viscous term at h = T / S
  const double h = period / substeps;
  for (int i = 0; i < 4; ++i) {
    const AxisPlantParams& a = plant.axes[static_cast<std::size_t>(i)];
    const std::string axis = "plant." + std::string(kIadAxisNames[static_cast<std::size_t>(i)]);
    const double wh = 2.0 * std::numbers::pi * a.mode_frequency_hz * h;
    v.check(wh < 0.5, axis + ".mode_frequency_hz",
            "2π f_fl T / substeps must be < 0.5 (got " + format_number(wh) +
                "): raise substeps or lower the frequency");
    const double vh = a.viscous * h / (a.drive_fraction * a.mass);
    v.check(vh < 0.5, axis + ".viscous",
            "f_v h / m_1 must be < 0.5 (got " + format_number(vh) + "): raise substeps");
  }
}

SimulatedDevice::SimulatedDevice(const Params& p, std::array<AxisPlant, 4> axes,
                                 std::array<DriveQuickStop, 4> quick_stop, std::uint64_t seed,
                                 std::unique_ptr<PlantEngine> engine)
    : params_(p),
      axes_(axes),
      quick_stop_(quick_stop),
      engine_(std::move(engine)),
      rng_(Rng::derive(seed, 1)),
      drift_rng_(Rng::derive(seed, 3)) {
  // the drives start holding the static current, so a gravity axis does not drop
  for (int i = 0; i < 4; ++i) {
    written_[i] =
        engine_ ? engine_->hold_current(i) : axes_[static_cast<std::size_t>(i)].hold_current();
  }
  for (Vec<4>& u : delay_line_)
    u = written_;
  reference_ = written_;
  // the power-up offset: its own stream, so that the other streams are as without it
  Rng offset_rng(Rng::derive(seed, 4));
  for (int i = 0; i < 4; ++i) {
    drift_[i] = 0.0;
    const double m = p.sensors.axes[static_cast<std::size_t>(i)].force_offset_max;
    offset_[i] = m > 0.0 ? offset_rng.uniform(-m, m) : 0.0;
  }
  draw_sensor_noise();
}

Expected<SimulatedDevice> SimulatedDevice::create(const Params& params, std::uint64_t seed,
                                                  const EngineFactory& engine) {
  Validator v;
  params.validate(v);
  if (!v.ok()) return unexpected(v.to_error("simulated device"));
  const double h = params.period / params.substeps;
  std::array<Expected<AxisPlant>, 4> built{
      AxisPlant::create(params.plant.axes[0], params.plant.payload, h),
      AxisPlant::create(params.plant.axes[1], params.plant.payload, h),
      AxisPlant::create(params.plant.axes[2], params.plant.payload, h),
      AxisPlant::create(params.plant.axes[3], params.plant.payload, h)};
  for (std::size_t i = 0; i < 4; ++i) {
    if (!built[i]) {
      return unexpected(ErrorCode::InvalidArgument, "simulated device: plant." +
                                                        std::string(kIadAxisNames[i]) + ": " +
                                                        built[i].error().message);
    }
  }
  // each drive's own quick stop, tuned to the axis at zero payload
  std::array<std::optional<DriveQuickStop>, 4> drives;
  for (std::size_t i = 0; i < 4; ++i) {
    const AxisPlantParams& a = params.plant.axes[i];
    DriveQuickStopParams q;
    q.deceleration = a.quick_stop_deceleration;
    q.mass = a.mass;
    q.force_constant = a.force_constant;
    q.current_max = a.current_max;
    q.period = params.period;
    auto d = DriveQuickStop::create(q);
    if (!d) {
      return unexpected(
          ErrorCode::InvalidArgument,
          "simulated device: plant." + std::string(kIadAxisNames[i]) + ": " + d.error().message);
    }
    drives[i].emplace(*d);
  }
  std::unique_ptr<PlantEngine> e;
  if (engine) {
    auto made = engine(params);
    if (!made) return unexpected(made.error());
    e = std::move(*made);
  }
  return SimulatedDevice(params, {*built[0], *built[1], *built[2], *built[3]},
                         {*drives[0], *drives[1], *drives[2], *drives[3]}, seed, std::move(e));
}

double SimulatedDevice::encoder(int i, double x1) const noexcept {
  // incremental encoder on the drive side: counts = floor(x_1 / q)
  const double q = params_.sensors.axes[static_cast<std::size_t>(i)].encoder_resolution;
  return q > 0.0 ? q * std::floor(x1 / q) : x1;
}

SensorFrame<4> SimulatedDevice::read() noexcept {
  SensorFrame<4> f;
  f.time = time_;
  f.has_velocity = false;
  f.has_current = true;  // the drives' actual current, as a CiA 402 drive's torque actual
  for (int i = 0; i < 4; ++i) {
    const auto a = static_cast<std::size_t>(i);
    const AxisSensorParams& s = params_.sensors.axes[a];
    const AxisState st = axis_state(i);
    f.position[i] = encoder(i, st.drive_position);
    f.current[i] = st.current;
    // force sensor: true force + bias + power-up offset + drift + white noise, then resolution
    const double raw = operator_force_[i] + s.force_bias + offset_[i] + drift_[i] + noise_[i];
    const double r = s.force_resolution;
    f.force[i] = r > 0.0 ? r * std::round(raw / r) : raw;
  }
  return f;
}

void SimulatedDevice::write(const CommandFrame<4>& command) noexcept {
  quick_stop_written_ = command.quick_stop;
  for (int i = 0; i < 4; ++i) {
    const double u = command.current[i];
    written_[i] = std::isfinite(u) ? u : 0.0;
    if (engine_) {
      engine_->command_brake(i, command.brake.test(i));
    } else {
      axes_[static_cast<std::size_t>(i)].command_brake(command.brake.test(i));
    }
  }
}

void SimulatedDevice::apply_operator_force(const Vec<4>& force) noexcept {
  for (int i = 0; i < 4; ++i)
    operator_force_[i] = std::isfinite(force[i]) ? force[i] : 0.0;
}

void SimulatedDevice::advance() noexcept {
  // drives' delay line: the reference of this period is u[k - D]
  const int delay = params_.plant.command_delay;
  for (int j = delay; j > 0; --j) {
    delay_line_[static_cast<std::size_t>(j)] = delay_line_[static_cast<std::size_t>(j - 1)];
    quick_stop_line_[static_cast<std::size_t>(j)] =
        quick_stop_line_[static_cast<std::size_t>(j - 1)];
  }
  delay_line_[0] = written_;
  quick_stop_line_[0] = quick_stop_written_;
  const Vec<4>& u = delay_line_[static_cast<std::size_t>(delay)];
  const AxisMask quick = quick_stop_line_[static_cast<std::size_t>(delay)];

  // physics: the axes are decoupled; their substeps run interleaved. A drive in its quick stop
  // gives its own current, from its own encoder (drive_quick_stop.hpp)
  std::array<double, 4> reference{}, force{};
  quick_stop_active_ = AxisMask{};
  for (int i = 0; i < 4; ++i) {
    const auto a = static_cast<std::size_t>(i);
    const double imax = axes_[a].params().current_max;
    const AxisState st = axis_state(i);
    DriveQuickStop::Input qi;
    qi.engage = quick.test(i);
    qi.position = encoder(i, st.drive_position);
    qi.velocity = st.drive_velocity;
    qi.current = st.current;
    const auto qs = quick_stop_[a].step(qi);
    if (qs.active) quick_stop_active_.set(i);
    reference_[i] = clamp(qs.active ? qs.current : u[i], -imax, imax);
    reference[a] = reference_[i];
    force[a] = operator_force_[i];
  }
  if (engine_) {
    engine_->advance(reference, force, params_.substeps);
  } else {
    AxisPlant::advance_axes(axes_, reference, force, params_.substeps);
  }

  // clock from the period count, so that it does not drift by rounding
  ++periods_;
  time_ = static_cast<double>(periods_) * params_.period;
  draw_sensor_noise();
}

void SimulatedDevice::draw_sensor_noise() noexcept {
  // white noise from one stream, the drift's random walk from another, so that turning the
  // drift on does not change the noise sequence
  const double sqrt_t = std::sqrt(params_.period);
  for (int i = 0; i < 4; ++i) {
    const AxisSensorParams& s = params_.sensors.axes[static_cast<std::size_t>(i)];
    noise_[i] = s.force_noise > 0.0 ? s.force_noise * rng_.normal() : 0.0;
    if (periods_ > 0) {
      drift_[i] += s.force_drift_rate * params_.period;
      if (s.force_drift_noise > 0.0)
        drift_[i] += s.force_drift_noise * sqrt_t * drift_rng_.normal();
    }
  }
}

void SimulatedDevice::set_payload(double payload) noexcept {
  if (!(payload >= 0.0) || !std::isfinite(payload)) return;
  params_.plant.payload = payload;
  for (AxisPlant& a : axes_)
    a.set_payload(payload);
  if (engine_) engine_->set_payload(payload);
}

PlantState SimulatedDevice::state() const noexcept {
  PlantState s;
  s.time = time_;
  s.payload = params_.plant.payload;
  for (int i = 0; i < 4; ++i)
    s.axes[static_cast<std::size_t>(i)] = axis_state(i);
  s.operator_force = operator_force_;
  s.current_reference = reference_;
  s.quick_stop = quick_stop_active_;
  return s;
}

}  // namespace iad::sim
