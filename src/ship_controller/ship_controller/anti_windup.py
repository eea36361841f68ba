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

import math

import numpy as np


class AntiWindupState:
    """zeta (3,), earth frame [m/s, m/s, rad/s]."""

    def __init__(self, k_c: np.ndarray, inertia: np.ndarray) -> None:
        self.k_c = np.asarray(k_c, dtype=float)
        self.inertia = np.asarray(inertia, dtype=float)
        if self.k_c.shape != (3,) or self.inertia.shape != (3,):
            raise ValueError("anti-windup: K_c and inertia need 3 values each")
        if np.any(self.k_c <= 0.0) or np.any(self.inertia <= 0.0):
            raise ValueError("anti-windup: K_c and inertia must be positive")
        self._rate = tuple(float(k / m) for k, m in zip(self.k_c, self.inertia, strict=True))
        self._inv_k = tuple(1.0 / float(k) for k in self.k_c)
        self.zeta = (0.0, 0.0, 0.0)

    def reset(self) -> None:
        self.zeta = (0.0, 0.0, 0.0)

    def update(self, dt: float, psi: float, delta_tau_body: tuple[float, float, float]) -> tuple[float, float, float]:
        """Advance over dt (s) with the force shortfall Delta_tau (body, N, N, Nm) applied at heading psi."""
        if dt <= 0.0:
            return self.zeta
        c, s = math.cos(psi), math.sin(psi)
        dx, dy, dn = (float(d) for d in delta_tau_body)
        drive = (c * dx - s * dy, s * dx + c * dy, dn)  # J(psi) Delta_tau
        # Exact solution of m zeta_dot = -K_c zeta - drive over dt with drive held constant.
        zeta = []
        for z, rate, inv_k, d in zip(self.zeta, self._rate, self._inv_k, drive, strict=True):
            decay = math.exp(-rate * dt)
            zeta.append(decay * z - (1.0 - decay) * d * inv_k)
        self.zeta = tuple(zeta) if all(math.isfinite(z) for z in zeta) else (0.0, 0.0, 0.0)
        return self.zeta


def box_limit(tau, limits: np.ndarray | None):
    """Clip [X, Y, N] elementwise to +/- limits (N, N, Nm); None: no limit. Returns a tuple."""
    if limits is None:
        return (float(tau[0]), float(tau[1]), float(tau[2]))
    return tuple(min(max(float(t), -float(lim)), float(lim)) for t, lim in zip(tau, limits, strict=True))
