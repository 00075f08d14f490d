#pragma once
/// The schema of the configuration: every key once, in file order, with its unit, bounds and
/// meaning. Walked by the loader, the writer and the reference generator (config.cpp), so the
/// three cannot disagree. The bounds text documents what the Params' validate() enforces.

#include "iad/core/controller.hpp"
#include "iad/io/hardware_config.hpp"
#include "iad/sim/scenario.hpp"

namespace iad::io::schema {

/// What the documentation says about a key.
struct Key {
  const char* name;
  const char* unit;
  const char* bounds;
  const char* doc;
};

template <class V, class P>
void visit_controller(V& v, P& p) {
  v.field({"period", "s", "(0, 1]", "control period T (paper §6: 2 ms)"}, p.period);
  v.field({"type", "", "openloop, pid, ct",
           "velocity controller: open-loop inverse dynamics (eq. 9), PID (eq. 10), computed "
           "torque (eqs. 14-15)"},
          p.type);
  v.section(
      "input", "plausibility limits of the sensor frame; beyond them a value is invalid", [&] {
        v.field({"force_max", "N", "> 0", "|f| above this is absurd"}, p.input.force_max);
        v.field({"position_min", "m", "< position_max", "positions below are absurd"},
                p.input.position_min);
        v.field({"position_max", "m", "> position_min", "positions above are absurd"},
                p.input.position_max);
        v.field({"velocity_max", "m/s", "> 0", "|v| above this is absurd"}, p.input.velocity_max);
        v.field({"velocity_filter_hz", "Hz", "[0, 0.5/T); 0: off",
                 "first-order low-pass on the velocity estimate"},
                p.input.velocity_filter_hz);
        v.field({"force_age_max", "s", "> 0",
                 "a force sample older than this is none (force-silent): a device behind a link "
                 "stamps its samples' age"},
                p.input.force_age_max);
        v.field({"acceleration_max", "m/s²",
                 "0: off, else >= (K_f I_max + f_c + force_max + |g| (M + m_p,max)) / M",
                 "a_max: an encoder sample farther from the prediction than this acceleration "
                 "allows is rejected (counted, predicted over), and the velocity estimate "
                 "changes no faster; the encoder's quantum included"},
                p.input.acceleration_max);
        v.field({"sample_time_jitter", "s", ">= 0",
                 "t_j: how far a sample's time may be from when it was taken (a link that "
                 "stamps on arrival); widens the window by |v̂| t_j"},
                p.input.sample_time_jitter);
        v.field({"rejections_max", "samples", "[1, 32]",
                 "M: this many encoder samples rejected within rejection_window are encoder-jump"},
                p.input.rejections_max);
        v.field({"rejection_window", "s", "> 0", "the window of rejections_max"},
                p.input.rejection_window);
      });
  v.section("force", "force conditioning (docs/control_law.md#force-conditioning)", [&] {
    v.field({"tare_samples", "samples", "0 or >= 2; 0: off",
             "frames averaged at enable into the bias (docs/control_law.md#the-sensors-bias); "
             "the device is at rest meanwhile"},
            p.force.tare_samples);
    v.field({"bias", "N", "finite", "sensor bias subtracted first, before (or without) a tare"},
            p.force.bias);
    v.field({"offset_max", "N", "> 0", "the largest mean a tare accepts; beyond: force-invalid"},
            p.force.offset_max);
    v.field({"noise", "N", "> 0",
             "σ, the sensor's noise: a tare whose readings spread beyond 3σ is refused"},
            p.force.noise);
    v.field({"drift_rate_max", "N/s", ">= 0; 0: off",
             "r: the bias follows the force at most this fast while |f - b| < tracking_band"},
            p.force.drift_rate_max);
    v.field({"tracking_band", "N", "> 0", "f_band: beyond it the force is a push, not bias"},
            p.force.tracking_band);
    v.field({"tracking_time", "s", "> 0", "τ_b: the tracking's time constant (lag r τ_b)"},
            p.force.tracking_time);
    v.field({"deadband", "N", ">= 0; 0: off", "continuous dead band f_db (C2)"}, p.force.deadband);
    v.field(
        {"lowpass_hz", "Hz", "[0, 0.5/T); 0: off", "second-order Butterworth low-pass f_f (C3)"},
        p.force.lowpass_hz);
    v.field({"yaw_axis", "", "-1 or an axis index",
             "axis whose angle rotates the sensor's (x, y) force into the base frame; "
             "-1: off"},
            p.force.yaw_axis);
  });
  v.section("admittance", "the virtual mass-damper f = m a + c v (paper eqs. 1-2)", [&] {
    v.field({"mass", "kg", "> 0", "virtual mass m (paper §7.2: 36 kg)"}, p.admittance.mass);
    v.field({"damping", "N·s/m", ">= 0", "virtual damping c (paper §7.2: 60 N·s/m)"},
            p.admittance.damping);
  });
  v.section("variable_admittance",
            "the damping from the operator's intent: lower while speeding up, higher while slowing "
            "down (docs/control_law.md#variable-admittance; this project's law)",
            [&] {
              auto& a = p.variable_admittance;
              v.field({"enabled", "", "true, false", "off: the admittance's constant damping"},
                      a.enabled);
              v.field({"damping_min", "N·s/m", "> 0, <= admittance damping",
                       "c_min, the damping while accelerating at the most"},
                      a.damping_min);
              v.field({"damping_max", "N·s/m", ">= admittance damping, >= damping_min",
                       "c_max, the damping while decelerating at the most"},
                      a.damping_max);
              v.field({"accel_gain", "N·s³/m²", ">= 0",
                       "α_acc: c = max(c_min, c_0 - α_acc |a_s|) while |v_s| grows"},
                      a.accel_gain);
              v.field({"decel_gain", "N·s³/m²", ">= 0",
                       "α_dec: c = min(c_max, c_0 + α_dec |a_s|) while |v_s| falls"},
                      a.decel_gain);
              v.field(
                  {"speed_deadband", "m/s", ">= 0", "v_db: at or below |v_s| the damping is c_0"},
                  a.speed_deadband);
              v.field({"damping_rate", "N·s/m/s", "> 0",
                       "ċ_max: the damping changes by at most ċ_max T per period"},
                      a.damping_rate);
            });
  v.section(
      "stability",
      "the damping raised while the person and the device oscillate together "
      "(docs/safety.md#a-stiff-arm; this project's function)",
      [&] {
        auto& s = p.stability;
        v.field({"enabled", "", "true, false", "off: the admittance's damping as it is"},
                s.enabled);
        v.field({"band_lo_hz", "Hz", "> 0", "f_lo: the band's high-pass"}, s.band_lo_hz);
        v.field({"band_hi_hz", "Hz", "(band_lo_hz, 0.5/T)", "f_hi: the band's low-pass"},
                s.band_hi_hz);
        v.field({"velocity_rms", "m/s", "> 0",
                 "v_osc: the band's rms velocity above which the handle oscillates"},
                s.velocity_rms);
        v.field({"window", "s", "> 0", "τ_w: the rms and the power's time constant"}, s.window);
        v.field(
            {"damping_gain_max", "", "[1, 100]", "k_max: the most the damping is raised, c k_max"},
            s.damping_gain_max);
        v.field({"raise_time", "s", "> 0", "the factor k doubles every raise_time"}, s.raise_time);
        v.field({"relax_time", "s", "> 0", "and halves every relax_time once it relaxes"},
                s.relax_time);
        v.field({"hold_time", "s", ">= 0", "k is held this long after the last oscillation"},
                s.hold_time);
        v.field({"fail_time", "s", "[0, 3600]; 0: never",
                 "oscillating this long at k_max is the oscillation fault (its stop)"},
                s.fail_time);
      });
  v.section("saturation", "velocity saturation (docs/control_law.md#velocity-saturation)", [&] {
    v.field({"shape", "", "none, clamp, cubic, quintic",
             "shape of the saturation: hard clamp ('basic'), 3rd or 5th order polynomial"},
            p.saturation.shape);
    v.field({"limit", "m/s", "> 0", "v_sat (paper: 0.7 m/s)"}, p.saturation.limit);
    v.field({"delta", "m/s", "[0, √2 v_sat]; 0: clamp", "width δ of the transition (paper: 0.23)"},
            p.saturation.delta);
    v.field({"anti_windup", "", "true, false", "clamp the admittance state to ±(v_sat + δ) (C15)"},
            p.saturation.anti_windup);
  });
  v.section("acceleration", "acceleration limits (docs/control_law.md#acceleration-limits)", [&] {
    v.field({"mode", "", "off, basic, smooth, strict",
             "basic: hard switch at v = 0; smooth: exponential transition (eq. 17); strict: "
             "never above a⁺ when speeding up"},
            p.acceleration.mode);
    v.field({"accel", "m/s²", "> 0", "a⁺, limit when speeding up"}, p.acceleration.accel);
    v.field({"decel", "m/s²", "> 0", "a⁻, limit when slowing down"}, p.acceleration.decel);
    v.field({"gamma", "s/m", "> 0", "γ, transition rate (width ≈ 3/γ)"}, p.acceleration.gamma);
    v.field({"jerk_limit", "m/s³", ">= 0; 0: off",
             "J: the exact jerk cap on v_d after the acceleration limits (not in the paper)"},
            p.jerk.jerk_limit);
  });
  v.section("virtual_limits", "workspace bounds (docs/control_law.md#virtual-limits)", [&] {
    v.field({"enabled", "", "true, false", "off unless configured"}, p.virtual_limits.enabled);
    v.field({"lower", "m", "< upper - 2 (margin + band)", "x_min"}, p.virtual_limits.lower);
    v.field({"upper", "m", "> lower + 2 (margin + band)", "x_max"}, p.virtual_limits.upper);
    v.field({"margin", "m", ">= 0", "d_0: the reference stays this far inside"},
            p.virtual_limits.margin);
    v.field({"band", "m", "> 0", "w: width of the slowing band"}, p.virtual_limits.band);
    v.field({"damping", "N·s/m", ">= admittance damping", "c_lim at the bound"},
            p.virtual_limits.damping);
    v.field({"gain_rate", "1/s", "> 0", "r_g: rate limit of the force gate"},
            p.virtual_limits.gain_rate);
    v.field({"braking_fraction", "", "(0, 1]", "a_b / a⁻ of the braking envelope"},
            p.virtual_limits.braking_fraction);
    v.field({"approach_speed", "m/s", "> 0, > T a_b", "v_j: speed allowed at the bound"},
            p.virtual_limits.approach_speed);
    v.field({"stiffness", "N/m", ">= 0; 0: off", "k_s: virtual spring beyond the margin"},
            p.virtual_limits.stiffness);
    v.field({"hold_bandwidth", "1/s", ">= 0; 0: off", "λ_x: position hold at the bound"},
            p.virtual_limits.hold_bandwidth);
    v.field({"cancel_gated_force", "", "true, false",
             "cancel the gated-out operator force in the command (C29)"},
            p.virtual_limits.cancel_gated_force);
  });
  v.section("pid", "PID velocity control (paper eq. 10)", [&] {
    v.field({"kp", "A·s/m", ">= 0", "K_P (paper §7.1: x 50, y 60)"}, p.pid.kp);
    v.field({"ki", "A/m", ">= 0", "K_I (paper: 0); anti-windup when > 0"}, p.pid.ki);
    v.field({"kd", "A·s²/m", ">= 0", "K_D (paper: 0)"}, p.pid.kd);
    v.field({"gravity_feedforward", "", "true, false", "add g(q)/K_f (not in the paper)"},
            p.pid.gravity_feedforward);
  });
  v.section("computed_torque", "computed-torque velocity control (paper eqs. 14-16)", [&] {
    v.field({"feedback_gain", "A·s/m", ">= 0", "K_fb = m_I K_P (paper §7.1: 40)"},
            p.computed_torque.feedback_gain);
    v.field({"beta_inertia", "", "[0, 2]", "β_m, inertia compensation (paper: 0.9)"},
            p.computed_torque.beta_inertia);
    v.field({"beta_coriolis", "", "[0, 2]", "β_c, Coriolis compensation"},
            p.computed_torque.beta_coriolis);
    v.field({"beta_gravity", "", "[0, 2]", "β_g, gravity compensation"},
            p.computed_torque.beta_gravity);
    v.field({"beta_friction", "", "[0, 2]", "β_f, friction compensation (paper: 0.9)"},
            p.computed_torque.beta_friction);
    v.field({"model_lowpass_hz", "Hz", "[0, 0.5/T); 0: off",
             "f_ff: 2nd-order low-pass on the model part only"},
            p.computed_torque.model_lowpass_hz);
    v.field({"force_feedforward", "", "true, false",
             "feed the measured handle force forward, u_ff -= f_h / K_f (not in the paper)"},
            p.computed_torque.force_feedforward);
  });
  v.section("model", "the controller's dynamics model: decoupled axes, identified (Table 1)", [&] {
    v.field({"mass", "kg", "> 0", "inertia at zero payload (kg·m² for theta)"}, p.model.mass);
    v.field({"viscous", "N·s/m", ">= 0", "f_v"}, p.model.viscous);
    v.field({"coulomb", "N", ">= 0", "f_c"}, p.model.coulomb);
    v.field({"friction_alpha", "s/m", "> 0", "α of the smooth sign (eq. 16)"},
            p.model.friction_alpha);
    v.field(
        {"gravity", "m/s²", "finite", "g₀ against the axis: +9.81 for an axis pointing up, else 0"},
        p.model.gravity);
    v.field({"payload_inertia", "1 or m²", ">= 0", "inertia added per kg of payload"},
            p.model.payload_inertia);
    v.field({"payload", "kg", ">= 0", "payload mass m_p the model assumes"}, p.model.payload);
    v.field({"payload_max", "kg", ">= payload",
             "the heaviest payload: the stops and SLP plan with the drive's deceleration at it"},
            p.model.payload_max);
  });
  v.section("drive", "drive units and command limits", [&] {
    v.field({"force_constant", "N/A", "> 0", "K_f (docs/simulator.md: 50 N/A)"},
            p.drive.force_constant);
    v.field({"current_max", "A", "> 0", "I_max, current clamp"}, p.drive.current_max);
    v.field({"current_rate_max", "A/s", ">= 0; 0: off", "rate limit of the command"},
            p.drive.current_rate_max);
    v.field({"current_time_constant", "s", "[0, 0.1]",
             "τ_i, the current loop's time constant (datasheet): told to the identification"},
            p.drive.current_time_constant);
  });
  v.section(
      "safety", "the safety functions: detectors and the stop each fault requests (docs/safety.md)",
      [&] {
        auto& s = p.safety;
        v.field({"enabled", "", "true, false", "run the monitor"}, s.enabled);
        v.field({"force_saturation", "N", "> 0", "|f| at or above: the force sensor saturates"},
                s.force_saturation);
        v.field({"force_saturation_time", "s", "[0, 1]; 0: at once",
                 "how long a force must stay at force_saturation to be saturated"},
                s.force_saturation_time);
        v.field({"stale_frames_max", "frames", ">= 1", "frames whose time does not advance"},
                s.stale_frames_max);
        v.field(
            {"missed_periods_max", "periods", "[1, 1e6]",
             "periods that may be missing between frames; a frame further ahead is a time jump"},
            s.missed_periods_max);
        v.field({"following_error_max", "m/s", "> 0", "bound on |v_d - v̂|"}, s.following_error_max);
        v.field({"following_error_time", "s", "> 0", "how long the bound may be exceeded"},
                s.following_error_time);
        v.field({"standstill_velocity", "m/s", ">= 0",
                 "|v_d| at or below: commanded to stand still; |v̂| at or below: at rest"},
                s.standstill_velocity);
        v.field({"standstill_window", "m", ">= 0; 0: off",
                 "how far an axis at standstill may move by itself (v̂ - v_d integrated)"},
                s.standstill_window);
        v.field({"command_saturation_time", "s", "> 0", "how long a current may stay at its clamp"},
                s.command_saturation_time);
        v.field({"bound_tolerance", "m", ">= 0",
                 "SLP: how far the device may stop beyond a virtual bound"},
                s.bound_tolerance);
        v.field({"speed_limit", "m/s", "> saturation.limit",
                 "SLS: the limit on the measured speed (1.1 v_sat)"},
                s.speed_limit);
        v.field({"stop_jerk", "m/s³", "> 0", "the jerk of every stop ramp (hands-off, SS1, SS2)"},
                s.stop_jerk);
        v.field({"sos_window", "m", "> 0", "SOS: how far an axis held at standstill may move"},
                s.sos_window);
        v.field({"sos_bandwidth", "1/s", ">= 0", "SOS: λ of the position hold at standstill"},
                s.sos_bandwidth);
        v.field({"invalid_frame_ramp_time", "s", "> 0",
                 "without measurement the current ramps to the safe state within this time"},
                s.invalid_frame_ramp_time);
        v.field({"overruns_per_second_max", "", ">= 0", "loop overruns allowed in one second"},
                s.overruns_per_second_max);
        v.field({"hands_off_enabled", "", "true, false", "bring the device to rest when let go"},
                s.hands_off_enabled);
        v.field({"hands_off_force", "N", ">= 0", "every |f| below: no hand on the handle"},
                s.hands_off_force);
        v.field({"hands_off_time", "s", "> 0", "how long before the device is brought to rest"},
                s.hands_off_time);
        v.field({"stop_settle_time", "s", ">= 0",
                 "the measured speed at or below standstill_velocity this long ends a stop ramp"},
                s.stop_settle_time);
        v.field({"ramp_start_tolerance", "m/s", ">= 0",
                 "a stop ramp starts from the command unless the measured speed exceeds the "
                 "command's by more than this: then from the measured speed"},
                s.ramp_start_tolerance);
        v.field(
            {"brake", "", "true, false",
             "the axis has a holding brake (SBC): engaged with STO, before a braked SS1 removes "
             "the current, and while unmeasured"},
            s.brake);
        v.field({"brake_engage_time", "s", "[0, 1]",
                 "from the brake command to the brake holding (or open, on release)"},
                s.brake_engage_time);
        v.field({"force_stuck_time", "s", ">= 0; 0: off",
                 "identical force readings while pushed for this long: the sensor is stuck"},
                s.force_stuck_time);
        v.field({"quick_stop_time", "s", ">= 0; 0: never",
                 "an axis unmeasured this long is handed to its drive's quick stop (CiA 402 "
                 "option code 6: the drive's ramp on its own encoder, then it holds)"},
                s.quick_stop_time);
        v.section(
            "functions",
            "the stop function of each fault, per axis: warn (report only), ss2 (ramp to rest "
            "from the measured state, then SOS), ss1 (the ramp, then STO; a braked axis brakes "
            "first), sto (zero current at once)",
            [&] {
              for (const FaultInfo& f : kFaultTable) {
                v.field({f.key, "", "warn, ss2, ss1, sto", f.doc},
                        s.functions[static_cast<std::size_t>(f.fault)]);
              }
            });
      });
  v.section("payload_estimation",
            "the payload online: RLS on the gravity axis's force balance, the model's mass and "
            "gravity following it (include/iad/core/payload_estimator.hpp)",
            [&] {
              auto& e = p.payload_estimation;
              v.field({"enabled", "", "true, false", "off until proven on the device"}, e.enabled);
              v.field({"forgetting", "", "[0.9, 1)", "λ per period: memory T / (1 - λ)"},
                      e.estimator.forgetting);
              v.field({"lowpass_hz", "Hz", "(0, 0.5/T)",
                       "second-order low-pass on both sides of the regression"},
                      e.estimator.lowpass_hz);
              v.field({"initial_stddev", "kg", "> 0",
                       "the prior's spread, and the bound of the estimate's covariance"},
                      e.estimator.initial_stddev);
              v.field({"standstill_window_per_kg", "m/kg", ">= 0",
                       "the gravity axis's standstill window widens by this per kg of the "
                       "estimate's largest standard deviation since it last settled"},
                      e.standstill_window_per_kg);
              v.field({"standstill_window_max", "m", ">= safety.standstill_window",
                       "the widest that window gets"},
                      e.standstill_window_max);
              v.field({"settled_stddev", "kg", "> 0",
                       "below it the estimate has settled: the window is the safety section's "
                       "again, and the travel is measured from where the axis is"},
                      e.settled_stddev);
              v.field({"rate_max", "kg/s", "> 0",
                       "how fast the model's payload follows the estimate (the weight acts on the "
                       "command at once: this bounds its step)"},
                      e.rate_max);
            });
  v.section("release_hold",
            "a brake that opens holds its axis where it is, from the current stored when it "
            "engaged, until the current that holds the load is known "
            "(docs/safety.md#the-brake-on-a-carried-load)",
            [&] {
              auto& h = p.release_hold;
              v.field({"stiffness", "A/m", ">= 0", "K_p of the position hold"}, h.stiffness);
              v.field({"damping", "A·s/m", ">= 0", "K_d, on the measured velocity"}, h.damping);
              v.field({"integral", "A/(m·s)", ">= 0",
                       "K_i: the integral starts from the current stored when the brake engaged "
                       "(the model's gravity at power-up); all three 0: no hold"},
                      h.integral);
              v.field({"time", "s", "[0, 10]",
                       "how long the hold lasts once the brake is open; its current then seeds "
                       "the payload estimate"},
                      h.time);
            });
  v.section("load_feedback",
            "a sudden load the model does not know, on an axis that carries weight: the feedback "
            "beyond a band (docs/safety.md#a-sudden-load-on-z)",
            [&] {
              auto& l = p.load_feedback;
              v.field({"gain", "A·s/m", ">= 0; 0: off",
                       "K_b, on the velocity error beyond the band, added to the velocity "
                       "controller's"},
                      l.gain);
              v.field({"band", "m/s", ">= 0",
                       "e_0: the error within it meets the velocity "
                       "controller's gain alone"},
                      l.band);
              v.field({"unheld_time", "s", "[0, 1]",
                       "a current at its clamp against the weight with the axis behind its "
                       "command beyond the band this long: command-saturated"},
                      l.unheld_time);
              v.field({"current_margin", "", ">= 0",
                       "c_w: a current beyond (1 + c_w) times what the payload range explains "
                       "(the model at payload_max, at a_d) is no load the drive holds"},
                      l.current_margin);
            });
}

template <class V>
void visit_axis_plant(V& v, sim::AxisPlantParams& a) {
  v.field({"mass", "kg", "(0, 1e5]", "moving mass M at zero payload (kg·m² for theta)"}, a.mass);
  v.field({"drive_fraction", "", "(0, 1)", "m_1 / M: the drive side of the two-mass model"},
          a.drive_fraction);
  v.field({"viscous", "N·s/m", "[0, 1e5]", "f_v, on the drive side"}, a.viscous);
  v.field({"coulomb", "N", "[0, 1e4]", "f_c, on the drive side"}, a.coulomb);
  v.field({"stiction_ratio", "", "[1, 5]", "f_s / f_c (Stribeck peak)"}, a.stiction_ratio);
  v.field({"stribeck_velocity", "m/s", "(0, 1]", "v_str of the Stribeck curve"},
          a.stribeck_velocity);
  v.field({"stick_velocity", "m/s", "(0, 0.01]", "Karnopp stick band"}, a.stick_velocity);
  v.field({"mode_frequency_hz", "Hz", "(0, 200]", "flexible mode at zero payload"},
          a.mode_frequency_hz);
  v.field({"mode_damping_ratio", "", "[0, 2]", "ζ of the flexible mode"}, a.mode_damping_ratio);
  v.field({"force_constant", "N/A", "(0, 1e4]", "K_f of the drive (N·m/A for theta)"},
          a.force_constant);
  v.field({"current_max", "A", "(0, 1e3]", "the drive's current limit"}, a.current_max);
  v.field({"current_time_constant", "s", "[0, 0.1]; 0: ideal", "τ_i of the current loop"},
          a.current_time_constant);
  v.field({"gravity", "m/s²", "[0, 20]", "g pulling toward -x (z: 9.81)"}, a.gravity);
  v.field({"payload_inertia", "1 or m²", "[0, 100]", "inertia per kg of payload"},
          a.payload_inertia);
  v.field({"initial_position", "m", "finite", "where the axis starts"}, a.initial_position);
  v.field({"brake_force", "N", "[0, 1e5]; 0: none", "holding force of the brake (drive side)"},
          a.brake_force);
  v.field({"brake_delay", "s", "[0, 1]", "engage and release time of the brake"}, a.brake_delay);
  v.field({"quick_stop_deceleration", "m/s²", "(0, 1e3]",
           "the drive's quick-stop ramp (CiA 402 0x6085), on its own encoder"},
          a.quick_stop_deceleration);
}

template <class V>
void visit_axis_sensor(V& v, sim::AxisSensorParams& s) {
  v.field({"encoder_resolution", "m", "[0, 1e-2]; 0: ideal", "encoder quantum q"},
          s.encoder_resolution);
  v.field({"force_noise", "N", "[0, 100]", "white noise σ_n of the force sensor"}, s.force_noise);
  v.field({"force_resolution", "N", "[0, 10]; 0: continuous", "force quantum"}, s.force_resolution);
  v.field({"force_bias", "N", "[-1000, 1000]", "constant sensor bias"}, s.force_bias);
  v.field({"force_offset_max", "N", "[0, 1000]",
           "power-up offset drawn once from the seed, uniform in ±force_offset_max"},
          s.force_offset_max);
  v.field({"force_drift_rate", "N/s", "[-10, 10]", "deterministic bias drift"}, s.force_drift_rate);
  v.field({"force_drift_noise", "N/√s", "[0, 10]", "random-walk bias drift"}, s.force_drift_noise);
}

template <class V>
void visit_simulation(V& v, sim::SimParams& p) {
  v.section("device", "the simulated IAD (docs/simulator.md)", [&] {
    v.field({"period", "s", "(0, 1]", "control period of the device"}, p.device.period);
    v.field({"substeps", "", "[1, 10000]", "integration substeps per period"}, p.device.substeps);
    v.section("plant", "the two-mass axes (docs/simulator.md#the-plant-per-axis)", [&] {
      v.field({"payload", "kg", "[0, 113]", "payload m_p, on every axis (paper §6)"},
              p.device.plant.payload);
      v.field({"command_delay", "periods", "[0, 8]", "computation delay D of the command"},
              p.device.plant.command_delay);
      for (std::size_t i = 0; i < 4; ++i) {
        v.section(kIadAxisNames[i].data(), "one axis of the plant",
                  [&] { visit_axis_plant(v, p.device.plant.axes[i]); });
      }
    });
    v.section("sensors", "encoders and force sensor", [&] {
      for (std::size_t i = 0; i < 4; ++i) {
        v.section(kIadAxisNames[i].data(), "one axis's sensors",
                  [&] { visit_axis_sensor(v, p.device.sensors.axes[i]); });
      }
    });
  });
  v.section("operators", "the simulated operators (docs/simulator.md#operators)", [&] {
    v.section("sine", "a sine force per axis", [&] {
      v.field({"amplitude", "N", "[0, 1000]", "A"}, p.operators.sine.amplitude);
      v.field({"frequency_hz", "Hz", "[0, 50]", "f"}, p.operators.sine.frequency_hz);
      v.field({"phase", "rad", "finite", "φ"}, p.operators.sine.phase);
    });
    v.section("back_and_forth", "pushes back and forth on one axis (docs/reproduce.md)", [&] {
      v.field({"amplitude", "N", "[0, 1000]", "force amplitude"},
              p.operators.back_and_forth.amplitude);
      v.field({"frequency_hz", "Hz", "(0, 50]", "frequency"},
              p.operators.back_and_forth.frequency_hz);
    });
    v.section("rotating", "an open-loop rotating force (docs/reproduce.md#fig-12-circles)", [&] {
      v.field({"amplitude", "N", "[0, 500]", "force magnitude"}, p.operators.rotating.amplitude);
      v.field({"period", "s", "[0.2, 60]", "one revolution"}, p.operators.rotating.period);
      v.field({"ramp_time", "s", "[0, 60]", "linear ramp-in"}, p.operators.rotating.ramp_time);
      v.field({"clockwise", "", "true, false", "direction seen from above"},
              p.operators.rotating.clockwise);
    });
    v.section("pick_place", "a pick and place: carry, hold, lift z, carry back", [&] {
      auto& q = p.operators.pick_place;
      v.field({"x", "m", "[-3, 3]", "the point on x, from the start"}, q.x);
      v.field({"y", "m", "[-3, 3]", "the point on y, from the start"}, q.y);
      v.field({"lift", "m", "[0, 0.5]", "z's lift at the point"}, q.lift);
      v.field({"speed", "m/s", "(0, 2]", "mean speed of a leg (each at least 1 s)"}, q.speed);
      v.field({"hold", "s", "[0, 60]", "the hold at the point (attach the payload) and at the end"},
              q.hold);
      v.field({"stiffness", "N/m", "[0, 1e4]", "K of the hand on the intended path"}, q.stiffness);
      v.field({"damping", "N·s/m", "[0, 1e4]", "B of the hand on the intended path"}, q.damping);
    });
    v.section("human", "path-following subjects: ranges their parameters are drawn from", [&] {
      auto& h = p.operators.human;
      v.field({"stiffness_min", "N/m", "[1, 5000]", "intrinsic arm stiffness K_a, lowest"},
              h.stiffness_min);
      v.field({"stiffness_max", "N/m", ">= stiffness_min", "intrinsic arm stiffness, highest"},
              h.stiffness_max);
      v.field({"damping_min", "N·s/m", "[0, 1000]", "intrinsic arm damping B_a, lowest"},
              h.damping_min);
      v.field({"damping_max", "N·s/m", ">= damping_min", "intrinsic arm damping, highest"},
              h.damping_max);
      v.field({"mass_min", "kg", "[0, 20]", "hand and arm mass m_a at the handle, lowest"},
              h.mass_min);
      v.field({"mass_max", "kg", ">= mass_min", "hand and arm mass, highest"}, h.mass_max);
      v.field({"delay_min", "s", "[0, 1]", "delay τ_h of the voluntary correction, shortest"},
              h.delay_min);
      v.field({"delay_max", "s", ">= delay_min", "delay of the voluntary correction, longest"},
              h.delay_max);
      v.field({"correction_min", "", "[0, 1]",
               "stiffness gain g of the delayed voluntary correction, lowest: K_v = g K_a"},
              h.correction_min);
      v.field({"correction_max", "", ">= correction_min", "gain of the correction, highest"},
              h.correction_max);
      v.field({"correction_damping_min", "N·s/m", "[0, 1000]",
               "damping B_v of the delayed voluntary correction, lowest"},
              h.correction_damping_min);
      v.field({"correction_damping_max", "N·s/m", ">= correction_damping_min",
               "damping of the correction, highest"},
              h.correction_damping_max);
      v.field({"feedforward_min", "", "[0, 1.5]",
               "learned fraction α of the admittance fed forward along the intended motion, "
               "lowest"},
              h.feedforward_min);
      v.field({"feedforward_max", "", ">= feedforward_min", "learned fraction, highest"},
              h.feedforward_max);
      v.field({"noise_min", "N", "[0, 50]", "neuromotor noise σ, lowest"}, h.noise_min);
      v.field({"noise_max", "N", ">= noise_min", "neuromotor noise σ, highest"}, h.noise_max);
      v.field({"speed_min", "m/s", "(0, 2]", "maze speed, slowest"}, h.speed_min);
      v.field({"speed_max", "m/s", ">= speed_min", "maze speed, fastest"}, h.speed_max);
      v.field({"noise_bandwidth_hz", "Hz", "(0, 100]", "bandwidth of the noise"},
              h.noise_bandwidth_hz);
      v.field({"min_segment_time", "s", "(0, 10]", "shortest maze segment"}, h.min_segment_time);
      v.field({"circle_radius", "m", "(0, 2]", "intended circle radius"}, h.circle_radius);
      v.field({"circle_period", "s", "[0.5, 60]", "one revolution"}, h.circle_period);
      v.field({"circle_revolutions", "", "[1, 100]", "revolutions per run"}, h.circle_revolutions);
      v.field({"circle_spin", "s", "[0, 10]", "spin-up and spin-down time"}, h.circle_spin);
      v.field({"hold", "s", "[0, 60]", "rest at the end of a task"}, h.hold);
    });
  });
  v.section("excitation", "identification runs (docs/identification.md#excitation)", [&] {
    auto& e = p.excitation;
    v.field({"duration", "s", "[5, 3600]", "length of the run"}, e.duration);
    v.field({"fade", "s", "[0, duration/2)", "linear fade-in and fade-out"}, e.fade);
    v.field({"velocity_max", "m/s", "> 0", "bound on the reference's speed"}, e.velocity_max);
    v.field({"acceleration_max", "m/s²", "> 0", "bound on its acceleration"}, e.acceleration_max);
    v.field({"stroke_max", "m", "> 0", "bound on its excursion"}, e.stroke_max);
    v.field({"kv", "A·s/m", ">= 0", "velocity gain of the tracking loop"}, e.kv);
    v.field({"kx", "A/m", ">= 0", "position gain of the tracking loop"}, e.kx);
    v.field({"phase_seed", "", "integer", "seed of the multisine phases"}, e.phase_seed);
  });
}

template <class V>
void visit_hardware(V& v, HardwareConfig& h) {
  v.field({"sensor", "", "netft://HOST:PORT", "the Net F/T sensor (RDT over UDP, port 49152)"},
          h.sensor);
  v.field({"drives", "", "cia402+udp://HOST:PORT or cia402+socketcan://INTERFACE",
           "the CiA 402 drives: a UDP gateway (or `iadctl emulate drives`), or a CAN interface"},
          h.drives);
  v.field({"counts_per_force", "counts/N", "> 0", "the sensor's calibration (cfgcpf)"},
          h.counts_per_force);
  v.field({"counts_per_torque", "counts/N·m", "> 0", "the sensor's calibration (cfgcpt)"},
          h.counts_per_torque);
  v.field({"sensor_rate", "Hz", "[1, 1e5]",
           "the sensor's RDT output rate (comrdtrate): the time between records for the rate "
           "check"},
          h.sensor_rate);
  v.field({"sensor_axes", "", "fx, fy, fz, tx, ty, tz",
           "the wrench component each device axis reads (after sensor_angle)"},
          h.sensor_axes);
  v.field({"sensor_signs", "", "1 or -1", "its sign"}, h.sensor_signs);
  v.field({"sensor_angle", "rad", "[-π, π]",
           "the sensor's x axis from the device's x, about z (a sensor that turns with the "
           "handle: controller.force.yaw_axis, (C1))"},
          h.sensor_angle);
  v.field({"nodes", "", "[1, 127], distinct", "the drives' CANopen node ids"}, h.nodes);
  v.field({"drive_mode", "", "cst, csv",
           "cst: the current as target torque; csv (a drive without CST): v_d as target "
           "velocity and the current as torque offset, the drive's velocity loop closing"},
          h.drive_mode);
  v.field({"counts_per_unit", "counts/m", "> 0", "encoder counts per m (rad)"}, h.counts_per_unit);
  v.field({"rated_torque", "N", ">= 0; 0: K_f I_max",
           "the drives' rated torque 0x6076 (N·m for theta): 1000 per mille"},
          h.rated_torque);
  v.field({"bring_up_time", "s", "[0.1, 60]",
           "for the drives to reach Operation enabled and the sensor to stream"},
          h.bring_up_time);
  v.field({"sample_time_jitter", "s", "[0, 1]",
           "how far the links' stamps (taken when a poll reads a sample) may be from when it was "
           "taken: the controller's input.sample_time_jitter on this device, where larger"},
          h.sample_time_jitter);
}

}  // namespace iad::io::schema
