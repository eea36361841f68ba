# recorder parameters: every topic of the graph into an MCAP bag.
/**:
  ros__parameters:
    output: ""                    # bag directory to create (must not exist); the orchestrator sets it
    topics:                       # topic:type entries to record (the topic registry's)
      - /clock:rosgraph_msgs/msg/Clock
      - /odom:nav_msgs/msg/Odometry
      - /applied_wrench:geometry_msgs/msg/WrenchStamped
      - /tau:geometry_msgs/msg/Wrench
      - /controller_state:marine_msgs/msg/ControllerState
      - /allocation_status:marine_msgs/msg/AllocationStatus
      - /thruster_setpoints:marine_msgs/msg/ThrusterSetpoints
      - /thruster_states:marine_msgs/msg/ThrusterStates
      - /allocation_capacity:marine_msgs/msg/AllocationCapacity
      - /diagnostics:diagnostic_msgs/msg/DiagnosticArray
      - /visualization:visualization_msgs/msg/MarkerArray
    progress_period: 1.0          # wall s between progress lines on stdout
    drain_time: 0.1               # wall s without messages that end the drain at shutdown
    queue_depth: 10000            # subscription history depth (messages per topic)
    reserve_bytes: 16777216       # bytes kept free on the bag's disk: below them recording stops, the bag closed
    space_check_period: 0.1       # wall s between checks of the free space
    ballast_bytes: 4194304        # of the reserve, held in a file beside the bag, let go to close it on a failed write
