"""ship_controller's configuration: every parameter with its default, written once.

Each field is a ``param``: its default and its description. The node
declares its ROS parameters from them, ``config/ship_controller.yaml`` is
written from them (``scripts/write_parameter_files.py``; a test checks it),
and the law's parts take their defaults from here.
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.configs import param
from marine_common.publisher_census import ForeignPublisherConfig


@dataclass(frozen=True)
class ControllerConfig(ForeignPublisherConfig):
    """ship_controller parameters: paper Table 1 and section 4.1 defaults where the paper gives one.

    The node declares these; scripts and tests build controllers from them."""

    law: str = param("rbfnn", "rbfnn (paper) or pid (baseline)")
    reference: str = param("ellipse", "ellipse, station_keeping or waypoints", part="reference")
    ellipse_semi_axes: tuple[float, float] = param(
        (3.0, 2.0), "[a_x, a_y] (m): x_d = a_x sin(w t), y_d = a_y cos(w t)", part="reference"
    )
    ellipse_rate: float = param(0.1, "w (rad/s)", part="reference")
    ellipse_center: tuple[float, float] = param((0.0, 0.0), "[x, y] (m), NED", part="reference")
    station_target: tuple[float, float, float] = param((0.0, 0.0, 0.0), "[x, y, psi] (m, m, rad)", part="reference")
    station_omega: float = param(0.2, "Reference-model bandwidth (rad/s)", part="reference")
    waypoints: tuple[float, ...] = param(
        (2.0, 0.0, 0.0, 2.0, 2.0, 1.5708, 0.0, 2.0, 3.1416, 0.0, 0.0, -1.5708),
        "Flat list of [x, y, psi] triples (m, m, rad)",
        part="reference",
    )
    waypoint_transit: float = param(30.0, "Time per transit (s)", part="reference")
    waypoint_hold: float = param(10.0, "Hold time at each waypoint (s)", part="reference")
    hidden_nodes: int = param(1000, "n, hidden nodes (Table 1)", part="network")
    sigma: float = param(5.0, "Gaussian width (Table 1)", part="network")
    seed: int = param(0, "Seed of the centers drawn in [-1, 1]^6", part="network")
    input_scale: tuple[float, ...] = param(
        (1.0,) * 6, "Normalization of X = [eta_c_ddot, eta_c_dot]: X_i / scale_i", part="network"
    )
    k_eta: tuple[float, float, float] = param(
        (0.25, 0.25, 0.25),
        "K_eta diagonal (1/s), eq. (10); the paper's 0.25 I (section 4.1)",
    )
    k_c: tuple[float, float, float] = param((15.0, 15.0, 15.0), "K_c diagonal, eq. (16)")
    gamma: float = param(1.0, "Gamma = gamma I_n, eq. (20)")
    k_omega: float = param(0.02, "K_omega = k_omega I_n, eq. (20)")
    anti_windup: bool = param(
        True,
        "Feed the force the thrust limits cut (the box and the allocator's limit_shortfall) into the "
        "anti-windup state (rbfnn) or conditional integration (pid); required when force_limits_enabled",
    )
    anti_windup_inertia: tuple[float, float, float] = param(
        (25.0, 25.0, 2.8),
        "Design parameter: nominal inertia m_hat of the anti-windup state (kg, kg, kg m^2); zeta follows a "
        "shortfall at rate K_c / m_hat. Not the ship's true M: +/-50 % changes the paper run's RMS by a few %",
    )
    force_limits_enabled: bool = param(
        True,
        "Clip tau to +/- force_limits before publishing; needs anti_windup true (refused otherwise)",
    )
    force_limits: tuple[float, float, float] = param(
        (16.0, 15.0, 8.0),
        "Attainable-force box [X, Y, N] (N, N, Nm): the first guard before the allocator",
    )
    pid_kp: tuple[float, float, float] = param((10.0, 10.0, 3.0), "PID proportional gains, body frame")
    pid_ki: tuple[float, float, float] = param((1.0, 1.0, 0.3), "PID integral gains, body frame")
    pid_kd: tuple[float, float, float] = param((30.0, 30.0, 5.0), "PID derivative gains, body frame")
    run_mode: str = param(
        "lockstep",
        "lockstep or realtime, as the plant's mode: how a pilot message is timed (lockstep: the sim time "
        "of the last measurement; realtime: that plus the wall time since it came)",
    )
    pilot_events: str = param(
        "",
        "The scripted pilot: 'T mode NAME; T command SURGE SWAY YAW; ...' at sim times T (s), commands body "
        "frame FRD in [-1, 1] (pilot_events.py)",
    )
    pilot_timeout_s: float = param(
        1.5, "Dead man (s): with no pilot command for this long, the pilot's part goes to zero"
    )
    pilot_ramp_per_s: float = param(2.0, "The pilot's part moves at most this many full deflections per second")
    pilot_max_rate_hz: float = param(100.0, "Pilot messages closer than 1 / this (wall s) to the last are refused")
    jog_speed_m_s: float = param(0.05, "auto_position: setpoint speed at full deflection (m/s), body frame")
    jog_yaw_rate_deg_s: float = param(2.0, "auto_position: setpoint yaw rate at full deflection (deg/s)")
    position_ref_omega: float = param(0.5, "auto_position reference model bandwidth (rad/s), setpoint_model.py")
    position_ref_speed_m_s: float = param(0.1, "auto_position reference model speed limit (m/s)")
    position_ref_yaw_rate_deg_s: float = param(5.0, "auto_position reference model yaw-rate limit (deg/s)")
    position_ref_accel_m_s2: float = param(0.05, "auto_position reference model acceleration limit (m/s^2)")
    position_ref_yaw_accel_deg_s2: float = param(2.0, "auto_position reference model yaw acceleration limit (deg/s^2)")
    rejoin_omega: float = param(0.2, "Back to auto_track: bandwidth (rad/s) at which the reference is rejoined")
    switch_window_s: float = param(1.0, "A switch's step change is bounded by the largest one in this window (s)")
    switch_growth: tuple[float, float, float] = param(
        (2.0, 2.0, 1.0),
        "After a switch, the gap to the new mode's command shrinks by a step bound growing at this rate "
        "(N/s^2, N/s^2, Nm/s^2), bumpless.py",
    )
    allocation_wait_timeout: float = param(0.5, "Wall s to hold odometry for the previous step's allocation status")
    snapshot_period_s: float = param(
        0.0,
        "Sim seconds between snapshots of the loop on /snapshot/NODE for the consequence analysis "
        "(docs/consequence.md); 0: none",
    )
    visualization_period: float = param(
        1.0,
        "Sim seconds between /visualization markers of the reference path; 0: none",
    )
    visualization_horizon: float = param(60.0, "Sim seconds of reference path drawn")
