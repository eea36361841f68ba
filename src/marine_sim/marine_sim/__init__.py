"""Cybership II plant simulator: hull dynamics, disturbance, thrusters (paper section 4.1).

The pure core (no rclpy): ``dynamics``, ``disturbance``, ``integrator``,
``actuators``, ``plant``. The node: ``sim_node``.
"""
