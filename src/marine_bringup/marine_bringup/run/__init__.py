"""Running a graph: the orchestrator and what it uses (domain lock, run folder, processes,
readiness, monitoring, preflight), and the compute-only loop without ROS.
"""
