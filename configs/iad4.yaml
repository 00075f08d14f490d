# iadctl configuration of the paper's device: the 4-DOF gantry IAD of Lecours & Gosselin,
# "Computed-torque control of a four-degree-of-freedom admittance controlled intelligent assist
# device" (ISER 2012). Axes in this order everywhere: x, y, z (m), theta (rad).
# Every key is required; docs/config_reference.md lists each with unit, default and bounds.
# A per-axis value is one number for all axes or a list [x, y, z, theta].
# Sources: "paper §n" = the paper; "docs/<file>.md#<section>" = the section of this project's docs
# that gives the equation or the choice; "(Cn)", "(In)", "(Sn)" = an equation of
# docs/control_law.md, docs/identification.md, docs/simulator.md; "assumption" = not in the paper,
# chosen from physics and said so. For theta read m as rad, N as N·m, kg as kg·m².

controller:
  period: 0.002                 # T = 2 ms (paper §6)
  type: ct                      # computed torque, the paper's contribution (paper §4.3)

  input:                        # plausibility of the sensor frame (assumption)
    force_max: [500, 500, 500, 100]          # above any push a person gives the handle
    position_min: [-0.05, -0.05, -0.05, -1.1]  # the travel: the workspace 3.3 x 2.15 x 0.52 m,
    position_max: [3.35, 2.2, 0.57, 1.1]       #   120 deg from 0 (paper §6), the virtual bounds
                                               #   with their tolerance inside (check-config)
    velocity_max: [5, 5, 5, 8]               # about 7 v_sat: no real motion is this fast
    velocity_filter_hz: 0                    # raw difference (x[k]-x[k-1])/T, (C30)
    force_age_max: 0.02                      # s: a force sample 10 periods old is no force (links)
    acceleration_max: [10, 12, 70, 15]       # a_max >= (K_f I_max + f_c + f_max + |g|(M + m_p))/M + 2q/T²:
                                             #   x 4.1 + 5, y 5.8 + 5, z 61 + 5, theta 8.5 + 5 (the 10 µm
                                             #   quantum); z's brake grabs at 38 (docs/safety.md#frames-that-cannot-be-trusted)
    sample_time_jitter: 0                    # s: the simulated device samples when it stamps
    rejections_max: 10                       # encoder samples rejected within the window: encoder-jump
    rejection_window: 1.0                    # s: a glitch is 1 to 6 rejections; a failing encoder more

  force:                        # force pre-processing (docs/control_law.md#force-conditioning)
    tare_samples: 250           # 0.5 s at enable, nobody at the handle: the bias (docs/control_law.md#the-sensors-bias)
    bias: 0                     # the bias before the tare: none known
    offset_max: [10, 10, 10, 1] # N (N·m): a tare's mean beyond this is a push, not a bias
    noise: [0.5, 0.5, 0.5, 0.05]  # σ: the sensors' 0.3-0.5 N (docs/simulator.md#sensors); a tare spread > 3σ is refused
    drift_rate_max: [0.05, 0.05, 0.05, 0.005]  # N/s: tracks a thermal drift up to 3 N/min (θ 0.3 N·m/min)
    tracking_band: [1.5, 1.5, 1.5, 0.15]  # N: |f - b| beyond this is a push (safety.hands_off_force)
    tracking_time: 2            # s: τ_b, the lag behind a drift of r is r τ_b (0.1 N: far inside the dead band)
    deadband: [1, 1, 1, 0.1]    # f_db 1 N (assumption, docs/control_law.md#one-period)
    lowpass_hz: 20              # f_f 20 Hz (assumption, docs/control_law.md#one-period)
    yaw_axis: -1                # forces arrive in the base frame

  admittance:                   # paper eqs. 1-2
    mass: [36, 36, 36, 3.6]     # m = 36 kg (paper §7.2); theta: same time constant (assumption)
    damping: [60, 60, 60, 6]    # c = 60 N·s/m (paper §7.2); theta as for mass

  variable_admittance:          # damping from the intent (not in the paper; docs/control_law.md)
    enabled: false              # off: the paper's constant damping (reproduce compares both)
    damping_min: [20, 20, 20, 2]      # c_min = c_0 / 3 (assumption)
    damping_max: [120, 120, 120, 12]  # c_max = 2 c_0 (assumption)
    accel_gain: [80, 80, 80, 8]       # α_acc: c_min reached at |a_s| = 0.5 m/s² (assumption)
    decel_gain: [120, 120, 120, 12]   # α_dec: c_max reached at |a_s| = 0.5 m/s² (assumption)
    speed_deadband: [0.005, 0.005, 0.005, 0.01]  # v_db: safety.standstill_velocity (assumption)
    damping_rate: [500, 500, 500, 50] # ċ_max: ċ v_sat / m <= J / 4 on x, y (assumption)

  stability:                    # a stiff arm's oscillation damped (not in the paper; docs/safety.md#a-stiff-arm)
    enabled: false              # off: the paper's constant damping
    band_lo_hz: 0.7             # Hz, 2nd order: the coupled modes of a 1-5 kN/m arm on 36 kg lie at 1-2 Hz
    band_hi_hz: 5               # Hz
    velocity_rms: [0.05, 0.05, 0.05, 0.1]  # m/s (rad/s): the band's rms beyond which the handle oscillates
    window: 0.5                 # s: τ_w of the rms and the power (longer than a half cycle)
    damping_gain_max: 4         # c raised up to 4 c_0 (240 N·s/m on x)
    raise_time: 0.1             # s: k doubles
    relax_time: 2               # s: k halves
    hold_time: 1                # s: k held after the last oscillation
    fail_time: 2                # s at k_max still oscillating: the oscillation fault stops the device (assumption)

  saturation:                   # paper §5.1, Fig. 4
    shape: cubic                # 3rd order (paper §5.1)
    limit: [0.7, 0.7, 0.35, 1.0]     # v_sat 0.7 m/s (paper §5.1); z, theta assumption
    delta: [0.23, 0.23, 0.115, 0.33] # δ 0.23 m/s (paper §5.1); z, theta scaled alike
    anti_windup: true           # (C15), docs/control_law.md#velocity-saturation

  acceleration:                 # paper §5.2, eq. 17
    mode: smooth                # exponential transition (eq. 17)
    accel: [2.0, 2.0, 2.0, 3.0] # a+ 2 m/s² (fitted to paper Fig. 6: docs/reproduce.md#fig-6-acceleration-limits)
    decel: [3.0, 3.0, 3.0, 4.5] # a- 3 m/s² (fitted to paper Fig. 6: docs/reproduce.md#fig-6-acceleration-limits)
    gamma: 25                   # γ 25 s/m (docs/control_law.md#acceleration-limits)
    jerk_limit: [40, 40, 40, 60]  # J: exact jerk cap on v_d (not in the paper; docs/control_law.md)

  virtual_limits:               # paper §5.3, docs/control_law.md#virtual-limits
    enabled: true               # paper §5.3; SLP watches the same bounds (docs/safety.md)
    lower: [0, 0, 0, -1.047]       # the workspace 3.3 x 2.15 x 0.52 m, 120 deg (paper §6;
    upper: [3.3, 2.15, 0.52, 1.047] #   docs/control_law.md#virtual-limits)
    margin: [0.06, 0.06, 0.03, 0.05]        # d_0 (docs/control_law.md#one-period); z, theta scaled to the stroke
    band: [0.3, 0.3, 0.1, 0.3]              # w; z scaled to the stroke; theta by the band rule
    damping: [360, 360, 360, 36]            # c_lim (docs/control_law.md#one-period)
    gain_rate: 5                            # r_g 5 1/s (docs/control_law.md#one-period)
    braking_fraction: 0.8                   # a_b = 0.8 a- (docs/control_law.md#one-period)
    approach_speed: 0.1                     # v_j 0.1 m/s (docs/control_law.md#one-period)
    stiffness: 0                            # k_s 0 (docs/control_law.md#one-period)
    hold_bandwidth: 10                      # λ_x 10 1/s (docs/control_law.md#one-period)
    cancel_gated_force: false               # (C29) off (docs/control_law.md#virtual-limits)

  pid:                          # paper eq. 10
    kp: [50, 60, 15, 30]        # K_P 0.05 / 0.06 A per mm/s on x / y (paper §7.1); z, theta assumption
    ki: 0                       # K_I 0 (paper §7.1)
    kd: 0                       # K_D 0 (paper §7.1)
    gravity_feedforward: true   # z holds its weight (not in the paper: z is not in its experiments)

  computed_torque:              # paper eqs. 14-16
    feedback_gain: [40, 40, 12, 24]   # K_fb 0.04 A per mm/s (paper §7.1); z, theta 0.8 K_P alike
    beta_inertia: 0.9           # β_m 0.9 (paper §7.1)
    beta_coriolis: 1            # no Coriolis terms on decoupled axes
    beta_gravity: 1             # full gravity compensation on z
    beta_friction: 0.9          # β_f 0.9 (paper §7.1)
    model_lowpass_hz: 10        # f_ff 10 Hz (assumption: paper says "low-pass filtered")
    force_feedforward: true     # the measured push fed forward (not in the paper, whose law
                                # reproduce keeps): a hard push is no stop (docs/safety.md#a-hard-push)

  model:                        # identified model (paper Table 1: docs/identification.md#reference-values-paper-table-1)
    mass: [507, 356, 150, 30]   # x, y: Table 1 identified; z 150 kg, theta 30 kg·m² (placeholders)
    viscous: [369, 32, 300, 20] # x, y: Table 1; z, theta: the simulated plant's (assumption)
    coulomb: [92, 71, 60, 6]    # x, y: Table 1; z, theta: the simulated plant's (assumption)
    friction_alpha: 100         # α 100 s/m (paper eq. 16; assumption: docs/control_law.md#friction-compensation)
    gravity: [0, 0, 9.81, 0]    # z points up and carries the weight (docs/simulator.md#the-device-and-its-units)
    payload_inertia: [1, 1, 1, 0.09]  # theta: payload at r_p = 0.3 m (J = 30 + m_p r_p²)
    payload: 0                  # the model assumes no payload (paper's identification)
    payload_max: 113            # the device carries 0 to 113 kg (paper §6)

  drive:                        # docs/simulator.md#units-and-the-force-constant
    force_constant: [50, 50, 200, 5]   # K_f 50 N/A; z holds 263 kg at 12.9 A; theta N·m/A (assumption)
    current_max: 30             # I_max 30 A (assumed peak)
    current_rate_max: 0         # no rate limit
    current_time_constant: 0.0005  # τ_i 0.5 ms, the drive's datasheet; for identification

  safety:                       # the safety functions (docs/safety.md); thresholds are assumptions
    enabled: true               # on: the device is never run unwatched
    force_saturation: [450, 450, 450, 90]   # 90 % of input.force_max: the sensor's range
    force_saturation_time: 0.01 # s: a saturated sensor stays there; noise only touches it
    stale_frames_max: 5         # 10 ms of frames with the same time
    missed_periods_max: 10      # a 20 ms gap
    following_error_max: [0.3, 0.3, 0.2, 0.5]  # above the PID error of paper Fig. 7 (±0.2 m/s)
    following_error_time: 0.5   # s
    standstill_velocity: 0.005  # m/s: |v_d| at or below is a commanded standstill
    standstill_window: [0, 0, 0.02, 0]  # m: z must not sink or rise by itself (payload change)
    command_saturation_time: 1.0  # s at I_max
    bound_tolerance: 0.03       # m beyond a virtual bound (device overshoot < 0.03 m: docs/control_law.md#virtual-limits)
    speed_limit: [0.77, 0.77, 0.385, 1.1]  # SLS: 1.1 v_sat, on the measured speed
    stop_jerk: [100, 100, 100, 150]        # m/s³: a release stays under 150 m/s³
    sos_window: [0.05, 0.05, 0.02, 0.1]    # m (rad): SOS, how far a held axis may be pushed
    sos_bandwidth: 10           # 1/s: SOS position hold λ (as the virtual limits' hold)
    invalid_frame_ramp_time: 0.1  # s: without measurement, the current reaches the safe state
    overruns_per_second_max: 5  # a non-RT kernel misses a few
    hands_off_enabled: true     # the device comes to rest when let go
    hands_off_force: [1.5, 1.5, 1.5, 0.15]  # above the force-sensor noise (0.3-0.5 N: docs/simulator.md#sensors)
    hands_off_time: 0.5         # s
    stop_settle_time: 0.2       # s of measured standstill that ends a stop ramp (then SOS or STO)
    ramp_start_tolerance: [0.1, 0.1, 0.05, 0.2]  # m/s: beyond it a stop ramp starts from the
                                # measured speed (a runaway, a push), not the command
    force_stuck_time: 0.2       # s of identical readings: a live sensor always has noise
    quick_stop_time: 0.02       # s unmeasured (missed_periods_max T): the drive's quick stop takes the axis
    brake: [false, false, true, false]  # z has a holding brake; the others hold in SOS
    brake_engage_time: 0.05     # s from the brake command to the brake holding (plant: 0.03 s)
    functions:                  # the stop each fault requests, per axis [x, y, z, theta]:
      # ss2 on x, y, theta (a gantry that is pushed must resist, not go free); z with its brake
      force_invalid: [ss2, ss2, ss1, ss2]      # no valid force: the operator's intent is unknown
      force_saturated: [ss2, ss2, ss1, ss2]    # the force is not known beyond the range
      position_invalid: [ss2, ss2, ss1, ss2]   # no position on an axis (it ramps to the safe state)
      encoder_jump: [ss2, ss2, ss1, ss2]       # the position is not trustworthy
      time_invalid: [ss2, ss2, ss1, ss2]       # a bad timestamp
      stale_frame: [ss2, ss2, ss1, ss2]        # the sensor path is frozen
      time_jump: [ss2, ss2, ss1, ss2]          # late or future frames
      time_reverse: [ss2, ss2, ss1, ss2]       # frames from the past
      following_error: [ss2, ss2, ss1, ss2]    # the device does not do what is commanded
      command_saturated: [ss2, ss2, ss1, ss2]  # the drive cannot do what is asked
      bound_violation: [ss2, ss2, ss1, ss2]    # SLP: it would stop beyond a bound (then SDI)
      speed_limit: [ss2, ss2, ss1, ss2]        # SLS: faster than allowed
      overrun: [ss2, ss2, ss1, ss2]            # the computer is late
      force_stuck: [ss2, ss2, ss1, ss2]        # the operator's intent is unknown
      standstill: [ss2, ss2, ss1, ss2]         # an axis at standstill moves by itself: brake
      sos_violation: [ss2, ss2, ss1, ss2]      # a held axis was pushed out of its window: resist
      stop_ramp: warn                          # a ramp the device cannot meet: report, keep power
      estop: ss1                               # the emergency stop: stop, then remove power
      enabling: [ss2, ss2, ss1, ss2]           # the enabling input released: stop and hold
      force_silent: [ss2, ss2, ss1, ss2]       # the sensor link is silent: the encoders still measure
      drive_fault: [ss2, ss2, ss1, ss2]        # a drive without torque: stop and hold the others
      oscillation: [ss2, ss2, ss1, ss2]        # an oscillation with the person the damping did not end

  payload_estimation:           # the payload online (docs/control_law.md#the-payload-online)
    enabled: true               # on: 20, 60, 113 kg attached sink z 2.0, 9.4, 23.3 mm, no fault (docs/control_law.md)
    forgetting: 0.95            # memory 40 ms at 2 ms
    lowpass_hz: 15              # Hz, on the current and the acceleration alike
    initial_stddev: 60          # kg: half the payload range
    standstill_window_per_kg: 0.001  # m per kg of σ: z's standstill window widens while uncertain
    standstill_window_max: 0.035     # m: never wider (the 113 kg sink is at most 30 mm)
    settled_stddev: 1           # kg: settled, z's window is safety.standstill_window again
    rate_max: 3000              # kg/s: the model follows 113 kg in 38 ms, 0.3 A per period on z

  release_hold:                 # a brake that opens on a load the model may not know (docs/safety.md#the-brake-on-a-carried-load)
    stiffness: [0, 0, 6000, 0]  # K_p A/m: 113 kg unknown (5.5 A) held within 2 mm (assumption, measured)
    damping: [0, 0, 100, 0]     # K_d A·s/m: 0.4 A per encoder quantum, for 0.15 s
    integral: [0, 0, 120000, 0]  # K_i A/(m·s): K_i / K_p = 10 1/s
    time: 0.2                   # s once the brake is open (a period of the loaded mode, 5.4 Hz); the mean current then seeds the payload estimate

  load_feedback:                # a sudden load on z before the payload estimate has it (docs/safety.md#a-sudden-load-on-z)
    gain: [0, 0, 150, 0]        # K_b A·s/m: 113 kg dropped or attached in motion, z within 20 mm and its speed limit (measured)
    band: [0, 0, 0.01, 0]       # e_0 m/s: two velocity quanta (10 µm / 2 ms): normal operation keeps K_fb alone
    unheld_time: 0.02           # s at the clamp against the weight and behind: the drive cannot hold z
    current_margin: 0.5         # I_w + 50 %: 19.8 A at rest (113 kg needs 13.2 A); false trips at 0.2, none from 0.3 (measured); a weak drive at rest commands 24.5 A

simulation:                     # the simulated IAD (docs/simulator.md); the plant is set here once
  # The plant is NOT the controller's model: its x and y are the paper's measured row (Table 1),
  # the model above its identified row, as on the real device; reproduce identifies the model
  # on this plant before its experiments (docs/simulator.md#the-plant-is-not-the-model).
  device:
    period: 0.002               # the controller period (paper §6)
    substeps: 20                # 0.1 ms integration step (docs/simulator.md#integration)
    plant:
      payload: 0                # m_p, 0 to 113 kg (paper §6)
      command_delay: 1          # one period of computation delay ((S4), docs/simulator.md#the-plant-per-axis)
      x:
        mass: 507                       # M (paper Table 1, measured: 507 kg)
        drive_fraction: 0.7             # m_1 = 0.7 M (docs/simulator.md#the-plant-per-axis)
        viscous: 369                    # f_v (Table 1 identified: the paper measured none)
        coulomb: 88                     # f_c (Table 1, measured: 88 N; identified 92)
        stiction_ratio: 1.3             # f_s = 1.3 f_c (S3)
        stribeck_velocity: 0.01         # v_str (S3)
        stick_velocity: 0.0001          # Karnopp band (docs/simulator.md#the-plant-per-axis)
        mode_frequency_hz: 8            # f_fl (docs/simulator.md#the-flexible-mode-and-the-gain-margin)
        mode_damping_ratio: 0.04        # ζ (S1)
        force_constant: 50              # K_f (docs/simulator.md#units-and-the-force-constant)
        current_max: 30                 # I_max (assumed peak)
        current_time_constant: 0.0005   # τ_i (S4)
        gravity: 0                      # horizontal
        payload_inertia: 1              # translation
        initial_position: 1.65          # mid-stroke of 3.3 m (paper §6)
        brake_force: 0                  # no brake: a horizontal axis stops free
        brake_delay: 0.03               # unused without a brake
        quick_stop_deceleration: 1.8    # 0x6085: what x gives at 113 kg against 450 N, (1500 + 88 - 450) / 620 = 1.84
      y:
        mass: 328                       # M (Table 1, measured: 328 kg; identified 356)
        drive_fraction: 0.7             # as x
        viscous: 32                     # f_v (Table 1 identified: the paper measured none)
        coulomb: 51                     # f_c (Table 1, measured: 51 N; identified 71)
        stiction_ratio: 1.3             # as x
        stribeck_velocity: 0.01         # as x
        stick_velocity: 0.0001          # as x
        mode_frequency_hz: 10           # f_fl (docs/simulator.md#the-flexible-mode-and-the-gain-margin)
        mode_damping_ratio: 0.04        # as x
        force_constant: 50              # as x
        current_max: 30                 # as x
        current_time_constant: 0.0005   # as x
        gravity: 0                      # horizontal
        payload_inertia: 1              # translation
        initial_position: 1.075         # mid-stroke of 2.15 m (paper §6)
        brake_force: 0                  # no brake: a horizontal axis stops free
        brake_delay: 0.03               # unused without a brake
        quick_stop_deceleration: 2.4    # as x: (1500 + 51 - 450) / 441 = 2.50
      z:
        mass: 150                       # M_Z placeholder (docs/simulator.md#the-device-and-its-units)
        drive_fraction: 0.7             # as x
        viscous: 300                    # assumption: ball-screw drive
        coulomb: 60                     # assumption
        stiction_ratio: 1.3             # as x
        stribeck_velocity: 0.01         # as x
        stick_velocity: 0.0001          # as x
        mode_frequency_hz: 12           # assumption: stiffer vertical column
        mode_damping_ratio: 0.04        # as x
        force_constant: 200             # assumption: holds 263 kg at 12.9 A
        current_max: 30                 # as x
        current_time_constant: 0.0005   # as x
        gravity: 9.81                   # vertical: carries M_Z + m_p
        payload_inertia: 1              # translation
        initial_position: 0.26          # mid-stroke of 0.52 m (paper §6)
        brake_force: 4000               # assumption: 1.5 times the weight at full payload
        brake_delay: 0.03               # assumption: a spring-applied brake
        quick_stop_deceleration: 3      # a- of the controller (the drive gives 11.5 at 113 kg against 450 N)
      theta:
        mass: 30                        # J_θ placeholder, kg·m² (docs/simulator.md#the-device-and-its-units)
        drive_fraction: 0.7             # as x
        viscous: 20                     # assumption, N·m·s/rad
        coulomb: 6                      # assumption, N·m
        stiction_ratio: 1.3             # as x
        stribeck_velocity: 0.02         # assumption, rad/s
        stick_velocity: 0.0001          # as x
        mode_frequency_hz: 6            # assumption
        mode_damping_ratio: 0.04        # as x
        force_constant: 5               # assumption, N·m/A
        current_max: 30                 # as x
        current_time_constant: 0.0005   # as x
        gravity: 0                      # rotation about the vertical
        payload_inertia: 0.09           # payload at r_p = 0.3 m
        initial_position: 0             # middle of ±60° (paper §6)
        brake_force: 0                  # no brake: a horizontal axis stops free
        brake_delay: 0.03               # unused without a brake
        quick_stop_deceleration: 1.6    # as x: (150 + 6 - 90) / 40.2 = 1.64 rad/s²
    sensors:
      x:
        encoder_resolution: 1e-05       # 10 µm encoder (docs/simulator.md#sensors)
        force_noise: 0.3                # σ_n 0.3-0.5 N (docs/simulator.md#sensors)
        force_resolution: 0.05          # resolution (docs/simulator.md#sensors)
        force_bias: 0                   # tared sensor
        force_offset_max: 0             # no power-up offset unless asked for (docs/simulator.md#sensors)
        force_drift_rate: 0             # no drift unless asked for
        force_drift_noise: 0            # no drift unless asked for
      y:
        encoder_resolution: 1e-05       # as x
        force_noise: 0.3                # as x
        force_resolution: 0.05          # as x
        force_bias: 0                   # tared sensor
        force_offset_max: 0             # no power-up offset unless asked for (docs/simulator.md#sensors)
        force_drift_rate: 0             # no drift unless asked for
        force_drift_noise: 0            # no drift unless asked for
      z:
        encoder_resolution: 1e-05       # as x
        force_noise: 0.3                # as x
        force_resolution: 0.05          # as x
        force_bias: 0                   # tared sensor
        force_offset_max: 0             # no power-up offset unless asked for (docs/simulator.md#sensors)
        force_drift_rate: 0             # no drift unless asked for
        force_drift_noise: 0            # no drift unless asked for
      theta:
        encoder_resolution: 1e-05       # rad: assumption
        force_noise: 0.03               # N·m: 0.1 m lever on 0.3 N (assumption)
        force_resolution: 0.005         # N·m (assumption)
        force_bias: 0                   # tared sensor
        force_offset_max: 0             # no power-up offset unless asked for (docs/simulator.md#sensors)
        force_drift_rate: 0             # no drift unless asked for
        force_drift_noise: 0            # no drift unless asked for
  operators:                    # docs/simulator.md#operators
    sine:
      amplitude: [70, 0, 0, 0]  # 70 N on x (docs/reproduce.md#fig-5-velocity-saturation)
      frequency_hz: 0.4         # paper Fig. 5
      phase: 0                  # starts at zero force
    back_and_forth:
      amplitude: 40             # N (docs/reproduce.md#figs-7-and-8-error-and-command-noise)
      frequency_hz: 0.25        # Hz (paper Figs 7 and 8)
    pick_place:                 # carry, hold (attach the payload), lift z, carry back
      x: 0.8                    # m, from the start
      y: 0.4                    # m
      lift: 0.15                # m of z at the point
      speed: 0.3                # m/s, mean of a leg
      hold: 2                   # s at the point and at the end
      stiffness: 400            # N/m, the hand on its intended path
      damping: 60               # N·s/m
    rotating:
      amplitude: 35             # N, 30-40 N (docs/reproduce.md#fig-12-circles)
      period: 3                 # s, 2-4 s (paper Fig. 12)
      ramp_time: 0              # full force from the start
      clockwise: false          # counter-clockwise seen from above
    human:                      # subjects are drawn from these ranges (docs/simulator.md#the-simulated-person-pathfollowinghuman)
      stiffness_min: 300        # N/m, intrinsic arm stiffness, acting without delay: the first
      stiffness_max: 800        #   operator model's K_h; postural, Mussa-Ivaldi, Hogan & Bizzi 1985
      damping_min: 15           # N·s/m, intrinsic damping B ≈ 0.05 s × K (Selen, Franklin &
      damping_max: 40           #   Wolpert 2009, limb model) over 300-800 N/m
      mass_min: 1.0             # kg, hand and arm at the handle: of the order of the forearm and
      mass_max: 2.0             #   hand's 1.5 kg (Selen et al. 2009); Tsuji et al. 1995
      delay_min: 0.12           # s, visuomotor delay of the voluntary correction (the first
      delay_max: 0.16           #   operator model's, about 0.15 s)
      correction_min: 0.2       # K_v/K_a, the delayed correction's stiffness (assumption): far
      correction_max: 0.5       #   weaker than the intrinsic one
      correction_damping_min: 40  # N·s/m, B_v: the first operator model's hand damping range, on the
      correction_damping_max: 80  #   delayed, seen velocity error
      feedforward_min: 0.6      # fraction of the admittance learned in practice (assumption;
      feedforward_max: 0.9      #   Shadmehr & Mussa-Ivaldi 1994: practice builds an internal model)
      noise_min: 0.3            # N, neuromotor noise (assumption)
      noise_max: 1.0            # N (assumption)
      speed_min: 0.02           # m/s along the maze (assumption)
      speed_max: 0.04           # m/s (assumption)
      noise_bandwidth_hz: 5     # Hz (assumption)
      min_segment_time: 0.3     # s (assumption)
      circle_radius: 0.25       # m (assumption: circles in mid air, paper §7.3)
      circle_period: 4          # s per turn (2-4 s: docs/reproduce.md#fig-12-circles)
      circle_revolutions: 4     # turns per run (assumption)
      circle_spin: 1            # s to spin up and down (assumption)
      hold: 1                   # s at rest after a task (assumption)
  excitation:                   # identification runs (docs/identification.md#excitation)
    duration: 40                # s, the length of paper Fig. 2
    fade: 2                     # s (docs/identification.md#excitation)
    velocity_max: [0.6, 0.6, 0.3, 1.0]       # x, y 0.6 m/s (docs/identification.md#excitation); z, theta assumption
    acceleration_max: [1.5, 1.5, 1.0, 2.0]   # x, y 1.5 m/s²; z, theta assumption
    stroke_max: [1.0, 0.8, 0.2, 0.8]         # x 1.0, y 0.8 m; z, theta within the stroke
    kv: [50, 50, 12.5, 30]      # A·s/m, x, y 50; z, theta scaled to their drives
    kx: [250, 250, 62.5, 150]   # A/m, x, y 250; z, theta alike
    phase_seed: 2012            # fixed pseudo-random phases

hardware:                       # a real device for `iadctl run --device hw` (docs/devices.md); here
                                #   the emulators on loopback; --sensor and --drives override
  sensor: "netft://127.0.0.1:49152"    # `iadctl emulate netft --port 49152`; a Net F/T: its IP
  drives: "cia402+udp://127.0.0.1:5000"  # `iadctl emulate drives --port 5000`; or cia402+socketcan://can0
  counts_per_force: 1000000     # the emulator's; a Net F/T's own are on its calibration page (cfgcpf)
  counts_per_torque: 1000000    #   (cfgcpt)
  sensor_rate: 1000             # Hz: the RDT output rate (comrdtrate; the emulator's --rate)
  sensor_axes: [fx, fy, fz, tz] # x, y, z, theta from the sensor's Fx, Fy, Fz, Tz
  sensor_signs: 1               # the sensor's axes point along the device's
  sensor_angle: 0               # rad: mounted square to the gantry
  nodes: [1, 2, 3, 4]           # CANopen node ids of the x, y, z, theta drives
  drive_mode: cst               # the current as target torque (csv: v_d as target velocity)
  counts_per_unit: 100000       # encoder counts per m (rad): 10 µm
  rated_torque: 0               # 0x6076: K_f I_max of controller.drive (1500 N on x)
  bring_up_time: 2              # s for Operation enabled and the sensor's first record
  sample_time_jitter: 0.004     # s: a poll stamps what it reads: up to a period late, and the loop's
                                #   lateness (2 ms suffices on loopback: tests/device/hardware_run_test.cpp)
