"""Force capability of a thruster layout: the largest thrust in a direction that the thrusters
produce exactly, every one inside its region (paper section 3.2's regions, eq. (30)'s B).

For a direction d = [X, Y, N] (N, N, Nm per unit) the attainable lambdas with
tau = lambda d form an interval [0, lambda*]: each thruster's region is a union
of convex pieces that all contain the origin, so the attainable set (a union of
Minkowski sums of the pieces mapped by B) is star-shaped about the origin.
lambda* is the largest of the linear programs

    max lambda  s.t.  B u = lambda d,  u_i in the chosen piece of thruster i

over the combinations of pieces. A branch and bound over the thrusters keeps
this exact without solving every combination: a node fixes the pieces of the
first thrusters and relaxes the others to their convex hull
(``thrust_regions.convex_hull``), a superset, so its LP bounds every
combination below it; a node whose bound cannot beat the best combination
found is skipped. The LPs are solved by HiGHS (``highspy``): each node's LP is
built once and, from one direction to the next, only lambda's column changes,
so each solve starts from the previous basis.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import highspy
import numpy as np

from marine_common.thrust_regions import Region, convex_hull
from marine_common.vessel import Vessel

ORIGIN_TOL_N = 1e-9  # N: how far outside a piece the origin may be and still count as inside


class CapabilityError(ValueError):
    """The layout's capability cannot be computed as stated (a piece without the origin)."""


def check_star_shaped(vessel: Vessel) -> None:
    """CapabilityError naming each piece that does not contain the origin: the attainable set is
    then not star-shaped and a largest lambda does not bound every smaller one."""
    bad = []
    for thruster in vessel.thrusters:
        for region in thruster.regions:
            a, b = region.inequalities()
            if np.any(b < -ORIGIN_TOL_N):  # A 0 <= b fails
                bad.append(f"{thruster.name}.{region.mode}")
    if bad:
        raise CapabilityError(
            f"pieces without the origin: {', '.join(bad)}; the attainable forces are not star-shaped "
            "(a thrust reached need not be reached at a smaller scale), so no capability is defined"
        )


@dataclass(frozen=True)
class Capability:
    lam: float  # lambda* (the thrust in units of the direction vector)
    combination: tuple[int, ...]  # piece index per thruster of the best combination
    lps: int  # linear programs solved
    leaves: int  # combinations solved to the end (of the vessel's product of pieces)


class ForceCapability:
    """lambda*(d) of one vessel (its regions as they are: a failed or derated vessel from
    ``thruster_health.with_capacity``)."""

    def __init__(self, vessel: Vessel) -> None:
        check_star_shaped(vessel)
        self.vessel = vessel
        self._b = vessel.configuration_matrix  # (3, 2n)
        self._unions = [t.regions for t in vessel.thrusters]
        self._hulls = [convex_hull(r) for r in self._unions]
        # thrusters with several pieces are branched on, the others are fixed from the start
        self._branch = [i for i, r in enumerate(self._unions) if len(r) > 1]
        self._models: dict[tuple[int, ...], highspy.Highs] = {}  # one LP per search node, kept
        self._lam_col = 2 * len(self._unions)

    def _bound(self, fixed: tuple[int, ...], d: np.ndarray) -> float:
        """max lambda s.t. B u = lambda d at the search node ``fixed`` (the pieces of the first
        branched thrusters; the others' hulls); its LP is built the first time it is asked for."""
        model = self._models.get(fixed)
        if model is None:
            pieces = [u[0] if len(u) == 1 else h for u, h in zip(self._unions, self._hulls, strict=True)]
            for k, piece in enumerate(fixed):
                i = self._branch[k]
                pieces[i] = self._unions[i][piece]
            model = self._models[fixed] = _capability_model(self._b, pieces)
        for k in range(3):  # only the lambda column changes with the direction: a warm start
            model.changeCoeff(k, self._lam_col, -float(d[k]))
        model.run()
        if model.getModelStatus() != highspy.HighsModelStatus.kOptimal:
            # lambda = 0 is always feasible and the regions are bounded: this is the solver's failure
            raise CapabilityError(f"capability LP not solved: {model.modelStatusToString(model.getModelStatus())}")
        return float(model.getSolution().col_value[self._lam_col])

    def capability(self, d: np.ndarray, hint: tuple[int, ...] | None = None) -> Capability:
        """lambda* of direction ``d`` (3,) and the combination that reaches it (exact, see module).

        ``hint``: a combination (piece per thruster) solved first, e.g. the best one of a nearby
        direction: a good incumbent from the start lets the search skip more nodes."""
        d = np.asarray(d, dtype=float)
        leaf_depth = len(self._branch)
        best_lam, best, lps, leaves = -1.0, (), 0, 0
        if hint is not None and self._branch:
            best = tuple(hint[i] for i in self._branch)  # the hint as a leaf of the search
            best_lam, lps, leaves = self._bound(best, d), 1, 1
        root = self._bound((), d)
        lps += 1
        if not self._branch:  # one combination only: the root is it
            best_lam, leaves = root, 1
        # Best first: the node of the highest bound next; once no bound beats the incumbent, done.
        heap = [(-root, ())] if self._branch else []
        while heap and -heap[0][0] > best_lam:
            _, fixed = heapq.heappop(heap)
            for piece in range(len(self._unions[self._branch[len(fixed)]])):
                child = (*fixed, piece)
                bound = self._bound(child, d)
                lps += 1
                if bound <= best_lam:
                    continue
                if len(child) == leaf_depth:  # a leaf: one combination, solved exactly
                    best_lam, best, leaves = bound, child, leaves + 1
                else:
                    heapq.heappush(heap, (-bound, child))
        choice = [0] * len(self._unions)
        for k, piece in enumerate(best):
            choice[self._branch[k]] = piece
        return Capability(max(best_lam, 0.0) + 0.0, tuple(choice), lps, leaves)  # + 0.0: never -0.0

    def lam(self, d: np.ndarray) -> float:
        return self.capability(d).lam


def axis_limits(capability: ForceCapability) -> tuple[np.ndarray, np.ndarray]:
    """(largest (3,), smallest (3,)): the largest pure surge, sway and yaw [X, Y, N] (N, N, Nm) the
    vessel produces on one axis with the other two at zero, forward and backward: lambda* of +e_i
    and -e_i (module docstring). The smallest are <= 0."""
    eye = np.eye(3)
    largest = np.array([capability.lam(eye[i]) for i in range(3)])
    smallest = np.array([-capability.lam(-eye[i]) for i in range(3)]) + 0.0
    return largest, smallest


def direction(beta_rad: float, moment_per_n: float = 0.0) -> np.ndarray:
    """[cos beta, sin beta, m] (body frame FRD): a unit force at beta from the bow, positive to
    starboard, with a yaw moment of m Nm per N."""
    return np.array([np.cos(beta_rad), np.sin(beta_rad), moment_per_n])


def _capability_model(b: np.ndarray, pieces: list[Region]) -> highspy.Highs:
    """The LP of module docstring for ``pieces`` over columns [u (2n), lambda]: rows 0-2 are
    B u - lambda d = 0 (lambda's coefficients set per direction), then each piece's rows."""
    n = len(pieces)
    rows, lower, upper = [np.hstack([b, -np.ones((3, 1))])], [np.zeros(3)], [np.zeros(3)]
    for i, region in enumerate(pieces):
        c, low, high = region.interval_rows()  # l <= C u <= h: a segment's zero-width pair is one equality
        block = np.zeros((c.shape[0], 2 * n + 1))
        block[:, 2 * i : 2 * i + 2] = c
        rows.append(block)
        lower.append(np.where(np.isfinite(low), low, -highspy.kHighsInf))
        upper.append(np.where(np.isfinite(high), high, highspy.kHighsInf))
    matrix = np.vstack(rows)
    model = highspy.Highs()
    model.setOptionValue("output_flag", False)
    model.setOptionValue("presolve", "off")  # a few tens of rows: presolve costs more than it saves
    cost = np.zeros(2 * n + 1)
    cost[-1] = -1.0  # minimize -lambda
    col_lower = np.concatenate([np.full(2 * n, -highspy.kHighsInf), [0.0]])
    col_upper = np.full(2 * n + 1, highspy.kHighsInf)
    model.addCols(
        2 * n + 1,
        cost,
        col_lower,
        col_upper,
        0,
        np.array([], dtype=np.int32),
        np.array([], dtype=np.int32),
        np.array([]),
    )
    starts, indices, values = [], [], []
    for row in matrix:
        starts.append(len(indices))
        nonzero = np.flatnonzero(row)
        indices.extend(nonzero.tolist())
        values.extend(row[nonzero].tolist())
    model.addRows(
        matrix.shape[0],
        np.concatenate(lower),
        np.concatenate(upper),
        len(indices),
        np.array(starts, dtype=np.int32),
        np.array(indices, dtype=np.int32),
        np.array(values, dtype=float),
    )
    return model
