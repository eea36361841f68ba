# live_view parameters: a Foxglove WebSocket server of the running graph (docs/usage.md, "Live view").
/**:
  ros__parameters:
    host: 127.0.0.1               # address the server binds to (loopback: this machine only)
    port: 8765                    # TCP port (Foxglove's default); 0: any free port
    topics:                       # topic:type entries to serve (the topic registry's)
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
    vessel_file: ""               # vessel description drawn; "" the default vessel (the orchestrator sets the run's)
    view_rate_hz: 25.0            # wall Hz of the vessel's transforms and scene, and of the sending
    reader_depth: 200             # messages a per-step topic's reader holds between two sends; beyond, the oldest are lost
    message_backlog: 1024         # messages queued per client; a slow client loses the oldest
