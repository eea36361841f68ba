# marine_sim parameters (see `ros2 param describe /marine_sim <name>`).
/**:
  ros__parameters:
    vessel_file: ""               # empty: marine_common's config/vessels/cybership2.yaml
    dt: 0.01                      # s, RK4 step
    mode: lockstep                # lockstep | realtime
    real_time_factor: 1.0         # realtime mode only
    autostart: true               # false: wait for ~/start (the orchestrator does this)
    duration: 0.0                 # s of sim time; 0: run until stopped
    lockstep_timeout: 2.0         # wall s to wait for the answer to a step
    lockstep_degraded_timeout: 0.01  # wall s per step after a missed answer
    command_timeout: 0.5          # sim s; older commands give zero thrust
    initial_pose: [0.0, 0.0, 1.0471975511965976]   # eta0 = [0, 0, pi/3] (paper section 4.1)
    initial_velocity: [0.0, 0.0, 0.0]
    disturbance: paper            # paper | none | constant
    disturbance_constant: [0.0, 0.0, 0.0]           # N, N, Nm (disturbance: constant)
    actuator_dynamics: false      # true: the vessel file's thruster dynamics (the paper has none)
    current: none                 # none (the paper) | constant | gauss_markov
    current_speed: 0.0            # m/s (gauss_markov: mean)
    current_direction: 0.0        # rad the water flows toward, from north clockwise
    current_speed_sigma: 0.0      # m/s (gauss_markov)
    current_direction_sigma: 0.0  # rad (gauss_markov)
    current_time_constant: 300.0  # s (gauss_markov)
    current_seed: 0               # (gauss_markov)
    visualization_period: 0.5     # sim s between /visualization markers; 0: none
    fault_events: ""              # "T THRUSTER FAULT [ARGS]; ..." (stuck_zero | stuck_at F_N ANGLE_DEG | reduced FACTOR | recover)
    # A publisher the topic registry does not know on a topic this node takes (docs/usage.md):
    foreign_publisher_policy: stop  # stop (the orchestrator ends the run) | warn (goes on, marked contaminated)
    foreign_publisher_allow: []     # node names allowed as a second source, e.g. [joystick]
