"""A message's per-thruster force pairs put in vessel order, checked (setpoints and states alike)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from marine_common.finite import all_finite
from marine_common.notices import RejectedInputError

# One thruster's pair as a message carries it: (name, surge force N, sway force N, region piece).
Pair = tuple[str, float, float, int]


def pairs_in_vessel_order(index: dict[str, int], entries: Sequence[Pair]) -> tuple[np.ndarray, list[int]]:
    """((h, 2) forces N, the piece of each) in vessel order, ``index`` naming each thruster's place.

    Raises RejectedInputError: a count that is not the vessel's, a name unknown or given twice, a
    force that is not finite."""
    if len(entries) != len(index):
        raise RejectedInputError(f"{len(entries)} thrusters, expected {len(index)}")
    forces, pieces, seen = np.empty((len(index), 2)), [0] * len(index), set()
    for name, surge_n, sway_n, region in entries:
        i = index.get(name)
        if i is None or i in seen:
            raise RejectedInputError(f"unknown or repeated thruster name {name!r}")
        seen.add(i)
        forces[i] = surge_n, sway_n
        pieces[i] = region
    if not all_finite(forces):
        raise RejectedInputError("non-finite force")
    return forces, pieces
