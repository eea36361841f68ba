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
(``load_window_s``) applied to every term: F(tau) - M F(nu_dot) - F(C nu + D nu).
F(nu_dot) is the derivative of F(nu), so the measured velocity is never
differentiated raw. The hull terms are the vessel file's model; a model
error appears in L as load. docs/consequence.md defines it with its limits.
"""

from __future__ import annotations

import math

import numpy as np

from marine_common.vessel import Vessel
from marine_sim.dynamics import HullModel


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

    def _motion_terms(self, nu: np.ndarray) -> np.ndarray:
        return (self.hull.coriolis(nu) + self.hull.damping(nu)) @ nu

    def update(self, t_s: float, tau: np.ndarray, nu: np.ndarray) -> None:
        """One sample: the thrust ``tau`` (3,) (N, N, Nm) applied from ``t_s`` and the velocity ``nu``
        (3,) (m/s, m/s, rad/s) measured then. A sample not after the last is ignored."""
        if self._t0_s is None:
            self._t0_s = self._t_s = t_s
            self._tau, self._nu, self._hull_terms = tau.copy(), nu.copy(), self._motion_terms(nu)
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
        self._t_s = t_s

    @property
    def ready(self) -> bool:
        """One window of samples is in: before, the filter still remembers its first sample."""
        return self._t0_s is not None and self._t_s - self._t0_s >= self.window_s

    @property
    def load(self) -> np.ndarray:
        """L (3,) (N, N, Nm): the thrust that holds the environment now."""
        return self._tau - self.hull.mass_matrix @ self._accel - self._hull_terms
