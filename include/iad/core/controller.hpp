#pragma once
/// Controller<N>: one control period of the admittance controller, as one explicit chain
/// (ARCHITECTURE.md "One control period, as data"; ALGORITHMS §10; docs/safety.md):
///
/// <pre>
///   input check (time, positions, velocity estimate)         → Measurement
///   safety detectors on the measured state (SLS, SLP, SDI, ...) → monitor → stop per axis
///   the paper's chain: force conditioning → virtual limits → admittance under the
///     acceleration interval → velocity saturation σ                → target v*[k+1]
///   jerk limiter (normal operation, and every stop ramp from the measured state) → v_d, a_d
///   velocity controller → command limits → power: STO, SOS, current ramps, brakes (SBC)
/// </pre>
/// Every period it reports, per axis, which stage limited and which saw invalid input. A frame
/// that cannot be trusted (not finite, frozen, backward, far ahead) measures nothing: the
/// command ramps to the safe state (zero current; the model's gravity and the brake on a
/// weight-carrying axis) within safety.invalid_frame_ramp_time, and never repeats. Nothing is
/// enabled before every axis has a valid position. RT-safe: step() is noexcept and never
/// allocates, locks, throws or does I/O.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "iad/core/acceleration_limits.hpp"
#include "iad/core/admittance.hpp"
#include "iad/core/brake_control.hpp"
#include "iad/core/command_limits.hpp"
#include "iad/core/dynamics_model.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/force_conditioning.hpp"
#include "iad/core/frames.hpp"
#include "iad/core/input_check.hpp"
#include "iad/core/jerk_limiter.hpp"
#include "iad/core/payload_estimator.hpp"
#include "iad/core/safe_limits.hpp"
#include "iad/core/safe_stop.hpp"
#include "iad/core/safety_detectors.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/core/variable_admittance.hpp"
#include "iad/core/velocity_controllers.hpp"
#include "iad/core/velocity_saturation.hpp"
#include "iad/core/virtual_limits.hpp"

namespace iad {

template <int N>
struct ControllerParams {
  double period{0.002};  ///< T [s], > 0 (paper §6: 2 ms)
  ControllerType type{ControllerType::ComputedTorque};
  InputLimitsParams<N> input;
  ForceConditioningParams<N> force;
  AdmittanceParams<N> admittance;
  VariableAdmittanceParams<N> variable_admittance;  ///< damping from the intent (issue 16)
  VelocitySaturationParams<N> saturation;
  AccelerationLimitsParams<N> acceleration;
  JerkLimiterParams<N> jerk;  ///< the config's acceleration.jerk_limit
  VirtualLimitsParams<N> virtual_limits;
  PidParams<N> pid;
  ComputedTorqueParams<N> computed_torque;
  DecoupledAxesParams<N> model;  ///< the controller's (identified) model
  DriveParams<N> drive;
  SafetyParams<N> safety;
  PayloadEstimationParams payload_estimation;  ///< the payload online (issue 16)

  /// Every section, plus the checks that span sections.
  void validate(Validator& v) const;
  /// What holds but deserves a word (a limit met only for lighter payloads): key and text.
  std::vector<Violation> advisories() const;

  /// The deceleration axis i's drive can give at the full payload (model.payload_max):
  /// (K_f I_max + f_c - |g| (M + m_p)) / (M + p m_p) [m/s²]; <= 0 when it cannot hold.
  double drive_deceleration(int i) const noexcept;
  /// The same for speeding up, against friction: (K_f I_max - f_c - |g| (M + m_p)) / ...
  double drive_acceleration(int i) const noexcept;
  /// The deceleration every stop and SLP plan with: min(a⁻, drive_deceleration).
  double stop_deceleration(int i) const noexcept;
  /// How far the device lags a velocity ramp, as a time: the mass the velocity controller's
  /// model leaves to its feedback over the feedback's damping, at the full payload,
  /// τ = M_fb / (K_f K + f_v) with M_fb = M + m_p (PID) or (1 - β_m) M + m_p (computed torque);
  /// open loop: 0, the model feeds the whole ramp forward [s].
  double loop_lag(int i) const noexcept;
  /// The distance axis i travels once a stop at speed v >= 0 and acceleration a (along v) is
  /// detected: the jerk J = safety.stop_jerk first takes a > 0 to zero (t_1 = a/J, the speed
  /// grows to v_1 = v + a t_1/2, the way is v t_1 + a t_1²/2 - J t_1³/6), then the reaction
  /// (three periods and loop_lag) at v_1 and the S-curve from v_1 at ramp_deceleration(push)
  /// [m].
  double stopping_distance(int i, double v, double a = 0.0, double push = 0.0) const noexcept;
  /// The deceleration of a stop ramp under a measured push along the motion, push >= 0 [N]:
  /// stop_deceleration less push / (M + p m_p), never below a quarter of it (the feedback then
  /// gives what the drive can) [m/s²].
  double ramp_deceleration(int i, double push) const noexcept;
};

template <int N>
class Controller {
 public:
  using Params = ControllerParams<N>;

  /// Builds the controller with the decoupled-axes model of params.model.
  static Expected<Controller> create(const Params& params);
  /// Builds the controller around another dynamics model (params.model still gives the
  /// payload range and friction that the stop planning uses).
  static Expected<Controller> create(const Params& params, std::unique_ptr<DynamicsModel<N>> model);

  Controller(Controller&&) noexcept = default;
  Controller& operator=(Controller&&) noexcept = default;
  Controller(const Controller& other);
  Controller& operator=(const Controller&) = delete;

  /// Runs one control period. The first fresh frame with every position valid (and the first
  /// after reset()) enables the controller at the measured state: v_s = 0, filters at rest,
  /// x_ref = x; a braked axis is released once its drive holds the model's gravity.
  [[nodiscard]] CommandFrame<N> step(const SensorFrame<N>& frame) noexcept;

  /// The next measured frame re-enables the controller (latched faults and brakes stay).
  void reset() noexcept { enabled_ = false; }

  /// The caller (the real-time loop) missed `missed` periods; the safety monitor counts them.
  void notify_overrun(int missed) noexcept { s_.monitor.notify_overrun(missed); }
  /// Clears latched safety faults unless a cause persists; true when cleared. Stopped axes
  /// then resume from the measured state (a braked one once its drive holds again).
  bool reset_faults() noexcept;
  /// Takes the live settings of `tuned`, a controller built by create() from this one's params
  /// with another `type`, `admittance` or `virtual_limits.enabled` (what `iadctl serve`
  /// changes while it runs), and keeps this one's state: v_s, x_ref, the faults, the stops. The
  /// stages that change are swapped (`tuned` gets the old ones, to be destroyed off the loop);
  /// a new velocity controller starts from `position`, as do the virtual limits turned on.
  /// RT-safe: swaps, no allocation.
  void adopt_tuning(Controller& tuned, const Vec<N>& position) noexcept;
  /// The safety part of the last command frame.
  const SafetyReport& safety() const noexcept { return last_.safety; }

  const Params& params() const noexcept { return params_; }
  const DynamicsModel<N>& model() const noexcept { return *model_; }
  /// v_s, the admittance state.
  const Vec<N>& admittance_velocity() const noexcept { return s_.admittance.velocity(); }
  /// The variable admittance's damping c[k] of the last period (c_0 when it is off) [N·s/m].
  const Vec<N>& variable_damping() const noexcept { return s_.variable.damping(); }
  bool enabled() const noexcept { return enabled_; }

 private:
  using VelocityController =
      std::variant<OpenLoopController<N>, PidController<N>, ComputedTorqueController<N>>;

  /// The stages, in chain order, built by create().
  struct Stages {
    InputCheck<N> input;
    SafetyDetectors<N> detectors;
    SafeSpeed<N> speed;
    SafePosition<N> position;
    SafetyMonitor<N> monitor;
    SafeStop<N> stop;
    ForceConditioning<N> force;
    VirtualLimits<N> limits;
    VariableAdmittance<N> variable;
    Admittance<N> admittance;
    AccelerationLimits<N> acceleration;
    VelocitySaturation<N> saturation;
    JerkLimiter<N> jerk;
    VelocityController velocity;
    CommandLimits<N> command;
    BrakeControl<N> brakes;
    PayloadEstimator payload;
  };

  /// v_d[k], a_d[k] and what shaped them.
  struct Motion {
    Vec<N> velocity;      // v_d[k]
    Vec<N> acceleration;  // a_d[k]
    Vec<N> correction;    // v_c: the virtual limits' or SOS's position hold [m/s]
    Vec<N> force;         // the conditioned handle force [N]
    Vec<N> force_cancel;  // (62) [N]
  };

  /// What the safety functions decided this period.
  struct Safety {
    SafetyDecision<N> decision;
    typename SafeStop<N>::Output stop;
    typename SafePosition<N>::Output limits;  // SLP, SDI
  };

  Controller(const Params& p, std::unique_ptr<DynamicsModel<N>> model, Stages stages);

  void enable(const Measurement<N>& m) noexcept;
  /// A measurement that starts anew (an axis re-acquired, a re-based clock).
  void resync(const Measurement<N>& m) noexcept;
  /// The detectors on the measured state, the faults, the stop of each axis.
  Safety safety(const Measurement<N>& m, double dt) noexcept;
  /// The velocity controller and the command limits: the current, into out.
  void command(const Measurement<N>& m, const Motion& mo, CommandFrame<N>& out) noexcept;
  /// A period that measured nothing: the command ramps to the safe state.
  CommandFrame<N> unmeasured(const Measurement<N>& m, double dt) noexcept;
  /// The paper's chain and the jerk limiter: v_d and a_d for this period.
  Motion motion(const Measurement<N>& m, const SafetyDecision<N>& d,
                const typename SafeStop<N>::Output& stop,
                const typename SafePosition<N>::Output& sdi, CommandFrame<N>& out) noexcept;
  /// STO, the current ramps of unpowered axes, SBC and the report: the frame to send.
  void power(const Measurement<N>& m, const typename SafeStop<N>::Output& stop, double dt,
             CommandFrame<N>& out) noexcept;
  /// The payload estimate on the gravity axis from this period's measurement and the current
  /// of the last; the model carries it from now on.
  void estimate_payload(const Measurement<N>& m, const Vec<N>& force, double dt) noexcept;
  /// The current each axis falls back to without measurement: the model's gravity or 0.
  Vec<N> safe_current(const Vec<N>& position) const noexcept;
  SafetyReport report(const SafetyDecision<N>& d, const std::array<AxisStop, N>& state,
                      bool hands_off) const noexcept;

  Params params_;
  std::unique_ptr<DynamicsModel<N>> model_;
  Stages s_;
  Vec<N> current_step_;       // I_max T / invalid_frame_ramp_time: to the safe state [A]
  Vec<N> resume_step_;        // back from it: at least (M + m_p) J_stop T / K_f [A]
  Vec<N> envelope_reach_;     // from a bound, where the jerk envelope can bind [m]
  AxisMask gravity_axes_;     // the model carries a weight on the axis
  AxisMask power_ramp_;       // axes whose current ramps to the computed one (from unpowered)
  AxisMask brakes_holding_;   // BrakeControl, last period
  AxisMask brakes_released_;  // BrakeControl, last period
  AxisMask last_sos_violation_;
  int payload_axis_{-1};            // the axis that carries the weight (z), -1: none
  double payload_velocity_{0.0};    // its v̂ last period [m/s]
  double payload_sigma_peak_{0.0};  // the estimate's largest σ since it settled [kg]
  double payload_residual_{0.0};    // the force balance's residual, averaged over 50 ms [N]
  double payload_moving_{0.0};      // how long z has moved beyond the friction's transition [s]
  double model_payload_{0.0};       // the payload the model carries [kg]
  bool enabled_{false};
  std::uint32_t sequence_{0};
  CommandFrame<N> last_;
};

}  // namespace iad
