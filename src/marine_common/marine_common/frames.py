"""Frames and angles of the marine convention used across the project.

Earth frame NED (x north, y east, z down); body frame FRD (x forward,
y starboard, z down); heading psi positive clockwise seen from above
(a positive rotation about the z-down axis). eta = [x, y, psi] (m, m, rad),
nu = [u, v, r] (m/s, m/s, rad/s).
"""

from __future__ import annotations

import math

import numpy as np

WORLD_FRAME = "world_ned"
BODY_FRAME = "base_link_frd"


def rotation(psi: float) -> np.ndarray:
    """J(psi), paper eq. (5): body velocities to earth-frame rates, shape (3, 3)."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def body_to_earth(psi: float, vec: np.ndarray) -> np.ndarray:
    """J(psi) @ vec for a 3-vector (paper eq. (4)), without building the matrix."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([c * vec[0] - s * vec[1], s * vec[0] + c * vec[1], vec[2]])


def earth_to_body(psi: float, vec: np.ndarray) -> np.ndarray:
    """J(psi)^T @ vec = J(psi)^-1 @ vec (J is orthogonal) for a 3-vector."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([c * vec[0] + s * vec[1], -s * vec[0] + c * vec[1], vec[2]])


def wrap_angle(angle: float) -> float:
    """Wrap an angle (rad) to (-pi, pi]."""
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


def wrap_angles(angles: np.ndarray) -> np.ndarray:
    """Vectorized :func:`wrap_angle` for an array of angles (rad)."""
    wrapped = np.remainder(np.asarray(angles, dtype=float) + np.pi, 2.0 * np.pi) - np.pi
    return np.where(wrapped == -np.pi, np.pi, wrapped)


def yaw_to_quaternion(psi: float) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of a rotation by psi (rad) about the frame's z axis."""
    half = 0.5 * psi
    return 0.0, 0.0, math.sin(half), math.cos(half)


def quaternion_to_yaw(x: float, y: float, z: float, w: float) -> float:
    """Heading (rad, in (-pi, pi]) of a quaternion; roll and pitch are ignored.

    Raises ValueError for a quaternion of zero or non-finite norm.
    """
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(norm) or norm < 1e-9:
        raise ValueError("quaternion has zero or non-finite norm")
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return wrap_angle(math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)))
