"""Froude scaling between full scale and a model at scale lambda (the vessel file's ``scale``).

A model at 1:lambda in the same water and air, with the Froude number kept
(Newman, Marine Hydrodynamics, 1977, section 2.10; ITTC 7.5-02-07-03.1):

- lengths, wave heights: / lambda;
- speeds: / sqrt(lambda); times and wave periods: / sqrt(lambda);
  frequencies: * sqrt(lambda);
- areas: / lambda^2; masses and forces: / lambda^3; moments: / lambda^4.

Cybership II is a 1:70 model. Every full-scale environment is scaled here,
once: nothing else in the project divides by lambda.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class FroudeScale:
    scale: float  # lambda: full-scale length over model length (1.0: full scale itself)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.scale) and self.scale > 0.0):
            raise ValueError(f"scale must be a positive number (full-scale length / model length), got {self.scale}")

    def length_m(self, full_m: float) -> float:
        return full_m / self.scale

    def speed_m_s(self, full_m_s: float) -> float:
        return full_m_s / math.sqrt(self.scale)

    def time_s(self, full_s: float) -> float:
        return full_s / math.sqrt(self.scale)

    def frequency(self, full: float) -> float:
        """A frequency (Hz or rad/s) at model scale."""
        return full * math.sqrt(self.scale)

    def area_m2(self, full_m2: float) -> float:
        return full_m2 / self.scale**2

    def force_n(self, full_n: float) -> float:
        return full_n / self.scale**3

    def moment_nm(self, full_nm: float) -> float:
        return full_nm / self.scale**4

    def full_length_m(self, model_m: float) -> float:
        return model_m * self.scale

    def full_speed_m_s(self, model_m_s: float) -> float:
        return model_m_s * math.sqrt(self.scale)

    def full_time_s(self, model_s: float) -> float:
        return model_s * math.sqrt(self.scale)

    def full_force_n(self, model_n: float) -> float:
        return model_n * self.scale**3
