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
    # Wall s to hold odometry for the previous step's allocation status
    allocation_wait_timeout: 0.5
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
