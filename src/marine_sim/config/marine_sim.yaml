# marine_sim parameters: the Cybership II plant of paper section 4.1, its disturbance and thrusters.
# Written by scripts/write_parameter_files.py from marine_sim.config.SimConfig: edit it there.
/**:
  ros__parameters:
    # Vessel description YAML; empty: marine_common's Cybership II
    vessel_file: ""
    # Integration step (s), fixed-step RK4
    dt: 0.01
    # lockstep or realtime
    mode: "lockstep"
    # realtime mode: sim seconds per wall second
    real_time_factor: 1.0
    # Start stepping at once; false: wait for ~/start
    autostart: true
    # Stop stepping at this sim time (s); 0: run until stopped
    duration: 0.0
    # lockstep: wall seconds to wait for the answer to a step
    lockstep_timeout: 2.0
    # lockstep: wall seconds to wait per step after a missed answer, until answers return
    lockstep_degraded_timeout: 0.01
    # Sim seconds after which a command is stale: zero thrust
    command_timeout: 0.5
    # eta0 = [x, y, psi] (m, m, rad), NED
    initial_pose: [0.0, 0.0, 1.0471975511965976]
    # nu0 = [u, v, r] (m/s, m/s, rad/s)
    initial_velocity: [0.0, 0.0, 0.0]
    # paper (section 4.1), none or constant
    disturbance: "paper"
    # Constant Delta [X, Y, N] (N, N, Nm)
    disturbance_constant: [0.0, 0.0, 0.0]
    # Thrusters follow their commands by the vessel file's dynamics (lag, force and turn rates);
    # false: at once, as in the paper
    actuator_dynamics: false
    # Ocean current: none (the paper), constant, gauss_markov or ramp (current.py)
    current: "none"
    # Current speed (m/s); gauss_markov: its mean; ramp: its final speed
    current_speed: 0.0
    # Direction the water flows toward (rad from north, clockwise); gauss_markov: its mean
    current_direction: 0.0
    # gauss_markov: speed std deviation (m/s)
    current_speed_sigma: 0.0
    # gauss_markov: direction std deviation (rad)
    current_direction_sigma: 0.0
    # gauss_markov: correlation time (s)
    current_time_constant: 300.0
    # gauss_markov: random seed
    current_seed: 0
    # ramp: sim time the current starts to build (s)
    current_ramp_start: 0.0
    # ramp: time from still water to current_speed (s)
    current_ramp_duration: 60.0
    # Wind: full-scale 1-hour mean at 10 m (m/s), Froude-scaled to the vessel (sea.py); 0: no wind
    wind_speed: 0.0
    # Wind: where it comes from (deg from north, clockwise)
    wind_direction: 0.0
    # Wind gusts: npd (ISO 19901-1's spectrum, wind.py) or none
    wind_gust: "npd"
    # Wind gusts: random seed
    wind_seed: 0
    # Waves: full-scale significant height (m), Froude-scaled (sea.py); 0: no waves
    waves_hs: 0.0
    # Waves: full-scale JONSWAP peak period (s)
    waves_tp: 8.0
    # Waves: JONSWAP peak enhancement (1-7)
    waves_gamma: 3.3
    # Waves: where they come from (deg from north, clockwise)
    waves_direction: 0.0
    # Waves: random seed of the phases
    waves_seed: 0
    # Wind and waves build linearly from nothing over this model-scale time (s); 0: at full strength
    # at once
    sea_ramp_duration: 0.0
    # Waves: newman (mean and slowly varying drift, Newman's approximation) or mean (its mean only)
    waves_drift: "newman"
    # Sim seconds between snapshots of the loop on /snapshot/NODE for the consequence analysis
    # (docs/consequence.md); 0: none
    snapshot_period_s: 0.0
    # Sim seconds between /visualization markers (hull, thrust arrows); 0: none
    visualization_period: 0.5
    # Thruster faults 'T THRUSTER FAULT [ARGS]' separated by ';': stuck_zero, stuck_at FORCE_N
    # ANGLE_DEG, reduced FACTOR, recover; applied when sim time reaches T (a past T: at the next
    # step). Setting it replaces the pending events
    fault_events: ""
    # A publisher the topic registry does not know on a topic this node takes: stop (the
    # orchestrator ends the run) or warn (the run goes on, its results marked contaminated)
    foreign_publisher_policy: "stop"
    # Node names allowed to publish the topics this node takes besides the graph's (a joystick, a DP
    # operator station)
    foreign_publisher_allow: []
