"""The finiteness check of the inputs, outputs and states a step handles (any units)."""

from __future__ import annotations

import math

import numpy as np


def all_finite(values: np.ndarray) -> bool:
    """Whether every entry of ``values`` (an array of any shape) is finite.

    Why not ``np.all(np.isfinite(values))``: on the 3-12 values of a wrench, a
    state or a QP solution, numpy's two calls cost about ten times this pass
    over Python floats, and every step checks several such arrays.
    """
    return all(map(math.isfinite, values.ravel().tolist()))
