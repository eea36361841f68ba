"""ship_controller's configuration: every parameter with its default, written once.

The node declares its ROS parameters from :class:`ControllerConfig`'s
defaults, ``config/ship_controller.yaml`` repeats them for users (a test
checks that they agree), and the law's parts take their defaults from here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from marine_common.configs import as_parameters
from marine_common.publisher_census import ForeignPublisherConfig


@dataclass(frozen=True)
class ControllerConfig(ForeignPublisherConfig):
    """Every parameter of the controller with its default, written once (paper Table 1 and section 4.1
    where the paper gives one). The node declares these; scripts and tests build controllers from them."""

    law: str = "rbfnn"  # rbfnn (paper) | pid (baseline)
    reference: str = "ellipse"  # ellipse | station_keeping | waypoints
    ellipse_semi_axes: tuple[float, float] = (3.0, 2.0)  # m: x_d = 3 sin(0.1 t), y_d = 2 cos(0.1 t)
    ellipse_rate: float = 0.1  # rad/s
    ellipse_center: tuple[float, float] = (0.0, 0.0)  # m, NED
    station_target: tuple[float, float, float] = (0.0, 0.0, 0.0)  # m, m, rad
    station_omega: float = 0.2  # rad/s
    waypoints: tuple[float, ...] = (2.0, 0.0, 0.0, 2.0, 2.0, 1.5708, 0.0, 2.0, 3.1416, 0.0, 0.0, -1.5708)
    waypoint_transit: float = 30.0  # s
    waypoint_hold: float = 10.0  # s
    hidden_nodes: int = 1000  # n (Table 1)
    sigma: float = 5.0  # Gaussian width (Table 1)
    seed: int = 0  # centers uniform in [-1, 1]^6
    input_scale: tuple[float, ...] = (1.0,) * 6  # X = [eta_c_ddot, eta_c_dot] / scale
    k_eta: tuple[float, float, float] = (0.25, 0.25, 0.25)  # K_eta = 0.25 I (section 4.1)
    k_c: tuple[float, float, float] = (15.0, 15.0, 15.0)  # K_c = 15 I
    gamma: float = 1.0  # Gamma = I (Table 1)
    k_omega: float = 0.02  # K_omega = 0.02 I
    anti_windup: bool = True  # zeta driven by the force the limits cut; needed by force_limits_enabled
    anti_windup_inertia: tuple[float, float, float] = (25.0, 25.0, 2.8)  # design m_hat (kg, kg, kg m^2), not M
    force_limits_enabled: bool = True
    force_limits: tuple[float, float, float] = (16.0, 15.0, 8.0)  # N, N, Nm: first guard before the allocator
    pid_kp: tuple[float, float, float] = (10.0, 10.0, 3.0)
    pid_ki: tuple[float, float, float] = (1.0, 1.0, 0.3)
    pid_kd: tuple[float, float, float] = (30.0, 30.0, 5.0)
    allocation_wait_timeout: float = 0.5  # wall s
    visualization_period: float = 1.0  # sim s between /visualization reference-path markers; 0: none
    visualization_horizon: float = 60.0  # sim s of reference path ahead drawn


DEFAULT_PARAMETERS: dict[str, Any] = as_parameters(ControllerConfig())  # the node's parameter values
