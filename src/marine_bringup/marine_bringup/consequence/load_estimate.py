"""The environmental load the thrusters hold now, estimated from their thrust and the motion.

The hull obeys M nu_dot + C(nu) nu + D(nu) nu = tau + tau_env (paper eq. (3)
with every environmental force in tau_env, the current's included). The
thrust that holds the environment is then

    L = -tau_env = tau - (M nu_dot + C(nu) nu + D(nu) nu)     (N, N, Nm, body frame FRD)

with tau the wrench the thrusters applied (/applied_wrench), not the
controller's command: the two differ by the allocation's slack and the
thrusters' lag, and a command the thrusters do not give holds nothing
(measured in station keeping in a 0.1 m/s current: the command 3.2 % above
what held the ship).

estimated through one first-order low-pass filter F of time constant T
(``load_window_s``) applied to every term: L1 = F(tau) - M F(nu_dot) - F(C nu + D nu).
F(nu_dot) is the derivative of F(nu), so the measured velocity is never
differentiated raw. The hull terms are the vessel file's model; a model
error appears in L as load. docs/consequence.md defines it with its limits.

A first-order filter lags a load that builds: by T times its rate. So L1
is filtered once more, L2 = F(L1), and the load and its rate are Brown's
double exponential smoothing (R. G. Brown, Smoothing, Forecasting and
Prediction, 1963), without lag on a ramp:

    L = 2 L1 - L2,    L_dot = (L1 - L2) / T     (N/s, N/s, Nm/s)

The analysis answers for the load's path over the next ``lead`` seconds
(``LoadPath``): along its trend from L to L + lead L_dot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_common.vessel import Vessel
from marine_sim.dynamics import HullModel


@dataclass(frozen=True)
class LoadPath:
    """The load now and along its trend for ``lead_s``: the segment from ``now`` to ``ahead``."""

    now: np.ndarray  # (3,) L (N, N, Nm)
    rate: np.ndarray  # (3,) L_dot (N/s, N/s, Nm/s)
    lead_s: float  # s the trend is followed

    @property
    def still(self) -> bool:
        """The path is one point: no lead or no trend."""
        return self.lead_s == 0.0 or not self.rate.any()

    @property
    def ahead(self) -> np.ndarray:
        """(3,) the load at the path's end (N, N, Nm)."""
        return self.now + self.lead_s * self.rate

    def at(self, after_s: float) -> np.ndarray:
        """(3,) the load ``after_s`` from now: on the trend for ``lead_s``, then held (N, N, Nm)."""
        return self.now + min(max(after_s, 0.0), self.lead_s) * self.rate

    @classmethod
    def held(cls, load: np.ndarray) -> LoadPath:
        """A load held as it is (no trend)."""
        load = np.asarray(load, dtype=float)
        return cls(load, np.zeros(3), 0.0)


class LoadEstimate:
    """L of the module docstring, updated once per controller step."""

    def __init__(self, vessel: Vessel, window_s: float) -> None:
        if not (math.isfinite(window_s) and window_s > 0.0):
            raise ValueError(f"load window must be a positive time (s), got {window_s}")
        self.hull = HullModel(vessel.rigid_body)
        self.window_s = window_s
        self._t0_s: float | None = None
        self._t_s = 0.0
        self._tau = np.zeros(3)
        self._nu = np.zeros(3)
        self._hull_terms = np.zeros(3)
        self._accel = np.zeros(3)
        self._twice = np.zeros(3)  # L2: the once-filtered load filtered again

    def _motion_terms(self, nu: np.ndarray) -> np.ndarray:
        return (self.hull.coriolis(nu) + self.hull.damping(nu)) @ nu

    def update(self, t_s: float, tau: np.ndarray, nu: np.ndarray) -> None:
        """One sample: the thrust ``tau`` (3,) (N, N, Nm) applied from ``t_s`` and the velocity ``nu``
        (3,) (m/s, m/s, rad/s) measured then. A sample not after the last is ignored."""
        if self._t0_s is None:
            self._t0_s = self._t_s = t_s
            self._tau, self._nu, self._hull_terms = tau.copy(), nu.copy(), self._motion_terms(nu)
            self._twice = self._once
            return
        dt = t_s - self._t_s
        if dt <= 0.0:
            return
        alpha = -math.expm1(-dt / self.window_s)  # the exact discretization of the first-order filter
        nu_f = self._nu + alpha * (nu - self._nu)
        self._accel = (nu_f - self._nu) / dt  # F(nu_dot): the filtered velocity's derivative
        self._nu = nu_f
        self._tau = self._tau + alpha * (tau - self._tau)
        self._hull_terms = self._hull_terms + alpha * (self._motion_terms(nu) - self._hull_terms)
        self._twice = self._twice + alpha * (self._once - self._twice)
        self._t_s = t_s

    @property
    def ready(self) -> bool:
        """Two windows of samples are in: before, the filters still remember their first sample."""
        return self._t0_s is not None and self._t_s - self._t0_s >= 2.0 * self.window_s

    @property
    def _once(self) -> np.ndarray:
        """L1 (3,) (N, N, Nm): the load through one filter."""
        return self._tau - self.hull.mass_matrix @ self._accel - self._hull_terms

    @property
    def load(self) -> np.ndarray:
        """L (3,) (N, N, Nm): the thrust that holds the environment now."""
        return 2.0 * self._once - self._twice

    @property
    def rate(self) -> np.ndarray:
        """L_dot (3,) (N/s, N/s, Nm/s): how fast the load builds."""
        return (self._once - self._twice) / self.window_s

    def path(self, lead_s: float) -> LoadPath:
        """The load now and on its trend for ``lead_s`` (s)."""
        return LoadPath(self.load.copy(), self.rate.copy(), lead_s)
