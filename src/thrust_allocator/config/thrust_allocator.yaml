# thrust_allocator parameters: paper section 4.2 defaults.
# Written by scripts/write_parameter_files.py from thrust_allocator.config.AllocatorConfig: edit it there.
/**:
  ros__parameters:
    # Vessel description YAML; empty: marine_common's Cybership II
    vessel_file: ""
    # osqp, daqp or pinv (unconstrained baseline)
    solver: "osqp"
    # P diagonal, eq. (38): one value p (P = p I, sized from the vessel: the paper's P = I6 on
    # Cybership II) or one per force component (2h)
    p_diag: [1.0]
    # Q diagonal, eq. (38): slack weights [X, Y, N]
    q_diag: [100.0, 100.0, 1000.0]
    # beta, eq. (38): weight of the largest force
    beta: 1.0
    # Cost added to a combination other than the previous one
    switching_penalty: 0.0
    # Combination search: bounded (enumeration pruned by dual bounds, usually one QP), enumerate
    # (one QP per combination, the paper) or branch_and_bound (convex-hull relaxation); all give the
    # same optimum
    search: "bounded"
    # OSQP absolute tolerance
    osqp_eps_abs: 0.0001
    # OSQP relative tolerance
    osqp_eps_rel: 0.0001
    # OSQP iteration cap
    osqp_max_iter: 4000
    # OSQP solution polishing
    osqp_polishing: true
    # Take out, without being told, a thruster whose delivered force (from /applied_wrench) differs
    # from its command by more than fault_detection_threshold on fault_detection_steps steps in a
    # row. The command is compared with what the allocator predicts the thruster gives
    # (actuator_dynamics)
    fault_detection: false
    # Pair error (N) that counts as not delivered
    fault_detection_threshold: 0.05
    # Consecutive steps that declare a fault
    fault_detection_steps: 10
    # Largest component (N, Nm) of |applied - planned| wrench above which a step counts as not
    # delivered
    delivery_gap_threshold: 0.05
    # How many of the slowest thruster's time constants a gap may last before it is an alarm
    delivery_gap_time_constants: 3.0
    # Steps a gap may always last before it is an alarm
    delivery_gap_min_steps: 10
    # Wall seconds a /tau that arrived before its step's /clock (possible across hosts) waits for
    # that tick before it is answered at the current sim time
    clock_wait: 0.1
    # Announced thruster states 'T THRUSTER failed|derated FACTOR|ok' separated by ';', taken when
    # sim time reaches T (a past T: at the next /tau); the next QPs are formed without a failed
    # thruster and with a derated one's region scaled. Setting it replaces the pending events
    thruster_events: ""
    # The thrusters follow their setpoints by the vessel file's dynamics (as the plant's
    # actuator_dynamics): their actual forces are predicted
    actuator_dynamics: false
    # With actuator_dynamics: each step, plan forces the thrusters can reach from their actual ones
    # (lag, force and turn rates); false: the paper's QP
    rate_limits: true
    # One allocation step (s): the plant's step
    dt: 0.01
    # Sim seconds between snapshots of the loop on /snapshot/NODE for the consequence analysis
    # (docs/consequence.md); 0: none
    snapshot_period_s: 0.0
    # A publisher the topic registry does not know on a topic this node takes: stop (the
    # orchestrator ends the run) or warn (the run goes on, its results marked contaminated)
    foreign_publisher_policy: "stop"
    # Node names allowed to publish the topics this node takes besides the graph's (a joystick, a DP
    # operator station)
    foreign_publisher_allow: []
