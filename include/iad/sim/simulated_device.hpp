#pragma once
/// SimulatedDevice: the 4-axis IAD (x, y, z [m], θ [rad]) as an iad::Device<4>, with the
/// plant of plant.hpp per axis, the drives' command delay and the sensors
/// (docs/simulator.md#the-plant-per-axis, docs/simulator.md#sensors).
///
/// One control period k, as hardware sees it:
/// <pre>
///   apply_operator_force(f_H[k])        the force the operator applies over [t_k, t_{k+1})
///   frame = read()                      encoder  x̃ = q ⌊x_1 / q⌋               (quantised)
///                                       force    f̃ = r round((f_H + b + β(t) + n_k) / r)
///   command = controller.step(frame)
///   write(command)                      u[k] enters the drives' delay line, and with it
///                                       the command's quick-stop bits
///   advance()                           integrates [t_k, t_{k+1}) in S substeps of T/S with
///                                       i_ref = sat(u[k − D], ±I_max), f_H[k] held (ZOH);
///                                       a drive whose bit (of k − D) is set runs its own
///                                       quick stop instead (drive_quick_stop.hpp)
/// </pre>
/// read() reports the drives' actual currents (SensorFrame::current), as a CiA 402 drive's
/// torque actual value does.
/// n_k ~ N(0, σ²) white per period, β(t) = drift_rate t + random walk of drift_noise [N/√s],
/// b a constant bias plus the power-up offset b_0 ~ U(-force_offset_max, force_offset_max)
/// drawn once from the seed, r the resolution, q the encoder quantum. D = command_delay periods
/// ((S4): D = 1). Noise is drawn when the period starts, so read() may be called
/// any number of times. One seed gives one bit-identical run.
/// RT-safe: read(), write(), apply_operator_force(), advance() are noexcept, allocation-free.

#include <array>
#include <cstdint>

#include "iad/core/device.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"
#include "iad/sim/drive_quick_stop.hpp"
#include "iad/sim/plant.hpp"
#include "iad/sim/plant_engine.hpp"
#include "iad/sim/random.hpp"

namespace iad::sim {

/// Sensors of one axis. Defaults: x (docs/simulator.md#sensors).
struct AxisSensorParams {
  double encoder_resolution{1e-5};  ///< q [m or rad], in [0, 1e-2]; 0: ideal (10 µm)
  double force_noise{0.3};          ///< σ_n [N or N·m], in [0, 100] (0.3-0.5 N)
  double force_resolution{0.05};    ///< r [N or N·m], in [0, 10]; 0: continuous
  double force_bias{0.0};           ///< b [N or N·m], in [-1000, 1000]
  double force_offset_max{0.0};     ///< b_0 ~ U(-max, max) at power-up (seeded) [N], in [0, 1000]
  double force_drift_rate{0.0};     ///< deterministic drift [N/s], in [-10, 10]
  double force_drift_noise{0.0};    ///< random-walk drift [N/√s], in [0, 10]

  void validate(Validator& v) const;
};

/// Defaults per axis: x, y, z as docs/simulator.md#sensors; θ: 1e-5 rad, 0.03 N·m noise, 0.005 N·m
/// resolution.
AxisSensorParams default_axis_sensor(int axis) noexcept;

/// The mechanics of the four axes.
struct PlantParams {
  static constexpr double kPayloadMax = 113.0;  ///< the largest payload m_p [kg] (paper §6)

  std::array<AxisPlantParams, 4> axes{default_axis_plant(0), default_axis_plant(1),
                                      default_axis_plant(2), default_axis_plant(3)};
  double payload{0.0};   ///< m_p [kg], in [0, kPayloadMax], on every axis
  int command_delay{1};  ///< D [periods], in [0, 8] ((S4): 1)

  void validate(Validator& v) const;  // keys x, y, z, theta, payload, command_delay
};

struct SensorParams {
  std::array<AxisSensorParams, 4> axes{default_axis_sensor(0), default_axis_sensor(1),
                                       default_axis_sensor(2), default_axis_sensor(3)};

  void validate(Validator& v) const;  // keys x, y, z, theta
};

struct SimulatedDeviceParams {
  double period{0.002};  ///< T [s], in (0, 1] (paper §6: 2 ms)
  int substeps{20};      ///< S per period, in [1, 10000] (20: docs/simulator.md#integration)
  PlantParams plant;
  SensorParams sensors;

  void validate(Validator& v) const;  // also the plant's stability at h = T / S
};

/// The true state of the device, for tests and logs (never seen by the controller).
struct PlantState {
  double time{0.0};                          ///< t_k [s]
  double payload{0.0};                       ///< m_p [kg]
  std::array<AxisState, 4> axes{};           ///< x, y, z, θ
  Vec<4> operator_force{Vec<4>::Zero()};     ///< f_H applied over the current period [N, N·m]
  Vec<4> current_reference{Vec<4>::Zero()};  ///< i_ref of the last advance() [A], saturated
  AxisMask quick_stop;                       ///< the drives in their quick stop (last advance())
};

class SimulatedDevice final : public Device<4> {
 public:
  using Params = SimulatedDeviceParams;
  static constexpr int kMaxCommandDelay = 8;

  /// Validates and builds the device at rest (every axis in static equilibrium), on the
  /// project's plant, or on the engine `engine` builds (plant_engine.hpp) when it is given.
  static Expected<SimulatedDevice> create(const Params& params, std::uint64_t seed,
                                          const EngineFactory& engine = {});

  SensorFrame<4> read() noexcept override;
  /// u[k] (non-finite entries count as 0 A) and the brake commands (no delay line: the brake
  /// has its own engage time).
  void write(const CommandFrame<4>& command) noexcept override;
  double period() const noexcept override { return params_.period; }

  /// The operator force over the coming period [N, N·m per axis]; non-finite counts as 0.
  void apply_operator_force(const Vec<4>& force) noexcept;
  /// Moves the physics on by one period and draws the sensors' noise for the next one.
  void advance() noexcept;
  /// apply_operator_force(force) then advance().
  void advance(const Vec<4>& force) noexcept {
    apply_operator_force(force);
    advance();
  }

  /// Changes the payload on every axis (kept when m_p < 0 or not finite).
  void set_payload(double payload) noexcept;
  PlantState state() const noexcept;
  double time() const noexcept { return time_; }
  std::uint64_t periods() const noexcept { return periods_; }

  /// The project's plant of axis i (its parameters; its state only without an engine).
  AxisPlant& axis(int i) noexcept { return axes_[static_cast<std::size_t>(i)]; }
  const AxisPlant& axis(int i) const noexcept { return axes_[static_cast<std::size_t>(i)]; }
  /// The engine, or nullptr on the project's plant.
  const PlantEngine* engine() const noexcept { return engine_.get(); }
  /// The quick stop of axis i's drive.
  const DriveQuickStop& drive_quick_stop(int i) const noexcept {
    return quick_stop_[static_cast<std::size_t>(i)];
  }
  const Params& params() const noexcept { return params_; }

 private:
  SimulatedDevice(const Params& p, std::array<AxisPlant, 4> axes,
                  std::array<DriveQuickStop, 4> quick_stop, std::uint64_t seed,
                  std::unique_ptr<PlantEngine> engine);
  /// The encoder's reading of a drive-side position: q ⌊x_1 / q⌋.
  double encoder(int i, double x1) const noexcept;
  AxisState axis_state(int i) const noexcept {
    return engine_ ? engine_->state(i) : axes_[static_cast<std::size_t>(i)].state();
  }
  void draw_sensor_noise() noexcept;

  Params params_;
  std::array<AxisPlant, 4> axes_;
  std::array<DriveQuickStop, 4> quick_stop_;
  std::unique_ptr<PlantEngine> engine_;
  Rng rng_;                        // white force noise
  Rng drift_rng_;                  // random-walk drift
  Vec<4> offset_{Vec<4>::Zero()};  // b_0, the power-up offset
  double time_{0.0};
  std::uint64_t periods_{0};
  Vec<4> operator_force_{Vec<4>::Zero()};
  Vec<4> written_{Vec<4>::Zero()};
  Vec<4> reference_{Vec<4>::Zero()};
  std::array<Vec<4>, kMaxCommandDelay + 1> delay_line_{};  // [0]: newest
  std::array<AxisMask, kMaxCommandDelay + 1> quick_stop_line_{};
  AxisMask quick_stop_written_;
  AxisMask quick_stop_active_;
  Vec<4> noise_{Vec<4>::Zero()};
  Vec<4> drift_{Vec<4>::Zero()};
};

}  // namespace iad::sim
