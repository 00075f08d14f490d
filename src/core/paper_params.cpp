#include "iad/core/paper_params.hpp"

namespace iad {

ControllerParams<4> paper_controller_params() {
  using V = Vec<4>;
  ControllerParams<4> p;
  p.period = 0.002;
  p.type = ControllerType::ComputedTorque;

  p.input.force_max = V(500, 500, 500, 100);
  p.input.position_min = V(-0.05, -0.05, -0.05, -1.1);
  p.input.position_max = V(3.35, 2.2, 0.57, 1.1);
  p.input.velocity_max = V(5, 5, 5, 8);
  p.input.velocity_filter_hz.setZero();
  p.input.acceleration_max = V(10, 12, 70, 15);
  p.input.sample_time_jitter = 0.0;
  p.input.rejections_max = 10;
  p.input.rejection_window = 1.0;

  // not in the paper: the bias's tare at enable (0.5 s) and its tracking of a drift up to
  // 3 N/min (docs/control_law.md#the-sensors-bias)
  p.force.tare_samples = 250;
  p.force.bias.setZero();
  p.force.offset_max = V(10, 10, 10, 1);
  p.force.noise = V(0.5, 0.5, 0.5, 0.05);
  p.force.drift_rate_max = V(0.05, 0.05, 0.05, 0.005);
  p.force.tracking_band = V(1.5, 1.5, 1.5, 0.15);
  p.force.tracking_time = 2.0;
  p.force.deadband = V(1, 1, 1, 0.1);
  p.force.lowpass_hz.setConstant(20.0);
  p.force.yaw_axis = -1;

  p.admittance.mass = V(36, 36, 36, 3.6);
  p.admittance.damping = V(60, 60, 60, 6);

  // not in the paper: the variable admittance, off (docs/control_law.md#variable-admittance)
  // not in the paper: the stability function, off (docs/safety.md#a-stiff-arm)
  p.stability.enabled = false;
  p.stability.velocity_rms = V(0.05, 0.05, 0.05, 0.1);
  p.variable_admittance.enabled = false;
  p.variable_admittance.damping_min = V(20, 20, 20, 2);
  p.variable_admittance.damping_max = V(120, 120, 120, 12);
  p.variable_admittance.accel_gain = V(80, 80, 80, 8);
  p.variable_admittance.decel_gain = V(120, 120, 120, 12);
  p.variable_admittance.speed_deadband = V(0.005, 0.005, 0.005, 0.01);
  p.variable_admittance.damping_rate = V(500, 500, 500, 50);

  p.saturation.shape = SaturationShape::Cubic;
  p.saturation.limit = V(0.7, 0.7, 0.35, 1.0);
  p.saturation.delta = V(0.23, 0.23, 0.115, 0.33);
  p.saturation.anti_windup = true;

  p.acceleration.mode = AccelerationLimitMode::Smooth;
  p.acceleration.accel = V(2.0, 2.0, 2.0, 3.0);
  p.acceleration.decel = V(3.0, 3.0, 3.0, 4.5);
  p.acceleration.gamma.setConstant(25.0);
  p.jerk.jerk_limit = V(40, 40, 40, 60);

  p.virtual_limits.enabled = true;
  p.virtual_limits.lower = V(0, 0, 0, -1.047);
  p.virtual_limits.upper = V(3.3, 2.15, 0.52, 1.047);
  p.virtual_limits.margin = V(0.06, 0.06, 0.03, 0.05);
  p.virtual_limits.band = V(0.3, 0.3, 0.1, 0.3);
  p.virtual_limits.damping = V(360, 360, 360, 36);
  p.virtual_limits.gain_rate = 5.0;
  p.virtual_limits.braking_fraction = 0.8;
  p.virtual_limits.approach_speed.setConstant(0.1);
  p.virtual_limits.stiffness.setZero();
  p.virtual_limits.hold_bandwidth.setConstant(10.0);
  p.virtual_limits.cancel_gated_force = false;

  p.pid.kp = V(50, 60, 15, 30);
  p.pid.ki.setZero();
  p.pid.kd.setZero();
  p.pid.gravity_feedforward = true;

  p.computed_torque.feedback_gain = V(40, 40, 12, 24);
  p.computed_torque.beta_inertia.setConstant(0.9);
  p.computed_torque.beta_coriolis.setConstant(1.0);
  p.computed_torque.beta_gravity.setConstant(1.0);
  p.computed_torque.beta_friction.setConstant(0.9);
  p.computed_torque.model_lowpass_hz.setConstant(10.0);
  p.computed_torque.force_feedforward = true;

  p.model.mass = V(507, 356, 150, 30);
  p.model.viscous = V(369, 32, 300, 20);
  p.model.coulomb = V(92, 71, 60, 6);
  p.model.friction_alpha.setConstant(100.0);
  p.model.gravity = V(0, 0, 9.81, 0);
  p.model.payload_inertia = V(1, 1, 1, 0.09);
  p.model.payload = 0.0;
  p.model.payload_max = 113.0;

  p.drive.force_constant = V(50, 50, 200, 5);
  p.drive.current_max.setConstant(30.0);
  p.drive.current_rate_max.setZero();
  p.drive.current_time_constant.setConstant(5e-4);

  SafetyParams<4>& s = p.safety;
  s.enabled = true;
  s.force_saturation = V(450, 450, 450, 90);
  s.force_saturation_time = 0.01;
  s.stale_frames_max = 5;
  s.missed_periods_max = 10;
  s.following_error_max = V(0.3, 0.3, 0.2, 0.5);
  s.following_error_time = 0.5;
  s.standstill_velocity.setConstant(0.005);
  s.standstill_window = V(0, 0, 0.02, 0);
  s.command_saturation_time = 1.0;
  s.bound_tolerance.setConstant(0.03);
  s.speed_limit = V(0.77, 0.77, 0.385, 1.1);
  s.stop_jerk = V(100, 100, 100, 150);
  s.sos_window = V(0.05, 0.05, 0.02, 0.1);
  s.sos_bandwidth.setConstant(10.0);
  s.invalid_frame_ramp_time = 0.1;
  s.overruns_per_second_max = 5;
  s.hands_off_enabled = true;
  s.hands_off_force = V(1.5, 1.5, 1.5, 0.15);
  s.hands_off_time = 0.5;
  s.stop_settle_time = 0.2;
  s.ramp_start_tolerance = V(0.1, 0.1, 0.05, 0.2);
  s.force_stuck_time = 0.2;
  s.brake = {false, false, true, false};
  s.brake_engage_time = 0.05;
  s.quick_stop_time.setConstant(0.02);  // not in the paper: the drives' quick stop
  // every fault: SS2 on x, y, theta (a gantry that is pushed must resist), SS1 on z (its brake);
  // a stop ramp the device cannot meet only warns; the emergency stop is SS1 on every axis
  constexpr StopFunctions<4> kHoldOrBrake{StopFunction::SS2, StopFunction::SS2, StopFunction::SS1,
                                          StopFunction::SS2};
  for (auto& f : s.functions)
    f = kHoldOrBrake;
  s.functions[static_cast<std::size_t>(Fault::StopRamp)].fill(StopFunction::Warn);
  s.functions[static_cast<std::size_t>(Fault::EmergencyStop)].fill(StopFunction::SS1);

  // not in the paper: the payload online, on (its other settings are the struct's defaults;
  // docs/control_law.md#the-payload-online)
  p.payload_estimation.enabled = true;
  // not in the paper: z's brake opens on a position hold
  // (docs/safety.md#the-brake-on-a-carried-load)
  p.release_hold.stiffness = V(0, 0, 6000, 0);
  p.release_hold.damping = V(0, 0, 100, 0);
  p.release_hold.integral = V(0, 0, 120000, 0);
  p.release_hold.time = 0.2;
  // not in the paper: z against a sudden load (docs/safety.md#a-sudden-load-on-z)
  p.load_feedback.gain = V(0, 0, 150, 0);
  p.load_feedback.band = V(0, 0, 0.01, 0);
  p.load_feedback.unheld_time = 0.02;
  p.load_feedback.current_margin = 0.5;
  return p;
}

}  // namespace iad
