"""What each thruster's pieces can deliver over the next step, from its actual force (rate-aware QP).

The actuator model (``marine_common.actuator_model``) moves the actual force
a of a thruster toward its setpoint s in piece P. The allocator chooses the
force f the thruster will deliver over the next step; f is reachable in P
when the model, given the setpoint s(f), gives exactly f:

* polygon piece (rows n.u <= b): s = a + (f - a) / alpha must lie in P, so
  n.f <= alpha b + (1 - alpha) n.a, and f in P itself: the bound of each row
  becomes min(b, alpha b + (1 - alpha) n.a). The force rate keeps
  |f - a| <= r = force_rate dt: the regular polygon of ``RATE_SIDES`` sides
  inscribed in that disc, rows m_k.(f - a) <= r cos(pi / RATE_SIDES). The
  turn rate keeps the angle between f and a at most theta = angle_rate dt
  (rudder or azimuth, |a| at least ``TURN_THRESHOLD_N``): the cone of two
  half-planes through the origin, f.(-sin(theta) e + cos(theta) e_perp) <= 0
  and f.(-sin(theta) e - cos(theta) e_perp) <= 0, e = a / |a|; its normals
  turn with a, so these two rows are the only matrix entries that change
  (theta >= 90 deg: the half-plane f.e >= 0, inside what the rate allows).
* segment piece (axis d, normal n; f = tau_f d): the model has no force
  across the axis, tau_f = (1 - alpha) d.a + alpha t for s = t d, t in
  [t_min, t_max]; with the rate, (tau_f - d.a)^2 + (n.a)^2 <= r^2. So the
  axis row's interval is [t_min, t_max] intersected with
  [(1 - alpha) d.a + alpha t_min, (1 - alpha) d.a + alpha t_max] and with
  d.a -/+ sqrt(r^2 - (n.a)^2); empty when r < |n.a|.

Every set is convex, and a change of piece runs through the origin: from an
actual force astern, a rudder's forward sector holds only f = 0 (the cone),
and only once |a| <= r. A piece whose set is empty is left out of the
search by geometry (``empty``): a polygon holding a is never empty (f = a),
one farther than r from a always is, and between the two the half-planes
are intersected exactly (``polygon_is_empty``).

Thrust limits and shape (``qp_problem``): a row side counts as a limit at a
step when its bound there is tighter than without the limits (the rate rows
always, a piece's nonzero bounds, the lag's share of them); the relaxed
bounds (``relaxed_lo``, ``relaxed_hi``) drop exactly those.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_common.actuator_model import TURN_THRESHOLD_N, ThrusterDynamics
from marine_common.thrust_regions import Region

# Sides of the polygon inscribed in a force-rate disc: it reaches cos(pi / 16) = 98.1 % of the disc.
RATE_SIDES = 16
# Half-plane slack (N) of the exact emptiness test (a set that is one point, f = 0, is kept).
EMPTY_TOL_N = 1e-12

EDGE, SEG_NORMAL, SEG_AXIS, DISC, CONE = range(5)


def rate_normals() -> np.ndarray:
    """Unit edge normals (RATE_SIDES, 2) of the regular polygon inscribed in a disc."""
    angles = (np.arange(RATE_SIDES) + 0.5) * (2.0 * math.pi / RATE_SIDES)
    return np.column_stack([np.cos(angles), np.sin(angles)])


def rate_rows(dynamics: ThrusterDynamics, turnable: bool) -> np.ndarray:
    """The rate rows' normals (k, 2) a polygon piece gets after its own rows: the disc polygon (force
    rate) and the two cone rows (turn rate, placeholders until a step sets them)."""
    rows = [rate_normals()] if dynamics.force_rate_n_per_s > 0.0 else []
    if turnable and dynamics.angle_rate_deg_per_s > 0.0:
        rows.append(np.ones((2, 2)))  # nonzero: the sparsity pattern a solver is set up with
    return np.vstack(rows) if rows else np.zeros((0, 2))


def piece_rows(
    region: Region, dynamics: ThrusterDynamics, turnable: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[int]]:
    """A piece's rows in the allocator's order, (normals (k, 2), lo (k,), hi (k,), kinds): its own
    rows (a segment: normal row, axis row; a polygon: one per edge, then its ``rate_rows``)."""
    if not region.planar:  # its interval rows: the normal row, then the axis row
        c, lo, hi = region.interval_rows()
        return c, lo, hi, [SEG_NORMAL, SEG_AXIS]
    a, b = region.inequalities()
    extra = rate_rows(dynamics, turnable)
    n_disc = RATE_SIDES if dynamics.force_rate_n_per_s > 0.0 else 0
    kinds = [EDGE] * len(b) + [DISC] * n_disc + [CONE] * (extra.shape[0] - n_disc)
    return (
        np.vstack([a, extra]),
        np.full(len(kinds), -np.inf),
        np.concatenate([b, np.full(extra.shape[0], np.inf)]),
        kinds,
    )


def polygon_is_empty(normals: np.ndarray, bounds: np.ndarray, vertices: np.ndarray) -> bool:
    """Whether the polygon ``vertices`` (k, 2), cut by the half-planes normals . u <= bounds, is empty
    (each cut exact: Sutherland-Hodgman clipping of a convex polygon)."""
    poly = [tuple(v) for v in vertices.tolist()]
    for (n0, n1), b in zip(normals.tolist(), bounds.tolist(), strict=True):
        if not math.isfinite(b):
            continue
        b += EMPTY_TOL_N
        out = []
        for j, p in enumerate(poly):
            q = poly[(j + 1) % len(poly)]
            dp, dq = n0 * p[0] + n1 * p[1] - b, n0 * q[0] + n1 * q[1] - b
            if dp <= 0.0:
                out.append(p)
            if (dp < 0.0 < dq) or (dq < 0.0 < dp):
                w = dp / (dp - dq)
                out.append((p[0] + w * (q[0] - p[0]), p[1] + w * (q[1] - p[1])))
        if not out:
            return True
        poly = out
    return False


@dataclass(slots=True)
class ReachBounds:
    """One step's bounds of every piece's rows (global order, ``ReachableSets.blocks``)."""

    lo: np.ndarray  # (M,)
    hi: np.ndarray  # (M,)
    relaxed_lo: np.ndarray  # (M,) the same without the limits
    relaxed_hi: np.ndarray  # (M,)
    empty: list[list[bool]]  # per thruster, per piece: nothing reachable this step
    cones: list[np.ndarray | None]  # per thruster: its two cone rows' normals (2, 2), None when inactive


class ReachableSets:
    """Every thruster's pieces' rows, and per step their bounds from the actual forces (h, 2) N."""

    def __init__(self, thrusters, dynamics: list[ThrusterDynamics], dt: float) -> None:
        self._stack_rows(thrusters, dynamics)
        self.pieces = [len(t.regions) for t in thrusters]
        self.alpha = np.array([d.lag_fraction(dt) for d in dynamics])[self.owner]  # per row
        self.radius = np.array([d.max_step_n(dt) for d in dynamics])  # per thruster, N
        self.theta = [d.max_turn_rad(dt) for d in dynamics]
        edge = self.kinds == EDGE
        axis = self.kinds == SEG_AXIS
        self._own = edge | axis
        disc = self.kinds == DISC
        # n.a of every row as one product with the pairs (2h,): each row's normal in its thruster's columns.
        self._flat = np.zeros((self.kinds.size, 2 * len(thrusters)))
        self._flat[np.arange(self.kinds.size), 2 * self.owner] = self.normals[:, 0]
        self._flat[np.arange(self.kinds.size), 2 * self.owner + 1] = self.normals[:, 1]
        self._disc_reach = (self.radius[self.owner] * math.cos(math.pi / RATE_SIDES))[disc]
        # The shape sides (bounds through the origin) of the pieces' own rows, and the segments'
        # normal rows (0 = 0); the rest are limits.
        self._normal = self.kinds == SEG_NORMAL
        self._shape_hi = (self._own & (self.hi == 0.0)) | self._normal
        self._shape_lo = (axis & (self.lo == 0.0)) | self._normal
        # The lag's bound alpha b + (1 - alpha) n.a of the pieces' own sides (+/-inf elsewhere).
        self._one_minus_alpha = 1.0 - self.alpha
        self._lag_hi = np.where(self._own, self.alpha * self.hi, np.inf)
        self._lag_lo = np.where(axis, self.alpha * self.lo, -np.inf)
        self._disc_rows = np.flatnonzero(disc)
        # A segment's axis row follows its normal row (n.a of its segment at row - 1); its rate r^2.
        self._axis_rate = [(int(row), float(self.radius[self.owner[row]]) ** 2) for row in np.flatnonzero(axis)]
        self._index_rows(len(thrusters))

    def _stack_rows(self, thrusters, dynamics: list[ThrusterDynamics]) -> None:
        """Every thruster's pieces' rows in one global order (``piece_rows``), and where each piece's are."""
        self.blocks: dict[tuple[int, int], slice] = {}  # (thruster, piece) -> its rows in the global order
        normals, lo, hi, kinds, owner = [], [], [], [], []
        self._vertices: list[list[np.ndarray | None]] = []
        start = 0
        for i, (thruster, dyn) in enumerate(zip(thrusters, dynamics, strict=True)):
            self._vertices.append([])
            for p, region in enumerate(thruster.regions):
                c, l_, h_, k = piece_rows(region, dyn, thruster.turnable)
                normals.append(c)
                lo.append(l_)
                hi.append(h_)
                kinds += k
                owner += [i] * len(k)
                self.blocks[(i, p)] = slice(start, start + len(k))
                start += len(k)
                self._vertices[i].append(region.corners() if region.planar else None)
        self.normals = np.vstack(normals)  # (M, 2)
        self.lo, self.hi = np.concatenate(lo), np.concatenate(hi)
        self.kinds = np.array(kinds)
        self.owner = np.array(owner)

    def _index_rows(self, n_thrusters: int) -> None:
        """Per thruster its cone rows; per piece, for the emptiness test, a segment's axis row or a
        polygon's edge rows (global indices)."""
        self._cone_rows = [
            np.concatenate(
                [
                    np.flatnonzero(self.kinds[self.blocks[(i, p)]] == CONE) + self.blocks[(i, p)].start
                    for p in range(self.pieces[i])
                ]
            )
            for i in range(n_thrusters)
        ]
        self._tests = []
        for i in range(n_thrusters):
            for p in range(self.pieces[i]):
                block = self.blocks[(i, p)]
                kinds = self.kinds[block]
                if kinds[0] == SEG_NORMAL:
                    self._tests.append((i, p, block.start + 1, None))
                else:
                    self._tests.append((i, p, None, (np.flatnonzero(kinds == EDGE) + block.start).tolist()))

    def step(self, actual: np.ndarray, allowed: list[set[int]] | None = None) -> ReachBounds:
        """The bounds of every row at the actual forces ``actual`` (h, 2) N; ``allowed``: per thruster
        the pieces it may use this step (None: all)."""
        na = self._flat @ actual.reshape(-1)  # n.a per row
        lagged = self._one_minus_alpha * na
        hi = np.minimum(self.hi, self._lag_hi + lagged)  # s(f) inside the piece (inf where no such bound)
        lo = np.maximum(self.lo, self._lag_lo + lagged)
        relaxed_hi = np.where(self._shape_hi, hi, np.inf)
        relaxed_lo = np.where(self._shape_lo, lo, -np.inf)
        hi[self._disc_rows] = na[self._disc_rows] + self._disc_reach
        na_list = na.tolist()
        # The segments' rate: |tau_f - d.a| <= sqrt(r^2 - (n.a)^2) along the axis (empty past r).
        for row, r2 in self._axis_rate:
            across = na_list[row - 1]
            if r2 < across * across:
                hi[row], lo[row] = -np.inf, np.inf
            elif r2 < math.inf:
                reach = math.sqrt(r2 - across * across)
                along = na_list[row]
                hi[row] = min(hi[row], along + reach)
                lo[row] = max(lo[row], along - reach)
        cones: list[np.ndarray | None] = [None] * len(self.pieces)
        for i, rows in enumerate(self._cone_rows):
            if not rows.size or self.theta[i] >= math.pi:
                continue
            a0, a1 = float(actual[i, 0]), float(actual[i, 1])
            norm = math.hypot(a0, a1)
            if norm < TURN_THRESHOLD_N:
                continue  # as the model: no direction to keep below the threshold
            e0, e1 = a0 / norm, a1 / norm
            theta = min(self.theta[i], 0.5 * math.pi)
            sin, cos = math.sin(theta), math.cos(theta)
            # -sin(theta) e +/- cos(theta) e_perp, e_perp = (-e1, e0)
            cones[i] = np.array(
                [[-sin * e0 - cos * e1, -sin * e1 + cos * e0], [-sin * e0 + cos * e1, -sin * e1 - cos * e0]]
            )
            hi[rows] = 0.0
        empty = self._empty(na, lo, hi, cones, allowed)
        return ReachBounds(lo, hi, relaxed_lo, relaxed_hi, empty, cones)

    def _empty(self, na, lo, hi, cones, allowed) -> list[list[bool]]:
        out = [[False] * n for n in self.pieces]
        residual = (na - self.hi).tolist()  # of each piece's own rows at a (N): <= 0 inside
        lo_l, hi_l = lo.tolist(), hi.tolist()
        for i, p, axis_row, edges in self._tests:
            if allowed is not None and p not in allowed[i]:
                out[i][p] = True
            elif axis_row is not None:
                out[i][p] = lo_l[axis_row] > hi_l[axis_row] + EMPTY_TOL_N
            else:
                worst = max([residual[e] for e in edges])
                if worst <= EMPTY_TOL_N:
                    continue  # a lies in the piece: f = a is reachable
                if worst > self.radius[i]:
                    out[i][p] = True  # every point within the rate of a is outside the piece
                    continue
                block = self.blocks[(i, p)]
                normals = self.normals[block].copy()
                if cones[i] is not None:
                    normals[self.kinds[block] == CONE] = cones[i]
                out[i][p] = polygon_is_empty(normals, hi[block], self._vertices[i][p])
        return out
