"""Reference trajectories eta_d(t) with their first two derivatives.

All poses are [x, y, psi] in the earth frame NED (m, m, rad); rates in m/s,
rad/s and m/s^2, rad/s^2. Headings are continuous (not wrapped): the
controller wraps the heading error. Every reference is analytic in t, so a
sample at any t is the same whatever was sampled before.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_common.finite import all_finite
from marine_common.frames import wrap_angle
from ship_controller.config import ControllerConfig


@dataclass(frozen=True)
class ReferenceSample:
    eta: np.ndarray  # (3,) [m, m, rad]
    eta_dot: np.ndarray  # (3,) [m/s, m/s, rad/s]
    eta_ddot: np.ndarray  # (3,) [m/s^2, m/s^2, rad/s^2]


class EllipseReference:
    """The ellipse of paper section 4.1 with the heading along the tangent.

        x_d = a_x sin(w t) + x_c,   y_d = a_y cos(w t) + y_c,
        psi_d = atan2(y_d_dot, x_d_dot)

    (a_x = 3 m, a_y = 2 m, w = 0.1 rad/s in the paper). psi_d is kept
    continuous in closed form: with phi = w t, the tangent angle is
    -(phi + atan2((a_y - a_x) sin phi cos phi, a_x cos^2 phi + a_y sin^2 phi)).
    """

    needs_start = False

    def __init__(
        self,
        a_x: float = ControllerConfig.ellipse_semi_axes[0],
        a_y: float = ControllerConfig.ellipse_semi_axes[1],
        omega: float = ControllerConfig.ellipse_rate,
        center: tuple = ControllerConfig.ellipse_center,
    ) -> None:
        if not (a_x > 0.0 and a_y > 0.0 and omega > 0.0):
            raise ValueError("ellipse: semi-axes and angular rate must be positive")
        self.a_x, self.a_y, self.omega = float(a_x), float(a_y), float(omega)
        self.center = (float(center[0]), float(center[1]))

    def sample(self, t: float) -> ReferenceSample:
        a, b, w = self.a_x, self.a_y, self.omega
        phi = w * t
        s, c = math.sin(phi), math.cos(phi)
        x, y = a * s + self.center[0], b * c + self.center[1]
        xd, yd = a * w * c, -b * w * s
        xdd, ydd = -a * w * w * s, -b * w * w * c
        xddd, yddd = -a * w**3 * c, b * w**3 * s
        psi = -(phi + math.atan2((b - a) * s * c, a * c * c + b * s * s))
        # psi = atan2(yd, xd): psi_dot = (xd ydd - yd xdd) / (xd^2 + yd^2), and its derivative.
        num, den = xd * ydd - yd * xdd, xd * xd + yd * yd
        num_dot = xd * yddd - yd * xddd
        den_dot = 2.0 * (xd * xdd + yd * ydd)
        psi_dot = num / den
        psi_ddot = (num_dot * den - num * den_dot) / (den * den)
        return ReferenceSample(np.array([x, y, psi]), np.array([xd, yd, psi_dot]), np.array([xdd, ydd, psi_ddot]))


def _third_order_step(omega: float, tau: float) -> tuple[float, float, float]:
    """Unit step response of (w / (s + w))^3 and its two derivatives at time tau >= 0."""
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    wt = omega * tau
    e = math.exp(-wt)
    return 1.0 - e * (1.0 + wt + 0.5 * wt * wt), omega * e * 0.5 * wt * wt, omega * omega * e * (wt - 0.5 * wt * wt)


class StationKeepingReference:
    """Station keeping at a target pose through a smooth reference model.

    The reference moves from the start pose (the first measured pose, unless
    given) to the target as the step response of a critically damped
    third-order filter (w / (s + w))^3, so eta_d, eta_d_dot and eta_d_ddot are
    continuous: no step in the reference. The heading turns the short way.
    """

    def __init__(
        self, target: np.ndarray, omega: float = ControllerConfig.station_omega, start: np.ndarray | None = None
    ) -> None:
        target = np.asarray(target, dtype=float)
        if target.shape != (3,) or not all_finite(target):
            raise ValueError("station keeping: target must be 3 finite numbers [x, y, psi]")
        if not omega > 0.0:
            raise ValueError("station keeping: omega must be positive")
        self.target, self.omega = target, float(omega)
        self.start_pose: np.ndarray | None = None
        self.t0 = 0.0
        if start is not None:
            self.start(0.0, np.asarray(start, dtype=float))

    @property
    def needs_start(self) -> bool:
        return self.start_pose is None

    def start(self, t0: float, eta: np.ndarray) -> None:
        self.t0 = float(t0)
        self.start_pose = np.array(eta, dtype=float)
        self._delta = self.target - self.start_pose
        self._delta[2] = wrap_angle(self._delta[2])

    def sample(self, t: float) -> ReferenceSample:
        if self.start_pose is None:
            raise RuntimeError("station keeping: start() not called")
        s, sd, sdd = _third_order_step(self.omega, t - self.t0)
        return ReferenceSample(self.start_pose + s * self._delta, sd * self._delta, sdd * self._delta)


class WaypointReference:
    """A sequence of poses, each reached in ``transit_s`` and held for ``hold_s``.

    Each transit follows the minimum-jerk profile s = 10 tau^3 - 15 tau^4 +
    6 tau^5 (zero velocity and acceleration at both ends), heading the short
    way. The first transit starts from the first measured pose. A DP box test
    is four corners of a square with their headings.
    """

    def __init__(self, waypoints: np.ndarray, transit_s: float = 30.0, hold_s: float = 10.0) -> None:
        waypoints = np.asarray(waypoints, dtype=float)
        if waypoints.ndim != 2 or waypoints.shape[1] != 3 or waypoints.shape[0] < 1:
            raise ValueError("waypoints: need a list of [x, y, psi] triples")
        if not all_finite(waypoints):
            raise ValueError("waypoints: non-finite value")
        if not (transit_s > 0.0 and hold_s >= 0.0):
            raise ValueError("waypoints: transit time must be > 0 and hold time >= 0")
        self.waypoints, self.transit_s, self.hold_s = waypoints, float(transit_s), float(hold_s)
        self.start_pose: np.ndarray | None = None
        self.t0 = 0.0

    @property
    def needs_start(self) -> bool:
        return self.start_pose is None

    def start(self, t0: float, eta: np.ndarray) -> None:
        self.t0 = float(t0)
        poses = [np.array(eta, dtype=float)]
        for wp in self.waypoints:
            nxt = wp.copy()
            # Continuous heading: each target heading taken the short way from the last.
            nxt[2] = poses[-1][2] + wrap_angle(wp[2] - poses[-1][2])
            poses.append(nxt)
        self.start_pose = poses[0]
        self._poses = np.array(poses)

    def sample(self, t: float) -> ReferenceSample:
        if self.start_pose is None:
            raise RuntimeError("waypoints: start() not called")
        period = self.transit_s + self.hold_s
        elapsed = max(0.0, t - self.t0)
        leg = min(int(elapsed // period), len(self.waypoints) - 1)
        into = elapsed - leg * period
        a, b = self._poses[leg], self._poses[leg + 1]
        tau = min(into / self.transit_s, 1.0)
        s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau * tau)
        if tau < 1.0:
            sd = 30.0 * tau * tau * (1.0 - tau) ** 2 / self.transit_s
            sdd = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / self.transit_s**2
        else:
            sd = sdd = 0.0
        delta = b - a
        return ReferenceSample(a + s * delta, sd * delta, sdd * delta)


Reference = EllipseReference | StationKeepingReference | WaypointReference
