"""Mean wave drift on a wall-sided hull in short waves, over the vessel file's waterline polygon.

The formula: Faltinsen (1990), Sea Loads on Ships and Offshore Structures,
section 5.3, the mean drift force on a wall-sided body in short waves. Each
piece dl of the waterline that the waves reach (its outward normal n against
the direction k the waves travel, k . n < 0) feels

    dF = 1/2 rho g zeta_a^2 sin^2(a) (-n) dl,   sin^2(a) = (k . n)^2

with a the angle between the waves' direction and the waterline: a wall
across the waves (a = 90 deg) reflects them all, one along them nothing.
Summed over the polygon, with the yaw moment x dF_y - y dF_x, this gives the
drift coefficients D = F / zeta_a^2 of the hull: [N/m^2, N/m^2, Nm/m^2].
They do not depend on the wave period. In a long-crested irregular sea the
mean is then D Hs^2 / 8 (sum of a_i^2 = 2 m0 = Hs^2 / 8), and Newman's
approximation of the slowly varying part, exact for a D that does not
depend on the frequency, is D |sum a_i exp(i w_i t + e_i)|^2: the squared
envelope of the waves (``marine_sim/waves.py``).

The short-wave limit over-predicts the drift of waves longer than the beam
(most of the reflection is lost): it is the conservative end, and is said so
wherever a result uses it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

RHO_WATER_KG_M3 = 1025.0  # sea water
G_M_S2 = 9.81


@dataclass(frozen=True)
class Waterline:
    """A closed waterline polygon (n, 2) [x forward, y starboard] (m) about the CG, n >= 3, either
    orientation (the vessel file's ``waterline``)."""

    points_m: np.ndarray

    def __post_init__(self) -> None:
        p = np.asarray(self.points_m, dtype=float)
        if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 3 or not np.all(np.isfinite(p)):
            raise ValueError(f"waterline: expected at least 3 finite [x, y] points, got shape {p.shape}")
        if abs(_signed_area(p)) < 1e-12:
            raise ValueError("waterline: the polygon encloses no area")
        object.__setattr__(self, "points_m", p)

    def drift_coefficients(self, beta_rad: float) -> np.ndarray:
        """D = [X, Y, N] / zeta_a^2 (N/m^2, N/m^2, Nm/m^2), body frame, of regular waves travelling
        toward ``beta_rad`` in the body frame (0: toward the bow, pi/2: toward starboard)."""
        p = self.points_m
        if _signed_area(p) < 0.0:  # make it counter-clockwise in the (x, y) plane
            p = p[::-1]
        q = np.roll(p, -1, axis=0)
        edge = q - p
        length = np.hypot(edge[:, 0], edge[:, 1])
        n_out = np.column_stack([edge[:, 1], -edge[:, 0]]) / length[:, None]  # outward for counter-clockwise
        k = np.array([math.cos(beta_rad), math.sin(beta_rad)])
        kn = n_out @ k
        lit = kn < 0.0
        weight = 0.5 * RHO_WATER_KG_M3 * G_M_S2 * kn**2 * length * lit
        force = -(n_out * weight[:, None])  # along the inward normal of each lit piece
        mid = 0.5 * (p + q)
        yaw = mid[:, 0] * force[:, 1] - mid[:, 1] * force[:, 0]
        return np.array([force[:, 0].sum(), force[:, 1].sum(), yaw.sum()])


def _signed_area(p: np.ndarray) -> float:
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
