"""Rejoining a time-based reference after the pilot had the ship.

The reference eta_r(t) runs on whatever the ship did meanwhile. On the
switch back at t0 the law tracks eta_r(t) + o(t), with the offset o starting
at the ship's pose and earth-frame rate and dying out as a critically damped
second-order motion of bandwidth w (rad/s), tau = t - t0:

    o(tau) = (A + B tau) e^(-w tau),  A = eta(t0) - eta_r(t0),  B = o_dot(0) + w A

so that the reference asked for at the switch is where the ship is and
moving as it moves. The heading offset is taken the short way.
"""

from __future__ import annotations

import math

import numpy as np

from marine_common.frames import wrap_angle
from ship_controller.references import ReferenceSample

DONE_AFTER = 40.0  # bandwidths: e^-40 (1 + 40) is below 1e-15 of the offset


class Rejoin:
    def __init__(self, t0: float, eta: np.ndarray, eta_dot: np.ndarray, at_switch: ReferenceSample, omega: float):
        a = np.asarray(eta, dtype=float) - at_switch.eta
        a[2] = wrap_angle(a[2])
        self.t0, self.omega = float(t0), float(omega)
        self.a = a
        self.b = (np.asarray(eta_dot, dtype=float) - at_switch.eta_dot) + omega * a

    def done(self, t: float) -> bool:
        return (t - self.t0) * self.omega > DONE_AFTER

    def apply(self, t: float, sample: ReferenceSample) -> ReferenceSample:
        """``sample`` of the reference at ``t`` with the offset added."""
        w, tau = self.omega, max(0.0, t - self.t0)
        e = math.exp(-w * tau)
        lin = self.a + self.b * tau
        o = lin * e
        o_dot = (self.b - w * lin) * e
        o_ddot = (w * w * lin - 2.0 * w * self.b) * e
        return ReferenceSample(sample.eta + o, sample.eta_dot + o_dot, sample.eta_ddot + o_ddot)
