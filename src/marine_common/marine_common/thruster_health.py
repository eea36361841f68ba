"""What each thruster can still do: failed, derated, or whole; the regions and force box that leaves.

The allocator forms its QPs from the vessel these functions return, so a
failed thruster is one more piece-wise constraint (its only piece is the
origin) and a derated one has its region scaled; nothing else in the
allocation changes. A thruster's state is its capacity factor: 1 whole,
0 failed, in between derated (every thrust limit scaled by the factor).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import replace

import numpy as np

from marine_common.thrust_regions import Region, SegmentRegion
from marine_common.vessel import Vessel

FAILED_MODE = "failed"


def scaled_region(region: Region, factor: float) -> Region:
    """``region`` with every thrust limit times ``factor`` in [0, 1] (N); 0 gives the origin alone."""
    if not 0.0 <= factor <= 1.0:
        raise ValueError(f"capacity factor must be in [0, 1], got {factor}")
    if factor == 0.0:
        return SegmentRegion(FAILED_MODE, 0.0, 0.0, 0.0)
    return region.scaled(factor)


def with_capacity(vessel: Vessel, factors: Mapping[str, float]) -> Vessel:
    """The vessel whose thrusters named in ``factors`` have their regions scaled (0: failed, one piece).

    Raises ValueError for an unknown thruster name or a factor outside [0, 1].
    """
    unknown = set(factors) - set(vessel.thruster_names)
    if unknown:
        raise ValueError(f"unknown thruster(s) {sorted(unknown)} (vessel has {', '.join(vessel.thruster_names)})")
    thrusters = []
    for thruster in vessel.thrusters:
        factor = float(factors.get(thruster.name, 1.0))
        if not math.isfinite(factor):
            raise ValueError(f"{thruster.name}: non-finite capacity factor")
        if factor == 1.0:
            thrusters.append(thruster)
        elif factor == 0.0:
            thrusters.append(replace(thruster, regions=(scaled_region(thruster.regions[0], 0.0),)))
        else:
            thrusters.append(replace(thruster, regions=tuple(scaled_region(r, factor) for r in thruster.regions)))
    return replace(vessel, thrusters=tuple(thrusters))


def in_use(vessel: Vessel) -> tuple[str, ...]:
    """Names of the thrusters that can give any force (not failed)."""
    return tuple(t.name for t in vessel.thrusters if not (len(t.regions) == 1 and t.regions[0].mode == FAILED_MODE))


def in_use_only(vessel: Vessel, names: Iterable[str]) -> Vessel:
    """``vessel`` with every thruster not in ``names`` failed: the vessel the allocator uses now."""
    keep = set(names)
    return with_capacity(vessel, {t: 0.0 for t in vessel.thruster_names if t not in keep})


def attainable_box(vessel: Vessel) -> tuple[np.ndarray, np.ndarray]:
    """Per-axis bounds (lower (3,), upper (3,)) of tau = B U over the regions, [X, Y, N] in N, N, Nm.

    tau_k = sum_i B_k,i u_i (paper eq. (30)) is separable over the thrusters, so
    its extreme over the product of the (union) regions is the sum of each
    thruster's extreme, and a linear function's extreme over a convex piece is
    at one of its corner points: exact, no optimisation needed. Each axis is
    bounded alone (the box, not the attainable set, whose corners need not be
    reachable together).
    """
    b = vessel.configuration_matrix
    lower, upper = np.zeros(3), np.zeros(3)
    for i, thruster in enumerate(vessel.thrusters):
        points = np.vstack([r.corners() for r in thruster.regions])  # (k, 2) N
        values = points @ b[:, 2 * i : 2 * i + 2].T  # (k, 3): each corner's [X, Y, N]
        lower += values.min(axis=0)
        upper += values.max(axis=0)
    return lower, upper
