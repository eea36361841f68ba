# live_view parameters: a Foxglove WebSocket server of the graph's topics.
# Written by scripts/write_parameter_files.py from marine_operator.live_view.config.LiveViewConfig: edit it there.
/**:
  ros__parameters:
    # Address the WebSocket server binds to (loopback: this machine only)
    host: "127.0.0.1"
    # TCP port of the server (Foxglove's default; 0: any free port)
    port: 8765
    # topic:type entries to serve
    topics: ["/clock:rosgraph_msgs/msg/Clock", "/odom:nav_msgs/msg/Odometry", "/applied_wrench:geometry_msgs/msg/WrenchStamped", "/tau:geometry_msgs/msg/Wrench", "/controller_state:marine_msgs/msg/ControllerState", "/allocation_status:marine_msgs/msg/AllocationStatus", "/thruster_setpoints:marine_msgs/msg/ThrusterSetpoints", "/thruster_states:marine_msgs/msg/ThrusterStates", "/allocation_capacity:marine_msgs/msg/AllocationCapacity", "/pilot/command:geometry_msgs/msg/Twist", "/guidance:marine_msgs/msg/Guidance", "/consequence:marine_msgs/msg/ConsequenceAnalysis", "/diagnostics:diagnostic_msgs/msg/DiagnosticArray", "/visualization:visualization_msgs/msg/MarkerArray"]
    # Vessel description drawn ('' the default)
    vessel_file: ""
    # Wall Hz of the transforms, the scene and the sending
    view_rate_hz: 25.0
    # Messages a per-step topic's reader holds between two sends; beyond, the oldest are lost
    reader_depth: 200
    # Messages queued per client; a slow client loses the oldest
    message_backlog: 1024
    # Accept a pilot from Foxglove clients (--pilot): /pilot/command and the mode service, only for
    # the client that took command with pilot_token; loopback hosts only
    accept_pilot: false
    # TCP port of the console page's HTTP server, on host, with accept_pilot (0: any free port)
    console_port: 8766
    # The run's token a client gives /pilot/take_command (--pilot: the orchestrator's)
    pilot_token: ""
