"""Auxiliary anti-windup state driven by the attainable force.

The paper states that its controller takes the maximum attainable forces
into account but not how. When the thrusters give tau_a instead of the
commanded tau_c, the velocity error e_c of eq. (12) grows by what the missing
force Delta_tau = tau_a - tau_c would have done, and the weight law (20)
integrates that growth into the network: the weights wind up. From the error
dynamics M_eta e_c_dot = (f - f_hat) - (K_c + C_eta + D_eta) e_c - Delta_tau_eta,
the auxiliary system

    m_hat zeta_dot = -K_c zeta - J(psi) Delta_tau        (elementwise, m_hat nominal inertia)

tracks the part of e_c caused by the missing force, and the compensated error
e_c - zeta drives the weight law and the feedback instead of e_c. With
Delta_tau = 0 the state decays to zero and the paper's law is recovered.
``m_hat`` is a rough nominal inertia (kg, kg, kg m^2); the law is tolerant
to its error. The linear part is integrated exactly over each dt.
"""

from __future__ import annotations

import numpy as np

from marine_common.frames import body_to_earth


class AntiWindupState:
    """zeta (3,), earth frame [m/s, m/s, rad/s]."""

    def __init__(self, k_c: np.ndarray, inertia: np.ndarray) -> None:
        self.k_c = np.asarray(k_c, dtype=float)
        self.inertia = np.asarray(inertia, dtype=float)
        if self.k_c.shape != (3,) or self.inertia.shape != (3,):
            raise ValueError("anti-windup: K_c and inertia need 3 values each")
        if np.any(self.k_c <= 0.0) or np.any(self.inertia <= 0.0):
            raise ValueError("anti-windup: K_c and inertia must be positive")
        self.zeta = np.zeros(3)

    def reset(self) -> None:
        self.zeta = np.zeros(3)

    def update(self, dt: float, psi: float, delta_tau_body: np.ndarray) -> np.ndarray:
        """Advance over dt (s) with the force shortfall Delta_tau (body, N, N, Nm) applied at heading psi."""
        if dt <= 0.0:
            return self.zeta
        drive = body_to_earth(psi, delta_tau_body)
        decay = np.exp(-(self.k_c / self.inertia) * dt)
        # Exact solution of m zeta_dot = -K_c zeta - drive over dt with drive held constant.
        self.zeta = decay * self.zeta - (1.0 - decay) * drive / self.k_c
        if not np.all(np.isfinite(self.zeta)):
            self.zeta = np.zeros(3)
        return self.zeta


def box_limit(tau: np.ndarray, limits: np.ndarray | None) -> np.ndarray:
    """Clip [X, Y, N] elementwise to +/- limits (N, N, Nm); None: no limit."""
    if limits is None:
        return tau
    return np.clip(tau, -limits, limits)
