"""A thruster's load: its force over the largest force its region gives in that direction.

For a convex piece {u : A u <= b} containing the origin, the largest t with
t d inside (d a unit direction) is min over the rows with a.d > 0 of
b / (a.d); a row with a.d ~ 0 does not bound the ray (a segment's two
zero-width rows, for d along its axis). The region of a thruster is a union
of pieces: its reach is the largest of theirs.
"""

from __future__ import annotations

import math

import numpy as np

from marine_common.thrust_regions import Region

PARALLEL = 1e-9  # |a.d| below this: the row's line is parallel to the ray
NO_FORCE_N = 1e-9  # a force below this has no direction: load 0 (a solver's 1e-20 N off a segment's axis)


def reach(pieces: tuple[Region, ...], direction: np.ndarray) -> float:
    """The largest force (N) the pieces give along the unit ``direction`` (2,)."""
    best = 0.0
    for piece in pieces:
        a, b = piece.inequalities()
        along = a @ direction
        if np.any((np.abs(along) <= PARALLEL) & (b < -PARALLEL)):
            continue  # the ray is off this piece (off a segment's axis)
        bounding = along > PARALLEL
        best = max(best, float(np.min(b[bounding] / along[bounding])) if np.any(bounding) else math.inf)
    return best


def load(pieces: tuple[Region, ...], force: np.ndarray) -> float:
    """|f| over the reach in f's direction (0 for no force; inf for a force its region does not give)."""
    size = math.hypot(force[0], force[1])
    if size < NO_FORCE_N:
        return 0.0
    limit = reach(pieces, np.asarray(force, dtype=float) / size)
    return size / limit if limit > 0.0 else math.inf
