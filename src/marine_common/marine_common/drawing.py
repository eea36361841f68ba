"""The vessel as drawn: hull outline and thrust arrows in the earth frame (NED), for markers and animations.

The hull is drawn at Cybership II's length (1.255 m, paper section 4.1) and
a quarter of it in beam, whatever the vessel file (it holds no hull shape).
"""

from __future__ import annotations

import numpy as np

from marine_common.frames import rotation

HULL_LENGTH_M = 1.255  # Cybership II, paper section 4.1
ARROW_M_PER_N = 0.15  # metres of arrow per newton of thrust


def hull_outline(length_m: float = HULL_LENGTH_M) -> np.ndarray:
    """A ship-shaped closed outline (k, 2) in the body frame [x forward, y starboard] (m), bow at +x."""
    half, beam = length_m / 2.0, length_m / 8.0
    return np.array(
        [[half, 0.0], [0.25 * half, beam], [-half, beam], [-half, -beam], [0.25 * half, -beam], [half, 0.0]]
    )


def to_earth(points_body: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """Body-frame points (k, 2) [x fwd, y stbd] (m) -> earth-frame points (k, 2) [north, east] (m) at
    the pose eta = [x, y, psi] (eq. (5): a rotation by psi, then the position)."""
    return np.asarray(eta[:2], dtype=float) + np.asarray(points_body, dtype=float) @ rotation(float(eta[2]))[:2, :2].T


def thrust_arrows(positions_m: np.ndarray, forces_n: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """Each thruster's force as an arrow (h, 2, 2): [start, end] in [north, east] (m), from its
    position (L_x, L_y) (h, 2) along its force (u_x, u_y) (h, 2) N, ``ARROW_M_PER_N`` long per newton."""
    positions = np.asarray(positions_m, dtype=float)
    start = to_earth(positions, eta)
    end = to_earth(positions + ARROW_M_PER_N * np.asarray(forces_n, dtype=float), eta)
    return np.stack([start, end], axis=1)
