"""An isolated in-process ROS graph for node tests and benchmarks."""
