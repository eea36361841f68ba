"""Environmental disturbance Delta(t) in the body frame (paper eq. (3), section 4.1)."""

from __future__ import annotations

import math

import numpy as np

from marine_common.finite import all_finite


class PaperDisturbance:
    """The time-varying Delta(t) of section 4.1 (N, N, Nm), t in s."""

    name = "paper"

    def __call__(self, t: float) -> tuple[float, float, float]:
        s1, s2, s4 = math.sin(0.1 * t), math.sin(0.2 * t), math.sin(0.4 * t)
        c1, c2, c4 = math.cos(0.1 * t), math.cos(0.2 * t), math.cos(0.4 * t)
        return (
            0.2 + 0.1 * s2 + 0.3 * s4 + 0.3 * c2,
            0.2 + 0.1 * s2 + 0.2 * s1 - 0.1 * c4,
            0.2 + 0.1 * s2 - 0.3 * s4 - 0.5 * c1,
        )


class ConstantDisturbance:
    """A constant Delta (N, N, Nm)."""

    name = "constant"

    def __init__(self, value: np.ndarray) -> None:
        value = np.asarray(value, dtype=float)
        if value.shape != (3,) or not all_finite(value):
            raise ValueError(f"constant disturbance must be 3 finite numbers, got {value!r}")
        self._value = tuple(float(x) for x in value)

    def __call__(self, t: float) -> tuple[float, float, float]:
        return self._value


class NoDisturbance(ConstantDisturbance):
    """Delta = 0."""

    name = "none"

    def __init__(self) -> None:
        super().__init__(np.zeros(3))


Disturbance = PaperDisturbance | ConstantDisturbance


def make_disturbance(kind: str, constant: np.ndarray | None = None) -> Disturbance:
    """``paper`` (default), ``none`` or ``constant`` (with ``constant`` = [X, Y, N])."""
    if kind == "paper":
        return PaperDisturbance()
    if kind == "none":
        return NoDisturbance()
    if kind == "constant":
        return ConstantDisturbance(np.zeros(3) if constant is None else constant)
    raise ValueError(f"unknown disturbance {kind!r} (paper, none, constant)")
