"""Wind: a mean speed and direction with gusts from the NPD spectrum.

Gusts. The NPD (Froya) spectrum of ISO 19901-1 (and DNV-RP-C205, 2.3.5) for
the along-wind speed at height z, from the 1-hour mean U0 at 10 m:

    S(f) = 320 (U0/10)^2 (z/10)^0.45 / (1 + fn^0.468)^(5 / (3 * 0.468))   [m^2/s^2/Hz]
    fn = 172 f (z/10)^(2/3) (U0/10)^(-0.75)                               [f in Hz]

Why NPD and not Harris or Davenport: it was fitted to wind over the sea
(Froya, off Norway), it is the one the offshore standards name for
station keeping, and it keeps energy at the low frequencies (below 0.01 Hz)
that move a moored or DP vessel, where Davenport's has almost none. The
gust is a sum of harmonics with random phases (a seeded generator), one in
each of ``GUST_COMPONENTS`` bands of equal width in log f, at a frequency
drawn inside its band so that the sum never repeats within a run.

The spectrum is full scale; the plant scales the gust's time and speed to
the vessel (``sea.py``, ``marine_common/froude.py``). The loads:
``marine_common/wind_load.py``.
"""

from __future__ import annotations

import math

import numpy as np

NPD_N = 0.468
GUST_COMPONENTS = 400
# Full scale: slower than an hour is the 1-hour mean's own change, not a gust; beyond 1 Hz the gusts
# move no ship.
GUST_BAND_HZ = (1.0 / 3600.0, 1.0)
NPD_MAX_MEAN_M_S = 40.0  # full scale: past Beaufort 12's 32.7 m/s, beyond any DP operation
REFERENCE_HEIGHT_M = 10.0


def check_mean(mean_m_s: float) -> None:
    """ValueError unless a full-scale mean wind is within the NPD spectrum's range."""
    if not (math.isfinite(mean_m_s) and 0.0 <= mean_m_s <= NPD_MAX_MEAN_M_S):
        raise ValueError(
            f"wind: mean speed must be 0-{NPD_MAX_MEAN_M_S:g} m/s full scale (the NPD spectrum's range), got {mean_m_s}"
        )


def npd_spectrum(f_hz: np.ndarray, mean_m_s: float, height_m: float = REFERENCE_HEIGHT_M) -> np.ndarray:
    """NPD spectrum S(f) (m^2/s^2/Hz) of the along-wind gust at ``height_m``, 1-hour mean
    ``mean_m_s`` at 10 m, both full scale (ISO 19901-1)."""
    u, z = mean_m_s / 10.0, height_m / 10.0
    fn = 172.0 * np.asarray(f_hz, dtype=float) * z ** (2.0 / 3.0) * u**-0.75
    return 320.0 * u**2 * z**0.45 / (1.0 + fn**NPD_N) ** (5.0 / (3.0 * NPD_N))


class NpdGust:
    """The along-wind gust u(t) (m/s), full scale, of a mean ``mean_m_s`` at 10 m: harmonics of the
    NPD spectrum with seeded random phases and frequencies (module docstring)."""

    def __init__(self, mean_m_s: float, seed: int, components: int = GUST_COMPONENTS) -> None:
        check_mean(mean_m_s)
        rng = np.random.default_rng(seed)
        edges = np.geomspace(*GUST_BAND_HZ, components + 1)
        self.f_hz = edges[:-1] + rng.random(components) * np.diff(edges)
        self.phase_rad = rng.uniform(0.0, 2.0 * math.pi, components)
        # Each harmonic carries its band's variance: a_i = sqrt(2 S(f_i) df_i).
        self.amplitude_m_s = (
            np.sqrt(2.0 * npd_spectrum(self.f_hz, mean_m_s) * np.diff(edges)) if mean_m_s > 0 else np.zeros(components)
        )
        self._omega = 2.0 * math.pi * self.f_hz

    def __call__(self, t_s: float) -> float:
        """u(t) (m/s) at full-scale time ``t_s``."""
        return float(np.dot(self.amplitude_m_s, np.cos(self._omega * t_s + self.phase_rad)))
