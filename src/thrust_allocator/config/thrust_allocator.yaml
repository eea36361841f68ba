# thrust_allocator parameters: paper section 4.2 defaults.
/**:
  ros__parameters:
    vessel_file: ""               # empty: marine_common's config/vessels/cybership2.yaml
    solver: osqp                  # osqp | daqp | pinv (unconstrained baseline)
    p_diag: [1.0]                 # P = p I sized from the vessel (I6 on Cybership II), or 2h values
    q_diag: [100.0, 100.0, 1000.0]             # Q = diag(100, 100, 1000)
    beta: 1.0
    switching_penalty: 0.0        # the paper has none
    search: bounded               # bounded (default) | enumerate (the paper) | branch_and_bound: the same optimum
    osqp_eps_abs: 1.0e-4
    osqp_eps_rel: 1.0e-4
    osqp_max_iter: 4000
    osqp_polishing: true
    fault_detection: false        # take out a thruster that does not deliver, seen in /applied_wrench
    fault_detection_threshold: 0.05  # N: pair error that counts
    fault_detection_steps: 10     # consecutive steps that declare it
    delivery_gap_threshold: 0.05  # N (Nm): |applied - planned| above it is a step not delivered
    delivery_gap_time_constants: 3.0  # a gap may last this many of the slowest thruster's time constants
    delivery_gap_min_steps: 10    # and always this many steps; longer: an alarm on /diagnostics
    clock_wait: 0.1               # wall s a /tau ahead of its step's /clock waits for that tick
    thruster_events: ""           # announced "T THRUSTER failed | derated FACTOR | ok; ..."
    actuator_dynamics: false      # true: the vessel file's thruster dynamics (as the plant's)
    rate_limits: true             # with them: plan forces within reach of the actual ones
    dt: 0.01                      # s, one allocation step (the plant's)
    # A publisher the topic registry does not know on a topic this node takes (docs/usage.md):
    foreign_publisher_policy: stop  # stop (the orchestrator ends the run) | warn (goes on, marked contaminated)
    foreign_publisher_allow: []     # node names allowed as a second source, e.g. [joystick]
