"""Shared pieces of the marine control graph.

Pure modules (numpy only, no rclpy): ``frames`` (NED/FRD kinematics helpers),
``vessel`` (the one vessel description read by the plant and the allocator),
``thrust_regions`` (thrust-region geometry, paper section 3.2) and
``thruster_geometry`` (configuration matrix, paper eq. (30)).

``marine_common.ros`` holds the node-side helpers (executor, parameters,
message conversion); it is the only part that imports rclpy.
"""
