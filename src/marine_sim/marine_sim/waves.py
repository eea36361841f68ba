"""Waves for the drift: a long-crested JONSWAP sea, as harmonics with seeded random phases.

The spectrum (DNV-RP-C205, section 3.5.5; Hasselmann et al. 1973), full scale:

    S(w) = A_g 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (w / wp)^-4) g^exp(-(w - wp)^2 / (2 s^2 wp^2))   [m^2 s/rad]

with wp = 2 pi / Tp, s = 0.07 (w <= wp) or 0.09, and A_g = 1 - 0.287 ln(g)
so that Hs stays 4 sqrt(m0). The standard gives it for 1 <= gamma <= 7.

The sea is ``WAVE_COMPONENTS`` harmonics over 0.3 wp .. 5 wp (all but a
negligible part of the energy), one in each equal band at a frequency drawn
inside it, amplitude a_i = sqrt(2 S(w_i) dw_i), phase from the seed. The
plant needs only the complex amplitude of the sea's envelope, whose squared
modulus times the hull's drift coefficients is the drift load, mean and
slowly varying (``marine_common/wave_drift.py``). First-order wave-frequency
motion is not modelled: the low-frequency model takes the drift alone.
"""

from __future__ import annotations

import math

import numpy as np

WAVE_COMPONENTS = 300
BAND = (0.3, 5.0)  # of wp
GAMMA_RANGE = (1.0, 7.0)
HS_MAX_M = 20.0  # full scale: beyond any sea a DP vessel works in


def jonswap(w_rad_s: np.ndarray, hs_m: float, tp_s: float, gamma: float) -> np.ndarray:
    """JONSWAP S(w) (m^2 s/rad) at ``w_rad_s`` (DNV-RP-C205 3.5.5)."""
    w = np.asarray(w_rad_s, dtype=float)
    wp = 2.0 * math.pi / tp_s
    sigma = np.where(w <= wp, 0.07, 0.09)
    pm = 5.0 / 16.0 * hs_m**2 * wp**4 * w**-5.0 * np.exp(-1.25 * (w / wp) ** -4.0)
    return (1.0 - 0.287 * math.log(gamma)) * pm * gamma ** np.exp(-((w - wp) ** 2) / (2.0 * sigma**2 * wp**2))


def check_sea(hs_m: float, tp_s: float, gamma: float) -> None:
    """ValueError naming what is wrong with a sea state (full scale)."""
    if not (math.isfinite(hs_m) and 0.0 <= hs_m <= HS_MAX_M):
        raise ValueError(f"waves: Hs must be 0-{HS_MAX_M:g} m full scale, got {hs_m}")
    if not (math.isfinite(tp_s) and tp_s > 0.0):
        raise ValueError(f"waves: Tp must be a positive number of seconds, got {tp_s}")
    if not (math.isfinite(gamma) and GAMMA_RANGE[0] <= gamma <= GAMMA_RANGE[1]):
        raise ValueError(f"waves: gamma must be {GAMMA_RANGE[0]:g}-{GAMMA_RANGE[1]:g} (JONSWAP's range), got {gamma}")


class JonswapSea:
    """A long-crested sea, full scale: ``elevation(t)`` (m) and ``envelope(t)`` (complex, m)."""

    def __init__(self, hs_m: float, tp_s: float, gamma: float, seed: int, components: int = WAVE_COMPONENTS) -> None:
        check_sea(hs_m, tp_s, gamma)
        rng = np.random.default_rng(seed)
        wp = 2.0 * math.pi / tp_s
        edges = np.linspace(BAND[0] * wp, BAND[1] * wp, components + 1)
        self.w_rad_s = edges[:-1] + rng.random(components) * np.diff(edges)
        self.phase_rad = rng.uniform(0.0, 2.0 * math.pi, components)
        self.amplitude_m = np.sqrt(2.0 * jonswap(self.w_rad_s, hs_m, tp_s, gamma) * np.diff(edges))

    def elevation(self, t_s: float) -> float:
        """zeta(t) (m) at the hull's position, full-scale time ``t_s``."""
        return float(np.dot(self.amplitude_m, np.cos(self.w_rad_s * t_s + self.phase_rad)))

    def envelope(self, t_s: float) -> complex:
        """sum a_i exp(i (w_i t + e_i)) (m): its squared modulus drives the drift."""
        return complex(np.dot(self.amplitude_m, np.exp(1j * (self.w_rad_s * t_s + self.phase_rad))))
