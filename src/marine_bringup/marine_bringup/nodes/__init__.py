"""The package's ROS nodes: the MCAP recorder (and its configuration) and the composition
container.
"""
