"""Polar form of a thruster's force pair (paper section 3.3, last step; section 4.2 angles).

The allocator publishes its setpoints in this form, the plant its thrusters' actual forces.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from marine_common.thrust_regions import Region
from marine_common.thruster_geometry import direction_to_paper_angle
from marine_common.vessel import Thruster

# Below this force (N) a polygon-mode thruster has no direction of its own.
_ZERO_FORCE_N = 1e-9


class PolarSetpoint(NamedTuple):
    """One thruster's setpoint (a named tuple: built per thruster per step, a third of a frozen
    dataclass's cost)."""

    name: str
    type: str
    mode: str
    region: int
    angle_deg: float  # paper convention, [0, 360)
    force_n: float  # >= 0 in a polygon mode; signed along the axis in a segment mode
    force_surge_n: float
    force_sway_n: float


def _resting_angle(region: Region) -> float:
    """Angle shown for zero force in a polygon mode: the direction of the piece's centroid."""
    centroid = region.vertices.mean(axis=0)
    if np.linalg.norm(centroid) < _ZERO_FORCE_N:
        return 0.0
    return direction_to_paper_angle(float(centroid[0]), float(centroid[1]))


def polar_setpoint(thruster: Thruster, piece: int, u: np.ndarray) -> PolarSetpoint:
    """Angle and force of one thruster's pair u = [u_x, u_y] (N) in region piece ``piece``.

    A line-segment mode reports its fixed axis angle and the signed thrust
    along it (a reverse-mode propeller: 0 deg, the jump of the paper's Fig. 13);
    a polygon mode reports the force direction and magnitude.
    """
    region = thruster.regions[piece]
    ux, uy = u.tolist()
    if not region.planar:
        angle, force = region.axis_angle_deg % 360.0, region.thrust(u)
    else:
        force = math.hypot(ux, uy)
        angle = direction_to_paper_angle(ux, uy) if force > _ZERO_FORCE_N else _resting_angle(region)
    return PolarSetpoint(thruster.name, thruster.type, region.mode, piece, angle, force, ux, uy)
