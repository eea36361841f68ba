"""The finiteness check of the inputs, outputs and states a step handles (any units)."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np


def all_finite(values: np.ndarray | Iterable[float]) -> bool:
    """Whether every entry of ``values`` (an array of any shape, or floats) is finite.

    Why not ``np.all(np.isfinite(values))``: on the 3-12 values of a wrench, a
    state or a QP solution, numpy's two calls cost about ten times this pass
    over Python floats, and every step checks several such arrays.
    """
    if isinstance(values, np.ndarray):
        values = values.ravel().tolist()
    return all(map(math.isfinite, values))


def finite_or_none(x: float) -> float | None:
    """``x`` as a float, or None when it is NaN or infinite (JSON carries neither)."""
    return float(x) if math.isfinite(x) else None
