# ship_controller parameters: paper Table 1 and section 4.1 defaults.
/**:
  ros__parameters:
    law: rbfnn                    # rbfnn (paper) | pid (baseline)
    reference: ellipse            # ellipse | station_keeping | waypoints
    ellipse_semi_axes: [3.0, 2.0] # m: x_d = 3 sin(0.1 t), y_d = 2 cos(0.1 t)
    ellipse_rate: 0.1             # rad/s
    ellipse_center: [0.0, 0.0]    # m
    station_target: [0.0, 0.0, 0.0]
    station_omega: 0.2            # rad/s
    waypoints: [2.0, 0.0, 0.0,  2.0, 2.0, 1.5708,  0.0, 2.0, 3.1416,  0.0, 0.0, -1.5708]
    waypoint_transit: 30.0        # s
    waypoint_hold: 10.0           # s
    hidden_nodes: 1000            # n (Table 1)
    sigma: 5.0                    # Gaussian width (Table 1)
    seed: 0                       # centers uniform in [-1, 1]^6
    input_scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]   # X = [eta_c_ddot, eta_c_dot] / scale
    k_eta: [0.25, 0.25, 0.25]     # K_eta = 0.25 I (section 4.1)
    k_c: [15.0, 15.0, 15.0]       # K_c = 15 I
    gamma: 1.0                    # Gamma = I (Table 1)
    k_omega: 0.02                 # K_omega = 0.02 I
    # Anti-windup: zeta is driven by the force the limits cut (the box below plus the allocator's
    # limit_shortfall). force_limits_enabled true needs anti_windup true (refused otherwise).
    anti_windup: true
    anti_windup_inertia: [25.0, 25.0, 2.8]   # design parameter m_hat (kg, kg, kg m^2), not the ship's M
    force_limits_enabled: true
    force_limits: [16.0, 15.0, 8.0]          # N, N, Nm: first guard before the allocator
    pid_kp: [10.0, 10.0, 3.0]
    pid_ki: [1.0, 1.0, 0.3]
    pid_kd: [30.0, 30.0, 5.0]
    allocation_wait_timeout: 0.5  # wall s
    visualization_period: 1.0     # sim s between /visualization reference-path markers; 0: none
    visualization_horizon: 60.0   # sim s of reference path ahead drawn
    # A publisher the topic registry does not know on a topic this node takes (docs/usage.md):
    foreign_publisher_policy: stop  # stop (the orchestrator ends the run) | warn (goes on, marked contaminated)
    foreign_publisher_allow: []     # node names allowed as a second source, e.g. [joystick]
