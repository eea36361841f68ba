# ship_controller parameters: paper Table 1 and section 4.1 defaults where the paper gives one.
# Written by scripts/write_parameter_files.py from ship_controller.config.ControllerConfig: edit it there.
/**:
  ros__parameters:
    # rbfnn (paper) or pid (baseline)
    law: "rbfnn"
    # ellipse, station_keeping or waypoints
    reference: "ellipse"
    # [a_x, a_y] (m): x_d = a_x sin(w t), y_d = a_y cos(w t)
    ellipse_semi_axes: [3.0, 2.0]
    # w (rad/s)
    ellipse_rate: 0.1
    # [x, y] (m), NED
    ellipse_center: [0.0, 0.0]
    # [x, y, psi] (m, m, rad)
    station_target: [0.0, 0.0, 0.0]
    # Reference-model bandwidth (rad/s)
    station_omega: 0.2
    # Flat list of [x, y, psi] triples (m, m, rad)
    waypoints: [2.0, 0.0, 0.0, 2.0, 2.0, 1.5708, 0.0, 2.0, 3.1416, 0.0, 0.0, -1.5708]
    # Time per transit (s)
    waypoint_transit: 30.0
    # Hold time at each waypoint (s)
    waypoint_hold: 10.0
    # n, hidden nodes (Table 1)
    hidden_nodes: 1000
    # Gaussian width (Table 1)
    sigma: 5.0
    # Seed of the centers drawn in [-1, 1]^6
    seed: 0
    # Normalization of X = [eta_c_ddot, eta_c_dot]: X_i / scale_i
    input_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    # K_eta diagonal (1/s), eq. (10); the paper's 0.25 I (section 4.1)
    k_eta: [0.25, 0.25, 0.25]
    # K_c diagonal, eq. (16)
    k_c: [15.0, 15.0, 15.0]
    # Gamma = gamma I_n, eq. (20)
    gamma: 1.0
    # K_omega = k_omega I_n, eq. (20)
    k_omega: 0.02
    # Feed the force the thrust limits cut (the box and the allocator's limit_shortfall) into the
    # anti-windup state (rbfnn) or conditional integration (pid); required when force_limits_enabled
    anti_windup: true
    # Design parameter: nominal inertia m_hat of the anti-windup state (kg, kg, kg m^2); zeta
    # follows a shortfall at rate K_c / m_hat. Not the ship's true M: +/-50 % changes the paper
    # run's RMS by a few %
    anti_windup_inertia: [25.0, 25.0, 2.8]
    # Clip tau to +/- force_limits before publishing; needs anti_windup true (refused otherwise)
    force_limits_enabled: true
    # Attainable-force box [X, Y, N] (N, N, Nm): the first guard before the allocator
    force_limits: [16.0, 15.0, 8.0]
    # PID proportional gains, body frame
    pid_kp: [10.0, 10.0, 3.0]
    # PID integral gains, body frame
    pid_ki: [1.0, 1.0, 0.3]
    # PID derivative gains, body frame
    pid_kd: [30.0, 30.0, 5.0]
    # lockstep or realtime, as the plant's mode: how a pilot message is timed (lockstep: the sim
    # time of the last measurement; realtime: that plus the wall time since it came)
    run_mode: "lockstep"
    # The scripted pilot: 'T mode NAME; T command SURGE SWAY YAW; ...' at sim times T (s), commands
    # body frame FRD in [-1, 1] (pilot_events.py)
    pilot_events: ""
    # Dead man (s): with no pilot command for this long, the pilot's part goes to zero
    pilot_timeout_s: 1.5
    # The pilot's part moves at most this many full deflections per second
    pilot_ramp_per_s: 2.0
    # Pilot messages closer than 1 / this (wall s) to the last are refused
    pilot_max_rate_hz: 100.0
    # auto_position: setpoint speed at full deflection (m/s), body frame
    jog_speed_m_s: 0.05
    # auto_position: setpoint yaw rate at full deflection (deg/s)
    jog_yaw_rate_deg_s: 2.0
    # auto_position reference model bandwidth (rad/s), setpoint_model.py
    position_ref_omega: 0.5
    # auto_position reference model speed limit (m/s)
    position_ref_speed_m_s: 0.1
    # auto_position reference model yaw-rate limit (deg/s)
    position_ref_yaw_rate_deg_s: 5.0
    # auto_position reference model acceleration limit (m/s^2)
    position_ref_accel_m_s2: 0.05
    # auto_position reference model yaw acceleration limit (deg/s^2)
    position_ref_yaw_accel_deg_s2: 2.0
    # Back to auto_track: bandwidth (rad/s) at which the reference is rejoined
    rejoin_omega: 0.2
    # A switch's step change is bounded by the largest one in this window (s)
    switch_window_s: 1.0
    # After a switch, the gap to the new mode's command shrinks by a step bound growing at this rate
    # (N/s^2, N/s^2, Nm/s^2), bumpless.py
    switch_growth: [2.0, 2.0, 1.0]
    # Wall s to hold odometry for the previous step's allocation status
    allocation_wait_timeout: 0.5
    # Sim seconds between snapshots of the loop on /snapshot/NODE for the consequence analysis
    # (docs/consequence.md); 0: none
    snapshot_period_s: 0.0
    # Sim seconds between /visualization markers of the reference path; 0: none
    visualization_period: 1.0
    # Sim seconds of reference path drawn
    visualization_horizon: 60.0
    # A publisher the topic registry does not know on a topic this node takes: stop (the
    # orchestrator ends the run) or warn (the run goes on, its results marked contaminated)
    foreign_publisher_policy: "stop"
    # Node names allowed to publish the topics this node takes besides the graph's (a joystick, a DP
    # operator station)
    foreign_publisher_allow: []
