"""Ocean current: its velocity in the earth frame (NED), held over each integration step.

* :class:`NoCurrent`: still water (the paper).
* :class:`ConstantCurrent`: a speed (m/s) toward a direction (rad from north,
  clockwise: NED).
* :class:`GaussMarkovCurrent`: speed and direction each a first-order
  Gauss-Markov process about its mean, x_dot = -(x - mean) / T + w, sampled
  exactly at the plant step: x_{k+1} = mean + (x_k - mean) a + sigma sqrt(1 - a^2) n_k,
  a = exp(-dt / T), n_k ~ N(0, 1) from a seeded generator, so that a run is
  repeatable and sigma is the stationary standard deviation.
* :class:`RampCurrent`: still water until a start time, then a speed that
  builds linearly to its final value over a duration, toward a fixed
  direction (a current that rises while the ship works).

The hull sees it through the relative velocity nu_r = nu - nu_c
(``dynamics.py``); the controller is not told.
"""

from __future__ import annotations

import math

import numpy as np

from marine_sim.config import SimConfig


class NoCurrent:
    name = "none"

    def velocity_ned(self) -> tuple[float, float]:
        """(north, east) velocity of the water (m/s) over the coming step."""
        return (0.0, 0.0)

    def advance(self, dt: float) -> None:
        """Move the current on by one step of ``dt`` (s)."""


class ConstantCurrent(NoCurrent):
    name = "constant"

    def __init__(self, speed_m_s: float, direction_rad: float) -> None:
        if not (math.isfinite(speed_m_s) and math.isfinite(direction_rad)) or speed_m_s < 0.0:
            raise ValueError(
                f"current: speed must be finite and >= 0, direction finite; got {speed_m_s}, {direction_rad}"
            )
        self.speed_m_s, self.direction_rad = float(speed_m_s), float(direction_rad)

    def velocity_ned(self) -> tuple[float, float]:
        return (self.speed_m_s * math.cos(self.direction_rad), self.speed_m_s * math.sin(self.direction_rad))


class GaussMarkovCurrent(ConstantCurrent):
    name = "gauss_markov"

    def __init__(
        self,
        speed_m_s: float,
        direction_rad: float,
        speed_sigma_m_s: float,
        direction_sigma_rad: float,
        time_constant_s: float,
        seed: int,
    ) -> None:
        super().__init__(speed_m_s, direction_rad)
        for name, value in (("speed sigma", speed_sigma_m_s), ("direction sigma", direction_sigma_rad)):
            if not math.isfinite(value) or value < 0.0:
                raise ValueError(f"current: {name} must be finite and >= 0, got {value}")
        if not math.isfinite(time_constant_s) or time_constant_s <= 0.0:
            raise ValueError(f"current: time constant must be finite and > 0, got {time_constant_s}")
        self.mean_speed_m_s, self.mean_direction_rad = self.speed_m_s, self.direction_rad
        self._sigma = (float(speed_sigma_m_s), float(direction_sigma_rad))
        self._tau = float(time_constant_s)
        self._rng = np.random.default_rng(seed)

    def advance(self, dt: float) -> None:
        a = math.exp(-dt / self._tau)
        spread = math.sqrt(1.0 - a * a)
        n_speed, n_direction = self._rng.standard_normal(2)
        speed = self.mean_speed_m_s + (self.speed_m_s - self.mean_speed_m_s) * a + self._sigma[0] * spread * n_speed
        self.speed_m_s = max(speed, 0.0)  # a speed, not a signed velocity
        self.direction_rad = (
            self.mean_direction_rad
            + (self.direction_rad - self.mean_direction_rad) * a
            + self._sigma[1] * spread * n_direction
        )


class RampCurrent(ConstantCurrent):
    name = "ramp"

    def __init__(self, speed_m_s: float, direction_rad: float, start_s: float, duration_s: float) -> None:
        super().__init__(speed_m_s, direction_rad)
        if not (math.isfinite(start_s) and start_s >= 0.0 and math.isfinite(duration_s) and duration_s > 0.0):
            raise ValueError(f"current: ramp start must be >= 0 and duration > 0 (s), got {start_s}, {duration_s}")
        self.final_speed_m_s, self._start_s, self._duration_s = self.speed_m_s, float(start_s), float(duration_s)
        self._t_s = 0.0
        self.speed_m_s = self._speed_at(0.0)

    def _speed_at(self, t_s: float) -> float:
        return self.final_speed_m_s * min(max((t_s - self._start_s) / self._duration_s, 0.0), 1.0)

    def advance(self, dt: float) -> None:
        self._t_s += dt
        self.speed_m_s = self._speed_at(self._t_s)


CURRENTS = ("none", "constant", "gauss_markov", "ramp")


def make_current(
    kind: str,
    speed_m_s: float = SimConfig.current_speed,
    direction_rad: float = SimConfig.current_direction,
    speed_sigma_m_s: float = SimConfig.current_speed_sigma,
    direction_sigma_rad: float = SimConfig.current_direction_sigma,
    time_constant_s: float = SimConfig.current_time_constant,
    seed: int = SimConfig.current_seed,
    ramp_start_s: float = SimConfig.current_ramp_start,
    ramp_duration_s: float = SimConfig.current_ramp_duration,
) -> NoCurrent:
    """A current of ``kind`` (one of :data:`CURRENTS`); raises ValueError with a reason."""
    if kind == "none":
        return NoCurrent()
    if kind == "constant":
        return ConstantCurrent(speed_m_s, direction_rad)
    if kind == "gauss_markov":
        return GaussMarkovCurrent(speed_m_s, direction_rad, speed_sigma_m_s, direction_sigma_rad, time_constant_s, seed)
    if kind == "ramp":
        return RampCurrent(speed_m_s, direction_rad, ramp_start_s, ramp_duration_s)
    raise ValueError(f"unknown current {kind!r} ({', '.join(CURRENTS)})")
