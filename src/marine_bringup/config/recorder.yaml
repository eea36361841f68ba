# recorder parameters: every topic of the graph into an MCAP bag.
# Written by scripts/write_parameter_files.py from marine_bringup.nodes.recorder_config.RecorderConfig: edit it there.
/**:
  ros__parameters:
    # Bag directory to create (must not exist); required
    output: ""
    # topic:type entries to record
    topics: ["/clock:rosgraph_msgs/msg/Clock", "/odom:nav_msgs/msg/Odometry", "/applied_wrench:geometry_msgs/msg/WrenchStamped", "/tau:geometry_msgs/msg/Wrench", "/controller_state:marine_msgs/msg/ControllerState", "/allocation_status:marine_msgs/msg/AllocationStatus", "/thruster_setpoints:marine_msgs/msg/ThrusterSetpoints", "/thruster_states:marine_msgs/msg/ThrusterStates", "/allocation_capacity:marine_msgs/msg/AllocationCapacity", "/pilot/command:geometry_msgs/msg/Twist", "/guidance:marine_msgs/msg/Guidance", "/snapshot/marine_sim:marine_msgs/msg/LoopSnapshot", "/snapshot/ship_controller:marine_msgs/msg/LoopSnapshot", "/snapshot/thrust_allocator:marine_msgs/msg/LoopSnapshot", "/consequence:marine_msgs/msg/ConsequenceAnalysis", "/diagnostics:diagnostic_msgs/msg/DiagnosticArray", "/visualization:visualization_msgs/msg/MarkerArray"]
    # Wall seconds between progress lines
    progress_period: 1.0
    # Wall seconds without messages that end the drain at shutdown
    drain_time: 0.1
    # Subscription history depth (messages per topic)
    queue_depth: 10000
    # Bytes kept free on the bag's disk: below them recording stops while the bag can still be
    # closed (summary, index, metadata.yaml) and the run's report written
    reserve_bytes: 16777216
    # Wall seconds between free-space checks
    space_check_period: 0.1
    # Bytes of the reserve held in a file beside the bag from its start, let go to close it when a
    # write fails (a disk filled faster than the checks); 0: none (bag_disk.py)
    ballast_bytes: 4194304
