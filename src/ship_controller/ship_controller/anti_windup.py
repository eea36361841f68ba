"""Auxiliary anti-windup state driven by the force the thrust limits take away.

The paper states that its controller takes the maximum attainable forces
into account but not how. When the limits let the thrusters give tau_a
instead of the law's tau_c, the velocity error e_c of eq. (12) grows by what
the missing force Delta_tau = tau_a - tau_c would have done, and the weight law (20)
integrates that growth into the network: the weights wind up. From the error
dynamics M_eta e_c_dot = (f - f_hat) - (K_c + C_eta + D_eta) e_c - Delta_tau_eta,
the auxiliary system

    m_hat zeta_dot = -K_c zeta - J(psi) Delta_tau        (elementwise, m_hat nominal inertia)

tracks the part of e_c caused by the missing force, and the compensated error
e_c - zeta drives the weight law and the feedback instead of e_c. With
Delta_tau = 0 the state decays to zero and the paper's law is recovered.
``m_hat`` is a design parameter, a rough nominal inertia (kg, kg, kg m^2),
not the ship's M: it sets how fast zeta follows a shortfall (rate
K_c / m_hat). The law is tolerant to its error: +/-50 % changes the paper
run's 30-60 s RMS by at most 7 % (marine_bringup's
``test_anti_windup_closed_loop.py``). The linear part is integrated
exactly over each dt.

Delta_tau must hold only what the limits cause (``limit_delta_tau``): the
force box of the controller plus the allocator's limit-caused shortfall.
The allocator's slack from its finite weight Q (about 0.5 % of tau with the
paper's weights) is not a saturation; fed into zeta it never lets zeta
decay, and the weight law, trained on e_c - zeta, cannot learn the tracking
error away (3 mm RMS on the paper run against 0.42 mm).
"""

from __future__ import annotations

import math

import numpy as np

from marine_common.finite import all_finite


class AntiWindupState:
    """zeta (3,), earth frame [m/s, m/s, rad/s]."""

    def __init__(self, k_c: np.ndarray, inertia: np.ndarray) -> None:
        self.zeta = (0.0, 0.0, 0.0)
        self.retune(k_c, inertia)

    def retune(self, k_c: np.ndarray, inertia: np.ndarray) -> None:
        """New K_c (the law's, which owns it) and nominal inertia m_hat (3,); zeta carries on."""
        k_c, inertia = np.asarray(k_c, dtype=float), np.asarray(inertia, dtype=float)
        if k_c.shape != (3,) or inertia.shape != (3,):
            raise ValueError("anti-windup: K_c and inertia need 3 values each")
        if np.any(k_c <= 0.0) or np.any(inertia <= 0.0):
            raise ValueError("anti-windup: K_c and inertia must be positive")
        self.inertia = inertia
        self._rate = tuple(float(k / m) for k, m in zip(k_c, inertia, strict=True))
        self._inv_k = tuple(1.0 / float(k) for k in k_c)

    def reset(self) -> None:
        self.zeta = (0.0, 0.0, 0.0)

    def update(self, dt: float, psi: float, delta_tau_body: tuple[float, float, float]) -> tuple[float, float, float]:
        """Advance over dt (s) with the force shortfall Delta_tau (body, N, N, Nm) applied at heading psi."""
        if dt <= 0.0:
            return self.zeta
        c, s = math.cos(psi), math.sin(psi)
        dx, dy, dn = float(delta_tau_body[0]), float(delta_tau_body[1]), float(delta_tau_body[2])
        d0, d1, d2 = c * dx - s * dy, s * dx + c * dy, dn  # J(psi) Delta_tau
        # Exact solution of m zeta_dot = -K_c zeta - drive over dt with the drive held constant.
        (r0, r1, r2), (k0, k1, k2), (z0, z1, z2) = self._rate, self._inv_k, self.zeta
        e0, e1, e2 = math.exp(-r0 * dt), math.exp(-r1 * dt), math.exp(-r2 * dt)
        zeta = (e0 * z0 - (1.0 - e0) * d0 * k0, e1 * z1 - (1.0 - e1) * d1 * k1, e2 * z2 - (1.0 - e2) * d2 * k2)
        # Each component on its own: a sum of large finite values could overflow and reset a valid state.
        self.zeta = zeta if all_finite(zeta) else (0.0, 0.0, 0.0)
        return self.zeta


def limit_delta_tau(
    tau_raw: tuple[float, float, float], limits: np.ndarray | None, limit_shortfall: np.ndarray | None
) -> tuple[float, float, float]:
    """Delta_tau (body, N, N, Nm) for the law's request ``tau_raw``: the box's cut plus the allocator's
    limit-caused shortfall (None: not known, the box's cut alone)."""
    b0, b1, b2 = box_limit(tau_raw, limits)
    d0, d1, d2 = b0 - tau_raw[0], b1 - tau_raw[1], b2 - tau_raw[2]
    if limit_shortfall is None:
        return d0, d1, d2
    return d0 + float(limit_shortfall[0]), d1 + float(limit_shortfall[1]), d2 + float(limit_shortfall[2])


def box_limit(tau, limits: np.ndarray | None):
    """Clip [X, Y, N] elementwise to +/- limits (N, N, Nm); None: no limit. Returns a tuple."""
    t0, t1, t2 = float(tau[0]), float(tau[1]), float(tau[2])
    if limits is None:
        return t0, t1, t2
    l0, l1, l2 = float(limits[0]), float(limits[1]), float(limits[2])
    return min(max(t0, -l0), l0), min(max(t1, -l1), l1), min(max(t2, -l2), l2)
