#pragma once
/// Controller<N>: one control period of the admittance controller, as one explicit chain
/// (ARCHITECTURE.md "One control period, as data"; ALGORITHMS §10):
///
/// <pre>
///   input check → force conditioning → virtual limits (gate, damping, envelope)
///     → admittance (a_free, clamped to the acceleration interval, integrated, velocity bounds)
///     → velocity saturation σ → a_d = (v_d[k+1] - v_d[k]) / T → velocity controller
///     → command limits → CommandFrame
/// </pre>
/// Every period it reports, per axis, which stage limited and which saw invalid input.
/// Bad input never yields a non-finite command: a non-finite or out-of-range force counts as
/// zero force; an invalid position holds the last valid one, drops the axis's force and its
/// feedback (the command is the model part only while the admittance comes to rest); a frame
/// whose time is not finite or not newer than the last holds the previous command.
/// RT-safe: step() is noexcept and never allocates, locks, throws or does I/O.

#include <limits>
#include <memory>
#include <variant>

#include "iad/core/acceleration_limits.hpp"
#include "iad/core/admittance.hpp"
#include "iad/core/command_limits.hpp"
#include "iad/core/dynamics_model.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/force_conditioning.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/core/velocity_controllers.hpp"
#include "iad/core/velocity_saturation.hpp"
#include "iad/core/virtual_limits.hpp"

namespace iad {

/// Plausibility limits of the sensor frame: beyond them a value is rejected as absurd.
template <int N>
struct InputLimitsParams {
  Vec<N> force_max{Vec<N>::Constant(500.0)};    ///< |f| above this is invalid [N], > 0
  Vec<N> position_min{Vec<N>::Constant(-1e3)};  ///< positions below are invalid [m]
  Vec<N> position_max{Vec<N>::Constant(1e3)};   ///< positions above are invalid [m]
  Vec<N> velocity_max{Vec<N>::Constant(10.0)};  ///< |v| above this is invalid [m/s], > 0
  Vec<N> velocity_filter_hz{Vec<N>::Zero()};    ///< 1st-order low-pass on v̂ [Hz], 0: off

  void validate(Validator& v, double period) const;
};

template <int N>
struct ControllerParams {
  double period{0.002};  ///< T [s], > 0 (paper §6: 2 ms)
  ControllerType type{ControllerType::ComputedTorque};
  InputLimitsParams<N> input;
  ForceConditioningParams<N> force;
  AdmittanceParams<N> admittance;
  VelocitySaturationParams<N> saturation;
  AccelerationLimitsParams<N> acceleration;
  VirtualLimitsParams<N> virtual_limits;
  PidParams<N> pid;
  ComputedTorqueParams<N> computed_torque;
  DecoupledAxesParams<N> model;  ///< the controller's (identified) model
  DriveParams<N> drive;
  SafetyParams<N> safety;

  /// Every section, plus the checks that span sections.
  void validate(Validator& v) const;
};

template <int N>
class Controller {
 public:
  using Params = ControllerParams<N>;

  /// Builds the controller with the decoupled-axes model of params.model.
  static Expected<Controller> create(const Params& params);
  /// Builds the controller around another dynamics model (params.model is then ignored).
  static Expected<Controller> create(const Params& params, std::unique_ptr<DynamicsModel<N>> model);

  Controller(Controller&&) noexcept = default;
  Controller& operator=(Controller&&) noexcept = default;
  Controller(const Controller& other);
  Controller& operator=(const Controller&) = delete;

  /// Runs one control period. The first call (and the first after reset()) enables the
  /// controller at the frame's state: v_s = 0, filters at rest, x_ref = x.
  [[nodiscard]] CommandFrame<N> step(const SensorFrame<N>& frame) noexcept;

  /// The next step() re-enables the controller at its frame.
  void reset() noexcept { enabled_ = false; }

  /// The caller (the real-time loop) missed `missed` periods; the safety monitor counts them.
  void notify_overrun(int missed) noexcept { safety_.notify_overrun(missed); }
  /// Clears latched safety faults unless a cause persists; true when cleared.
  bool reset_faults() noexcept {
    if (!safety_.reset_faults()) return false;
    standstill_travel_.setZero();
    return true;
  }
  const SafetyReport& safety() const noexcept { return safety_.report(); }

  const Params& params() const noexcept { return params_; }
  const DynamicsModel<N>& model() const noexcept { return *model_; }
  /// v_s, the admittance state.
  const Vec<N>& admittance_velocity() const noexcept { return admittance_.velocity(); }
  bool enabled() const noexcept { return enabled_; }

 private:
  using VelocityController =
      std::variant<OpenLoopController<N>, PidController<N>, ComputedTorqueController<N>>;

  Controller(const Params& p, std::unique_ptr<DynamicsModel<N>> model, ForceConditioning<N> fc,
             Admittance<N> adm, VelocitySaturation<N> sat, AccelerationLimits<N> acc,
             VirtualLimits<N> vl, VelocityController ctl, CommandLimits<N> cmd,
             SafetyMonitor<N> safety);

  void enable(const SensorFrame<N>& frame) noexcept;
  CommandFrame<N> held(Cause cause) noexcept;
  /// The brakes and the stop of the mode on the command (SafetyParams::brake): advances the
  /// per-axis rest and brake timers by dt.
  void apply_brakes(CommandFrame<N>& out, SafetyMode mode, double dt) noexcept;

  Params params_;
  std::unique_ptr<DynamicsModel<N>> model_;
  ForceConditioning<N> force_;
  Admittance<N> admittance_;
  VelocitySaturation<N> saturation_;
  AccelerationLimits<N> acceleration_;
  VirtualLimits<N> limits_;
  VelocityController velocity_;
  CommandLimits<N> command_;
  SafetyMonitor<N> safety_;

  bool enabled_{false};
  double last_time_{0.0};
  Vec<N> position_{Vec<N>::Zero()};  // last valid position
  AxisMask position_was_valid_;      // valid at the previous period (for differencing)
  Vec<N> velocity_estimate_{Vec<N>::Zero()};
  Vec<N> velocity_filter_gain_{Vec<N>::Ones()};
  CommandFrame<N> last_;
  AxisMask following_error_;  // from the previous period, for the monitor
  AxisMask command_saturated_;
  AxisMask standstill_moved_;
  Vec<N> standstill_travel_{Vec<N>::Zero()};  // e, the travel since the standstill began [m]
  AxisMask runaway_;  // axes that moved by themselves in this latched mode: braked at once
  Vec<N> last_force_{Vec<N>::Constant(std::numeric_limits<double>::quiet_NaN())};
  Vec<N> rest_time_{Vec<N>::Zero()};   // in a latched mode with v_s = 0 [s]
  Vec<N> brake_time_{Vec<N>::Zero()};  // since the brake was commanded [s]
};

}  // namespace iad
