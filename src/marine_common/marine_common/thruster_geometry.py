"""Thruster geometry: configuration matrix and the paper's thrust angle convention.

A thruster's force is the extended thrust pair u = [u_x, u_y] (N) in the body
frame FRD (paper section 3.1). Its angle in the paper's convention (section
4.2) is the force direction measured from the stern direction (-x), increasing
counter-clockwise seen from above: 0 deg astern, 90 deg starboard, 180 deg
ahead, 270 deg port. With theta = atan2(u_y, u_x) (from +x toward +y), the
paper angle is a = 180 deg - theta.
"""

from __future__ import annotations

import math

import numpy as np


def configuration_matrix(positions_m: np.ndarray) -> np.ndarray:
    """Static configuration matrix B of paper eq. (30), shape (3, 2h).

    ``positions_m``: (h, 2) thruster positions (L_x, L_y) in m relative to the
    centre of gravity. Column pair i maps (u_xi, u_yi) to (X, Y, N):
    X += u_x, Y += u_y, N += -L_y u_x + L_x u_y (N, N, Nm).
    """
    positions_m = np.asarray(positions_m, dtype=float).reshape(-1, 2)
    h = positions_m.shape[0]
    b = np.zeros((3, 2 * h))
    for i, (lx, ly) in enumerate(positions_m):
        b[0, 2 * i] = 1.0
        b[1, 2 * i + 1] = 1.0
        b[2, 2 * i] = -ly
        b[2, 2 * i + 1] = lx
    return b


def paper_angle_to_direction(angle_deg: float) -> np.ndarray:
    """Unit force direction (u_x, u_y) of a paper-convention angle (deg), shape (2,)."""
    theta = math.radians(180.0 - angle_deg)
    direction = np.array([math.cos(theta), math.sin(theta)])
    # Exact zeros on the axes (cos 90 deg is 6e-17 in floating point).
    direction[np.abs(direction) < 1e-15] = 0.0
    return direction


def direction_to_paper_angle(u_x: float, u_y: float) -> float:
    """Paper-convention angle (deg, in [0, 360)) of the force (u_x, u_y) in N.

    The zero vector has no direction; callers decide what to report for it.
    """
    angle = (180.0 - math.degrees(math.atan2(u_y, u_x))) % 360.0
    return 0.0 if angle >= 360.0 else angle
