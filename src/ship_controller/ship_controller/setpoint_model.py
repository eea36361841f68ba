"""auto_position's setpoint, jogged by the pilot, and the reference model the law tracks.

The setpoint starts at the pose of the switch and moves with the jog
velocity, given in the body frame of the setpoint's heading (m/s, m/s,
rad/s). The reference [p, p_dot, p_ddot] follows it as a critically damped
second-order model with the setpoint's rate fed forward (no lag on a steady
jog), its acceleration and speed limited:

    p_ddot = sat_a(w^2 (s - p) + 2 w (s_dot - p_dot)),   |p_dot| <= v_max

(x and y limited together by their norm, the heading alone). It starts at
the ship's pose and earth-frame velocity, so a switch asks for no jump.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ship_controller.references import ReferenceSample


@dataclass(frozen=True)
class SetpointLimits:
    omega: float  # rad/s, the model's bandwidth
    speed_m_s: float
    yaw_rate_rad_s: float
    accel_m_s2: float
    yaw_accel_rad_s2: float


def _limit(vec: np.ndarray, planar: float, yaw: float) -> np.ndarray:
    """``vec`` (3,) with its [x, y] norm at most ``planar`` and |psi part| at most ``yaw``."""
    out = vec.copy()
    norm = math.hypot(out[0], out[1])
    if norm > planar:
        out[:2] *= planar / norm
    out[2] = min(max(out[2], -yaw), yaw)
    return out


class PositionSetpoint:
    """The setpoint s (3,) [m, m, rad] and the reference model's state, NED."""

    def __init__(self, eta: np.ndarray, eta_dot: np.ndarray, limits: SetpointLimits) -> None:
        self.limits = limits
        self.setpoint = np.array(eta, dtype=float)
        self.pos = np.array(eta, dtype=float)
        self.vel = np.array(eta_dot, dtype=float)

    def step(self, jog_body: np.ndarray, dt: float) -> ReferenceSample:
        """Move the setpoint by the jog (3,) [m/s, m/s, rad/s] over ``dt`` (s); the reference there."""
        lim = self.limits
        c, s = math.cos(self.setpoint[2]), math.sin(self.setpoint[2])
        rate = np.array([c * jog_body[0] - s * jog_body[1], s * jog_body[0] + c * jog_body[1], jog_body[2]])
        self.setpoint = self.setpoint + rate * dt
        w = lim.omega
        acc = _limit(
            w * w * (self.setpoint - self.pos) + 2.0 * w * (rate - self.vel), lim.accel_m_s2, lim.yaw_accel_rad_s2
        )
        self.vel = _limit(self.vel + acc * dt, lim.speed_m_s, lim.yaw_rate_rad_s)
        self.pos = self.pos + self.vel * dt
        return ReferenceSample(self.pos.copy(), self.vel.copy(), acc)
