#pragma once
/// ControllerParams<N>: every parameter of the controller (the config's `controller:` section,
/// docs/config_reference.md), its validation across sections, the figures the safety functions
/// plan with (the drive's deceleration, the loop's lag, the stopping distance: docs/safety.md),
/// and the parameters of the stages that several sections configure.

#include <string>
#include <vector>

#include "iad/core/acceleration_limits.hpp"
#include "iad/core/admittance.hpp"
#include "iad/core/command_limits.hpp"
#include "iad/core/dynamics_model.hpp"
#include "iad/core/force_conditioning.hpp"
#include "iad/core/input_check.hpp"
#include "iad/core/jerk_limiter.hpp"
#include "iad/core/load_feedback.hpp"
#include "iad/core/payload_estimator.hpp"
#include "iad/core/payload_supervisor.hpp"
#include "iad/core/power_stage.hpp"
#include "iad/core/safe_limits.hpp"
#include "iad/core/safe_stop.hpp"
#include "iad/core/safety_monitor.hpp"
#include "iad/core/stability_guard.hpp"
#include "iad/core/validation.hpp"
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
  VariableAdmittanceParams<N> variable_admittance;  ///< damping from the operator's intent
  StabilityGuardParams<N> stability;  ///< the damping raised against a coupled oscillation
  VelocitySaturationParams<N> saturation;
  AccelerationLimitsParams<N> acceleration;
  JerkLimiterParams<N> jerk;  ///< the config's acceleration.jerk_limit
  VirtualLimitsParams<N> virtual_limits;
  PidParams<N> pid;
  ComputedTorqueParams<N> computed_torque;
  DecoupledAxesParams<N> model;  ///< the controller's (identified) model
  DriveParams<N> drive;
  SafetyParams<N> safety;
  PayloadEstimationParams payload_estimation;  ///< the payload online
  ReleaseHoldParams<N> release_hold;    ///< a brake that opens: the position hold (its gains, t_h)
  LoadFeedbackParams<N> load_feedback;  ///< a sudden load: K_b, e_0, t_u (see load())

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

  // the parameters of the stages that several sections configure
  /// SLP and SDI: the virtual limits' bounds, the stop deceleration, and the reaction time
  /// (three periods: detection, the command delay, the current loop; and loop_lag).
  SafePositionParams<N> safe_position() const noexcept;
  /// SS1, SS2, SOS: the safety section's times and windows; the braked axes, and the
  /// weight-carrying ones without a brake (their SS1 ends in SOS).
  SafeStopParams<N> safe_stop() const noexcept;
  /// STO, the current ramps, SBC and the drive's quick stop: Δ_safe = I_max T /
  /// invalid_frame_ramp_time, Δ_up = max(Δ_safe, (M + p m_p,max) J_stop T / K_f), t_qs =
  /// quick_stop_time, v_ss = standstill_velocity; the release hold's gains and the holding
  /// currents the payload range explains, g M / K_f and g (M + m_p,max) / K_f.
  PowerStageParams<N> power() const noexcept;
  /// The payload online: its section, the model, the drive and the standstill windows.
  PayloadSupervisorParams<N> payload() const;
  /// A sudden load: the load_feedback section, the model's gravity and the drive's I_max.
  LoadFeedbackParams<N> load() const noexcept;
  /// The fastest admittance state: v_sat + δ per axis (the virtual limits' jerk envelope).
  Vec<N> speed_max() const noexcept { return saturation.limit + saturation.delta; }
};

}  // namespace iad
