"""Ship controller: the adaptive RBF-network backstepping law of paper section 2.

Pure core (no rclpy): ``rbf_network`` (eqs. (1)-(2), (20)), ``backstepping``
(eqs. (10)-(16)), ``anti_windup`` (awareness of the thrust limits), ``pid``
(baseline), ``references`` (ellipse, station keeping, waypoints),
``controller`` (reference + law + timing, built from parameters). The node:
``controller_node``.
"""
