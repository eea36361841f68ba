"""Linearized thrust regions of one thruster (paper section 3.2).

Each thruster has one or more convex pieces ("modes"); a non-convex region is
the union of its pieces (paper section 3.2.2). Two convex shapes:

* :class:`SegmentRegion`: a line segment through the origin, the fixed
  thruster of eqs. (31)-(32) (also a propeller's reverse mode).
* :class:`PolygonRegion`: a convex polygon with counter-clockwise vertices,
  the rotatable thruster of eqs. (34)-(37). :func:`sector_vertices` samples a
  circular sector (propeller with rudder, forward mode) with a stated error.

Whatever differs between the shapes is a method of theirs: the rows the QP
takes, corners, edges, scaling, sampling. ``planar`` says whether a piece's
force may point anywhere in the plane (a polygon) or lies on one axis through
the origin (a segment, with its ``direction``): the actuator model lags a
force along that axis or in the plane.

Forces are extended thrust pairs u = [u_x, u_y] in N (body frame FRD). The
plant clips commands with these regions and the allocator constrains its QP
with them, so both use this one implementation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from marine_common.finite import all_finite
from marine_common.thruster_geometry import direction_to_paper_angle, paper_angle_to_direction


class RegionError(ValueError):
    """A thrust region description is invalid."""


def _finite(name: str, *values: float) -> None:
    for value in values:
        if not math.isfinite(value):
            raise RegionError(f"{name}: non-finite value {value!r}")


@dataclass(frozen=True)
class SegmentRegion:
    """Line segment {T d : t_min <= T <= t_max}, d the axis direction (eqs. (31)-(32)).

    ``axis_angle_deg`` is the axis in the paper's angle convention; ``t_min``,
    ``t_max`` (N) are the thrust limits along it.
    """

    mode: str
    axis_angle_deg: float
    t_min: float
    t_max: float
    direction: np.ndarray = field(init=False, repr=False, compare=False)

    planar = False  # the force lies on the axis through the origin

    def __post_init__(self) -> None:
        _finite(f"segment '{self.mode}'", self.axis_angle_deg, self.t_min, self.t_max)
        if not self.t_min <= self.t_max:
            raise RegionError(f"segment '{self.mode}': limits not ordered (t_min={self.t_min} > t_max={self.t_max})")
        object.__setattr__(self, "direction", paper_angle_to_direction(self.axis_angle_deg))

    @property
    def normal(self) -> np.ndarray:
        """Unit normal (sin a, -cos a) of the axis in (u_x, u_y), shape (2,)."""
        d = self.direction
        return np.array([d[1], -d[0]])

    def inequalities(self) -> tuple[np.ndarray, np.ndarray]:
        """A_f (4, 2) and b_f (4,) with A_f u <= b_f, paper eq. (32)."""
        d, n = self.direction, self.normal
        a = np.array([n, -n, d, -d])
        b = np.array([0.0, 0.0, self.t_max, -self.t_min])
        return a, b

    def interval_rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The same set as two-sided rows l <= C u <= h: C (2, 2), l (2,), h (2,).

        The zero-width pair of eq. (32) becomes one equality row (l = h = 0).
        """
        return np.array([self.normal, self.direction]), np.array([0.0, self.t_min]), np.array([0.0, self.t_max])

    def thrust(self, u: np.ndarray) -> float:
        """Signed thrust along the axis (N)."""
        d = self.direction
        return float(d[0]) * float(u[0]) + float(d[1]) * float(u[1])

    def project(self, u: np.ndarray) -> np.ndarray:
        """Nearest point of the segment to u (N), shape (2,)."""
        thrust = min(max(self.thrust(u), self.t_min), self.t_max)
        return thrust * self.direction

    def violation(self, u: np.ndarray) -> float:
        """Euclidean distance (N) from u to the segment; 0 inside."""
        # Scalar arithmetic: called per thruster per step by the plant and the allocator.
        d0, d1 = float(self.direction[0]), float(self.direction[1])
        ux, uy = float(u[0]), float(u[1])
        along = d0 * ux + d1 * uy
        excess = along - min(max(along, self.t_min), self.t_max)
        return math.hypot(d1 * ux - d0 * uy, excess)

    def constraint_violation(self, u: np.ndarray) -> float:
        """Largest residual of the segment's constraints (N); equals the distance here."""
        return self.violation(u)

    @property
    def single_point(self) -> np.ndarray | None:
        """The one point (2,) N of a zero-length segment (a failed thruster: the origin), else None."""
        return self.t_min * self.direction if self.t_min == self.t_max else None

    def corners(self) -> np.ndarray:
        """The two ends (2, 2) N."""
        return np.array([self.t_min * self.direction, self.t_max * self.direction])

    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        """The boundary as edges: their starts (1, 2) and vectors (1, 2) N, the segment itself."""
        return (self.t_min * self.direction)[None, :], ((self.t_max - self.t_min) * self.direction)[None, :]

    def random_point(self, rng: np.random.Generator) -> np.ndarray:
        """A point (2,) N uniform along the segment."""
        return rng.uniform(self.t_min, self.t_max) * self.direction

    def scaled(self, factor: float) -> SegmentRegion:
        """The segment with both limits times ``factor`` (N)."""
        return replace(self, t_min=self.t_min * factor, t_max=self.t_max * factor)


@dataclass(frozen=True)
class PolygonRegion:
    """Convex polygon with counter-clockwise vertices in (u_x, u_y) (eqs. (34)-(37)).

    ``vertices``: (N, 2) in N, N >= 3, counter-clockwise, convex, the closing
    edge implied. ``approximation_error_n`` states how far inside the true
    (curved) region boundary the polygon may lie.
    """

    mode: str
    vertices: np.ndarray
    approximation_error_n: float = 0.0

    planar = True  # the force may point anywhere in the polygon

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices, dtype=float)
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise RegionError(f"polygon '{self.mode}': need (N >= 3, 2) vertices, got {v.shape}")
        if not all_finite(v):
            raise RegionError(f"polygon '{self.mode}': non-finite vertex")
        edges = np.roll(v, -1, axis=0) - v
        if np.any(np.linalg.norm(edges, axis=1) < 1e-12):
            raise RegionError(f"polygon '{self.mode}': repeated consecutive vertex")
        cross = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
        area2 = float(np.sum(v[:, 0] * np.roll(v, -1, axis=0)[:, 1] - np.roll(v, -1, axis=0)[:, 0] * v[:, 1]))
        if area2 <= 0.0:
            raise RegionError(
                f"polygon '{self.mode}': vertices are not counter-clockwise (signed area {area2 / 2:.3g})"
            )
        if np.any(cross < -1e-12):
            raise RegionError(
                f"polygon '{self.mode}': not convex (a reflex vertex at index {int(np.argmin(cross)) + 1})"
            )
        object.__setattr__(self, "vertices", v)
        # Paper eq. (35), row i from vertices i, i+1: a_1 = y_{i+1} - y_i,
        # a_2 = x_i - x_{i+1}, b = x_i y_{i+1} - x_{i+1} y_i.
        nxt = np.roll(v, -1, axis=0)
        a = np.column_stack([nxt[:, 1] - v[:, 1], v[:, 0] - nxt[:, 0]])
        b = v[:, 0] * nxt[:, 1] - nxt[:, 0] * v[:, 1]
        scale = np.linalg.norm(a, axis=1)
        object.__setattr__(self, "_a", a / scale[:, None])
        object.__setattr__(self, "_b", b / scale)
        # The same rows as Python floats: the containment test of one pair is cheaper on them.
        object.__setattr__(self, "_rows", tuple(map(tuple, np.column_stack([self._a, self._b]).tolist())))
        object.__setattr__(self, "_edges", nxt - v)  # edge i from vertex i to i + 1, (N, 2)
        object.__setattr__(self, "_edge_len2", np.einsum("ij,ij->i", nxt - v, nxt - v))

    def inequalities(self) -> tuple[np.ndarray, np.ndarray]:
        """A_r (N, 2) and b_r (N,) with A_r u <= b_r, paper eqs. (35)-(37).

        The rows are the paper's, scaled to unit normals so that a residual
        reads as a distance in N (the same half-planes).
        """
        return self._a.copy(), self._b.copy()

    def contains(self, u: np.ndarray, tol_n: float = 1e-9) -> bool:
        x, y = float(u[0]), float(u[1])
        for a0, a1, b in self._rows:
            if a0 * x + a1 * y - b > tol_n:
                return False
        return True

    def project(self, u: np.ndarray) -> np.ndarray:
        """Nearest point of the polygon to u (N), shape (2,)."""
        u = np.asarray(u, dtype=float)
        if self.contains(u):
            return u.copy()
        # Outside a convex polygon the nearest point lies on an edge: the nearest point of each edge
        # segment (parameter t in [0, 1] from vertex i), then the nearest of those.
        t = np.clip(np.einsum("ij,ij->i", u - self.vertices, self._edges) / self._edge_len2, 0.0, 1.0)
        candidates = self.vertices + t[:, None] * self._edges
        offset = candidates - u
        return candidates[int(np.argmin(np.einsum("ij,ij->i", offset, offset)))]

    def violation(self, u: np.ndarray) -> float:
        """Euclidean distance (N) from u to the polygon; 0 inside."""
        point = self.project(u)
        return math.hypot(float(u[0]) - float(point[0]), float(u[1]) - float(point[1]))

    def constraint_violation(self, u: np.ndarray) -> float:
        """Largest residual of the edge constraints A_r u <= b_r (N, unit normals); 0 inside.

        A lower bound of the distance outside, equal to it where an edge is nearest.
        """
        return max(0.0, float((self._a @ u - self._b).max()))

    def interval_rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The same set as rows l <= C u <= h: the edge rows (N, 2), l = -inf, h = b_r."""
        return self._a.copy(), np.full(self._b.shape, -np.inf), self._b.copy()

    single_point = None  # a polygon has three distinct vertices or more

    def corners(self) -> np.ndarray:
        """The vertices (N, 2) N."""
        return self.vertices

    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        """The boundary as edges: their starts, the vertices (N, 2), and vectors (N, 2) N."""
        return self.vertices, self._edges

    def random_point(self, rng: np.random.Generator) -> np.ndarray:
        """A random convex combination (2,) N of the vertices."""
        return rng.dirichlet(np.ones(len(self.vertices))) @ self.vertices

    def scaled(self, factor: float) -> PolygonRegion:
        """The polygon scaled about the origin by ``factor`` (N), its stated error too."""
        return PolygonRegion(self.mode, self.vertices * factor, self.approximation_error_n * factor)


Region = SegmentRegion | PolygonRegion

# The relative rounding of the chord count: a max error equal to a k-gon's error gives k chords, not
# k + 1. acos near 1 is ill-conditioned: the quotient span / max chord angle has come out k (1 + 1.3e-13)
# for k = 22 (a 1e-12 absolute allowance missed it); the error then stated may exceed max_error by a
# relative 2e-9 at most.
SAMPLING_ROUNDING = 1e-9


def sector_vertices(
    center_angle_deg: float, half_width_deg: float, radius_n: float, max_error_n: float
) -> tuple[np.ndarray, float]:
    """Counter-clockwise vertices of a polygon inscribed in a circular sector.

    The sector has its apex at the origin, its axis at ``center_angle_deg``
    (paper convention), half opening ``half_width_deg`` (<= 90 deg, so that the
    polygon is convex) and radius ``radius_n`` (N). The arc is split into
    equal chords so that the radial gap R (1 - cos(delta / 2)) between arc and
    chord is at most ``max_error_n`` (up to ``SAMPLING_ROUNDING``). Returns (vertices (N, 2), achieved
    error N).
    """
    _finite("sector", center_angle_deg, half_width_deg, radius_n, max_error_n)
    if not 0.0 < half_width_deg <= 90.0:
        raise RegionError(f"sector: half width must be in (0, 90] deg, got {half_width_deg}")
    if radius_n <= 0.0 or max_error_n <= 0.0:
        raise RegionError("sector: radius and max error must be positive")
    if max_error_n >= radius_n:
        raise RegionError("sector: max error must be smaller than the radius")
    span = math.radians(2.0 * half_width_deg)
    max_chord_angle = 2.0 * math.acos(1.0 - max_error_n / radius_n)
    chords = max(1, math.ceil(span / max_chord_angle * (1.0 - SAMPLING_ROUNDING)))
    # Math angle theta (from +x toward +y) increases counter-clockwise in (u_x, u_y).
    theta_c = math.radians(180.0 - center_angle_deg)
    thetas = theta_c + np.linspace(-0.5 * span, 0.5 * span, chords + 1)
    arc = radius_n * np.column_stack([np.cos(thetas), np.sin(thetas)])
    vertices = np.vstack([[0.0, 0.0], arc])
    error = radius_n * (1.0 - math.cos(0.5 * span / chords))
    return vertices, error


def disk_vertices(radius_n: float, max_error_n: float) -> tuple[np.ndarray, float]:
    """Counter-clockwise vertices of a regular polygon inscribed in a disk (azimuth thruster).

    Returns (vertices (N, 2), achieved radial error N).
    """
    _finite("disk", radius_n, max_error_n)
    if radius_n <= 0.0 or not 0.0 < max_error_n < radius_n:
        raise RegionError("disk: need radius > 0 and 0 < max error < radius")
    sides = max(
        3, math.ceil(2.0 * math.pi / (2.0 * math.acos(1.0 - max_error_n / radius_n)) * (1.0 - SAMPLING_ROUNDING))
    )
    thetas = np.linspace(0.0, 2.0 * math.pi, sides, endpoint=False)
    vertices = radius_n * np.column_stack([np.cos(thetas), np.sin(thetas)])
    return vertices, radius_n * (1.0 - math.cos(math.pi / sides))


def nearest_piece(regions: tuple[Region, ...], u: np.ndarray) -> tuple[int, np.ndarray, float]:
    """The piece of a (union) region nearest to u: (index, projected point, distance N)."""
    best = (0, regions[0].project(u), math.inf)
    for index, region in enumerate(regions):
        point = region.project(u)
        dist = math.hypot(float(u[0]) - float(point[0]), float(u[1]) - float(point[1]))
        if dist < best[2]:
            best = (index, point, dist)
    return best


def attainable_forces(unions: list[tuple[Region, ...]], rng: np.random.Generator) -> np.ndarray:
    """One pair (h, 2) N inside each thruster's union region, each in a piece drawn at random (for
    attainable test and benchmark forces)."""
    return np.array([regions[rng.integers(len(regions))].random_point(rng) for regions in unions])


def convex_hull(regions: tuple[Region, ...]) -> Region:
    """The convex hull of a union region (N), the relaxation of branch-and-bound allocation.

    One piece is its own hull. Pieces on one line through the origin give a segment, any other
    union a polygon (counter-clockwise).
    """
    if len(regions) == 1:
        return regions[0]
    from scipy.spatial import ConvexHull, QhullError

    points = np.vstack([r.corners() for r in regions])
    try:
        hull = ConvexHull(points)
    except QhullError:  # collinear: every piece on one axis through the origin
        far = points[int(np.argmax(np.linalg.norm(points, axis=1)))]
        axis = far / np.linalg.norm(far)
        along = points @ axis
        return SegmentRegion(
            "hull", direction_to_paper_angle(float(axis[0]), float(axis[1])), float(along.min()), float(along.max())
        )
    return PolygonRegion("hull", points[hull.vertices])  # scipy gives 2-D hull vertices counter-clockwise


class NearestPieces:
    """For the union regions of several thrusters at once: the piece of each that holds its pair or
    lies nearest, and the nearest point (N), as :func:`nearest_piece` gives one by one.

    Every piece is a set of edges (a segment: one, a polygon: its boundary), all stacked: one pass
    of a few array operations projects every pair onto every edge, whatever the vessel. A pair
    inside a piece (its half-planes, eqs. (32), (37)) is its own nearest point. What is linear in
    the pairs (where along each edge the nearest point lies, each half-plane's residual) is one
    matrix product with the pairs (2h,); vertices, edges and pairs are then complex numbers x + iy,
    so that a point on an edge and a distance abs(a - b) are one elementwise operation each on
    these short arrays, cheaper than numpy's operations on (n, 2) arrays.
    """

    def __init__(self, unions: list[tuple[Region, ...]]) -> None:
        normals, bounds, row_owners, row_starts, vertices, edges, owners, local = [], [], [], [], [], [], [], []
        self.pieces_of: list[list[int]] = []  # each thruster's pieces (global index, as piece_residuals)
        n_rows = 0
        for i, regions in enumerate(unions):
            self.pieces_of.append(list(range(len(row_starts), len(row_starts) + len(regions))))
            for k, region in enumerate(regions):
                a, b = region.inequalities()
                normals.append(a)
                bounds.append(b)
                row_owners += [i] * a.shape[0]
                row_starts.append(n_rows)
                n_rows += a.shape[0]
                v, e = region.edges()
                vertices.append(v)
                edges.append(e)
                owners += [i] * v.shape[0]
                local += [k] * v.shape[0]
        vertices_xy, edges_xy, normals_xy = np.vstack(vertices), np.vstack(edges), np.vstack(normals)
        self._vertices = vertices_xy[:, 0] + 1j * vertices_xy[:, 1]  # (E,)
        self._edges = edges_xy[:, 0] + 1j * edges_xy[:, 1]  # (E,)
        length2 = np.abs(self._edges) ** 2
        inv_length2 = 1.0 / np.where(length2 > 0.0, length2, np.inf)  # a one-point piece: 0, onto its point
        self._b = np.concatenate(bounds)
        self._n_edges = len(owners)
        self._owners = np.array(owners)  # edges are grouped by thruster, in order
        self._row_starts = np.array(row_starts)
        self._local_piece = np.array(local)
        self._thruster_edges = np.searchsorted(self._owners, np.arange(len(unions)))  # each thruster's first edge
        # Per edge e from vertex v, then per half-plane row (a, b), a row of one matrix on the pairs
        # (2h,), in its thruster's two columns: e / |e|^2 (with offset v . e / |e|^2: along = (u - v) . e
        # / |e|^2, 0 to 1 on the edge) and a (with offset b: the residual a . u - b).
        coefficients = np.vstack([edges_xy * inv_length2[:, None], normals_xy])
        column = 2 * np.array(owners + row_owners)
        linear = np.zeros((len(column), 2 * len(unions)))
        linear[np.arange(len(column)), column] = coefficients[:, 0]
        linear[np.arange(len(column)), column + 1] = coefficients[:, 1]
        self._linear = linear
        along_offset = np.einsum("ij,ij->i", vertices_xy, coefficients[: self._n_edges])
        self._offset = np.concatenate([along_offset, self._b])
        self._half_planes = np.ascontiguousarray(linear[self._n_edges :])

    def __call__(self, u: np.ndarray, tol_n: float = 1e-9) -> tuple[tuple[int, ...], np.ndarray, list[float]]:
        """(piece of each thruster, nearest points (h, 2), distances N) for the pairs u (h, 2)."""
        flat = np.ascontiguousarray(u, dtype=float).reshape(-1)
        linear = self._linear @ flat - self._offset
        t = linear[: self._n_edges]
        np.minimum(np.maximum(t, 0.0, out=t), 1.0, out=t)  # onto the edge segment (np.clip costs twice this)
        pair = flat.view(np.complex128)[self._owners]
        projected = self._vertices + t * self._edges
        gap = np.abs(projected - pair)
        # per thruster, its nearest edge (ties: the first piece): sorted by thruster, then distance
        best = np.lexsort((gap, self._owners))[self._thruster_edges]
        pieces = self._local_piece[best].tolist()
        points = projected[best].view(np.float64).reshape(-1, 2)
        distances = gap[best].tolist()
        residuals = np.maximum.reduceat(linear[self._n_edges :], self._row_starts).tolist()
        if min(residuals) <= tol_n:  # some pair inside a piece: its own nearest point
            for i, own in enumerate(self.pieces_of):
                for k, g in enumerate(own):
                    if residuals[g] <= tol_n:
                        pieces[i], distances[i] = k, 0.0
                        points[i] = u[i]
                        break
        return tuple(pieces), points, distances

    def piece_residuals(self, u: np.ndarray) -> list[float]:
        """The largest half-plane residual (N, unit normals; <= 0 inside) of every piece at its
        thruster's pair of u (h, 2), the pieces of all thrusters in turn (``pieces_of``)."""
        flat = np.ascontiguousarray(u, dtype=float).reshape(-1)
        return np.maximum.reduceat(self._half_planes @ flat - self._b, self._row_starts).tolist()
