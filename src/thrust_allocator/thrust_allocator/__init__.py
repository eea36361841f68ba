"""The QP thrust allocator of paper section 3 (eqs. (30)-(38), Table 3).

Pure core (no rclpy): ``qp_problem`` (eq. (38) per region combination),
``solvers`` (OSQP, DAQP, pseudo-inverse behind one interface), ``allocator``
(all combinations, the cheapest wins, fallbacks); the paper's angle/force
output is ``marine_common.polar``. The node: ``allocator_node``.
"""
