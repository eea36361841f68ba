"""The sea's loads beyond the paper's Delta(t): full-scale wind and waves, Froude-scaled to the vessel.

A scenario gives the sea as it is known, at full scale: the wind's 1-hour
mean speed at 10 m (m/s), where it comes from and its gusts (``wind.py``);
the waves' Hs (m), Tp (s), gamma and where they come from (``waves.py``).
The plant's vessel is at scale lambda (its file's ``scale``): at model time t
the sea is the full-scale one at time t sqrt(lambda); the wind's speed is
divided by sqrt(lambda) and the waves' amplitudes by lambda
(``marine_common/froude.py``). The loads come from the vessel file's wind
areas (``marine_common/wind_load.py``) and waterline
(``marine_common/wave_drift.py``). They are taken at the start of each plant
step and held over it, as the current is. A ramp may build them from nothing
(a sea that rises rather than strikes at t = 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_common.froude import FroudeScale
from marine_common.vessel import Vessel
from marine_sim.config import SimConfig
from marine_sim.waves import JonswapSea
from marine_sim.wind import NpdGust, check_mean

GUSTS = ("npd", "none")
DRIFTS = ("newman", "mean")  # the waves' drift: mean and slowly varying, or the mean alone


@dataclass(frozen=True)
class WindSpec:
    speed_m_s: float  # full-scale 1-hour mean at 10 m
    from_deg: float  # where it comes from: degrees from north, clockwise
    gust: str = SimConfig.wind_gust  # GUSTS
    seed: int = SimConfig.wind_seed


@dataclass(frozen=True)
class WaveSpec:
    hs_m: float  # full-scale significant wave height
    tp_s: float  # full-scale peak period
    gamma: float = SimConfig.waves_gamma  # JONSWAP peak enhancement
    from_deg: float = SimConfig.waves_direction  # where they come from: degrees from north, clockwise
    seed: int = SimConfig.waves_seed
    drift: str = SimConfig.waves_drift  # DRIFTS


def _check_direction(what: str, deg: float) -> float:
    if not math.isfinite(deg):
        raise ValueError(f"{what}: direction must be finite, got {deg}")
    return math.radians(deg)


class SeaLoads:
    """``load(t_s, psi_rad, nu)``: the body-frame load [X N, Y N, N Nm] (3,) of the sea at model time."""

    def __init__(
        self, vessel: Vessel, wind: WindSpec | None = None, waves: WaveSpec | None = None, ramp_s: float = 0.0
    ) -> None:
        """``ramp_s``: model-scale seconds over which the loads build linearly from nothing (0: none)."""
        if not (math.isfinite(ramp_s) and ramp_s >= 0.0):
            raise ValueError(f"sea: ramp must be >= 0 s, got {ramp_s}")
        self.ramp_s = float(ramp_s)
        self.froude = FroudeScale(vessel.scale)
        self.wind, self.waves = wind, waves
        self._gust = self._sea = None
        if wind is not None:
            if vessel.wind is None:
                raise ValueError(
                    f"wind: the vessel file of {vessel.name!r} has no 'wind' section (areas and coefficients)"
                )
            check_mean(wind.speed_m_s)
            self._wind_from = _check_direction("wind", wind.from_deg)
            if wind.gust not in GUSTS:
                raise ValueError(f"wind: unknown gust {wind.gust!r} ({', '.join(GUSTS)})")
            self.area = vessel.wind
            self._gust = NpdGust(wind.speed_m_s, wind.seed) if wind.gust == "npd" else None
        if waves is not None:
            if vessel.waterline is None:
                raise ValueError(f"waves: the vessel file of {vessel.name!r} has no 'waterline' polygon")
            if waves.drift not in DRIFTS:
                raise ValueError(f"waves: unknown drift {waves.drift!r} ({', '.join(DRIFTS)})")
            self._toward = _check_direction("waves", waves.from_deg) + math.pi
            self.waterline = vessel.waterline
            self._sea = JonswapSea(waves.hs_m, waves.tp_s, waves.gamma, waves.seed)

    def wind_speed_m_s(self, t_s: float) -> float:
        """The wind's speed at model time ``t_s``, at the vessel's scale (m/s; never negative)."""
        if self.wind is None:
            return 0.0
        full = self.wind.speed_m_s
        if self._gust is not None:
            full += self._gust(self.froude.full_time_s(t_s))
        return self.froude.speed_m_s(max(full, 0.0))

    def wave_envelope_m2(self, t_s: float) -> float:
        """|envelope|^2 of the waves at model time ``t_s``, at the vessel's scale (m^2)."""
        if self._sea is None:
            return 0.0
        if self.waves.drift == "mean":  # the squared envelope's mean: sum of a_i^2 (= Hs^2 / 8)
            return self.froude.length_m(math.sqrt(float(np.sum(self._sea.amplitude_m**2)))) ** 2
        return self.froude.length_m(abs(self._sea.envelope(self.froude.full_time_s(t_s)))) ** 2

    def load(self, t_s: float, psi_rad: float, nu: np.ndarray) -> np.ndarray:
        out = np.zeros(3)
        strength = min(t_s / self.ramp_s, 1.0) if self.ramp_s > 0.0 else 1.0
        if self.wind is not None:
            out += self.area.load(psi_rad, nu, self.wind_speed_m_s(t_s), self._wind_from)
        if self._sea is not None:
            # the waves' direction in the body frame: theirs over the earth less the heading
            out += self.waterline.drift_coefficients(self._toward - psi_rad) * self.wave_envelope_m2(t_s)
        return strength * out
