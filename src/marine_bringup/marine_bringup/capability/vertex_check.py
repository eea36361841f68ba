"""An independent check of ``force_capability``: lambda* by vertex enumeration, no LP.

For one combination of pieces the attainable forces are the Minkowski sum of
each piece mapped by its columns of B (eq. (30)): a convex polytope whose
vertices are among the sums of the pieces' corner points. The sum is built
one thruster at a time, keeping only the hull's vertices (Qhull, in the
dimension the set spans), and lambda* of a direction d is where the ray
lambda d leaves it: the smallest -offset / (normal . d) over the facets the
ray points out of. The layout's lambda* is the largest over every
combination, all of them enumerated.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.spatial import ConvexHull

from marine_common.vessel import Vessel

RANK_TOL = 1e-9  # relative singular value below which the set is flat in that direction


def _span(points: np.ndarray) -> np.ndarray:
    """An orthonormal basis (3, r) of the span of ``points`` (k, 3), which contain the origin."""
    _, s, vt = np.linalg.svd(points, full_matrices=False)
    if s.size == 0 or s[0] == 0.0:
        return np.zeros((points.shape[1], 0))
    return vt[s > RANK_TOL * s[0]].T


def _vertices(points: np.ndarray) -> np.ndarray:
    """The hull vertices of ``points`` (k, 3) in the subspace they span (the origin among them)."""
    basis = _span(points)
    if basis.shape[1] <= 1:  # a segment through the origin: its two ends
        if basis.shape[1] == 0:
            return np.zeros((1, points.shape[1]))
        along = points @ basis[:, 0]
        return points[[int(np.argmin(along)), int(np.argmax(along))]]
    hull = ConvexHull(points @ basis)
    return points[hull.vertices]


def minkowski_vertices(pieces_points: list[np.ndarray], columns: list[np.ndarray]) -> np.ndarray:
    """Vertices (k, 3) of sum_i B_i P_i, P_i given by its corner points (m_i, 2), B_i (3, 2)."""
    total = np.zeros((1, 3))
    for points, b in zip(pieces_points, columns, strict=True):
        mapped = points @ b.T  # (m_i, 3)
        total = _vertices((total[:, None, :] + mapped[None, :, :]).reshape(-1, 3))
    return total


class Facets:
    """One combination's attainable set as the hull of its vertices, for ray exits."""

    def __init__(self, vertices: np.ndarray) -> None:
        points = np.vstack([vertices, np.zeros((1, 3))])
        self.basis = _span(points)
        self.coords = points @ self.basis
        self.equations = ConvexHull(self.coords).equations if self.basis.shape[1] >= 2 else None

    def ray_exit(self, d: np.ndarray) -> float:
        """The largest lambda with lambda d in the set (the origin is in it)."""
        basis = self.basis
        r = basis.shape[1]
        if r == 0 or np.linalg.norm(d - basis @ (basis.T @ d)) > RANK_TOL * max(1.0, np.linalg.norm(d)):
            return 0.0  # the set is flat and d leaves its span at once
        dd = basis.T @ d
        if r == 1:
            along = self.coords[:, 0]
            return float(along.max() / dd[0]) if dd[0] > 0 else float(along.min() / dd[0])
        normals, offsets = self.equations[:, :-1], self.equations[:, -1]  # normal . x + offset <= 0 inside
        out = normals @ dd
        exits = -offsets[out > 0] / out[out > 0]
        return float(max(exits.min(), 0.0)) if exits.size else float("inf")


class VertexCapability:
    """lambda*(d) of a vessel over every combination of pieces, by vertex enumeration."""

    def __init__(self, vessel: Vessel) -> None:
        b = vessel.configuration_matrix
        columns = [b[:, 2 * i : 2 * i + 2] for i in range(len(vessel.thrusters))]
        corner_sets = [[r.corners() for r in t.regions] for t in vessel.thrusters]
        self.sets = [Facets(minkowski_vertices(list(c), columns)) for c in itertools.product(*corner_sets)]

    def lam(self, d: np.ndarray) -> float:
        d = np.asarray(d, dtype=float)
        return max(0.0, *(f.ray_exit(d) for f in self.sets))
