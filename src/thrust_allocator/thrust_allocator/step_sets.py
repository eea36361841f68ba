"""The sets a step allocates in: the paper's regions, what the thrusters reach this step, or none.

The allocator runs one sequence for every mode (``allocator``); what differs is
the step's sets, one of three objects chosen at construction, with one interface:

* ``begin(tau)``: the step's rows; ``closed`` then names the combinations left out.
* ``bind(solve_qp, solver_of)``, once: makes ``solve(pieces)``, a search node's
  solution at this step: its QP solver given this step's rows, solved
  (``solve_qp``: with the robust path), its multipliers kept where the bounded
  search reads them (``lower_bounds(k_previous)``).
* ``settle(candidate, solver_of)``: the search's answer as (combination k, the
  setpoints (h, 2) N to send, inside their pieces, the pieces, their largest
  residual N, whether a limit binds).
* ``shortfall(k, tau, achieved, solve)``: the limit-caused shortfall B U - B U_free.
* ``deliver(u, pieces)``: the forces the plant will apply (None: not modelled) and
  those tau_achieved = B f counts.

``IdealSets`` are the paper's regions (eq. (38)), ``ReachSets`` the part of each
piece a thruster reaches in one step from its actual force (``reachable``), and
``NoSets`` the pseudo-inverse baseline's: regions ignored.
"""

from __future__ import annotations

import numpy as np

from marine_common.thrust_regions import NearestPieces
from thrust_allocator.qp.dual_bounds import DualBounds
from thrust_allocator.qp.problem import QpForm
from thrust_allocator.reach.actual_forces import ActualForces, Unpredicted
from thrust_allocator.reach.combination_rows import CombinationRows
from thrust_allocator.reach.reachable import ReachableSets
from thrust_allocator.search.result import Candidate, SearchResult
from thrust_allocator.status import STATUS_OPTIMAL, STATUS_SUBOPTIMAL, STATUS_UNCONSTRAINED

# A limit row this close to its bound (N) counts as binding: the shortfall is then solved for, not
# assumed zero. Wider than the solvers' tolerance so that no binding limit is missed (OSQP at
# eps 1e-4 has stopped 1.07e-3 N inside a 5.5 N bound it should sit on, for a demand far beyond
# the limits); a row that only touches its bound gives U_free = U and a shortfall at solver precision.
LIMIT_BINDING_TOL_N = 1e-2
# A solver's pair outside its piece by more than this (N) is projected onto it; what lies within it
# is published as solved (1e-9 N is far below any thruster's resolution; DAQP and polished OSQP
# results are usually inside it, so the projection rarely runs).
PROJECT_TOL_N = 1e-9


class NoBounds:
    """The bounds of a search that reads none: nothing kept."""

    def keep(self, k: int, y: np.ndarray | None) -> None:
        pass


def qp_words(found: SearchResult, resolved: list[str]) -> tuple[int, str]:
    """(status, status text) of a step whose QPs gave an answer, from its failed QPs and this step's
    re-solved ones (``resolved``)."""
    again = "; re-solved by the robust path: " + ", ".join(resolved) if resolved else ""
    if found.unproven:
        return STATUS_SUBOPTIMAL, "suboptimal: not solved and not ruled out " + ", ".join(found.unproven) + again
    # failed QPs whose bound cannot beat the answer, or relaxations the search went below
    ruled_out = "; failed and not needed: " + ", ".join(found.failures) if found.failures else ""
    return STATUS_OPTIMAL, "optimal" + again + ruled_out


class IdealSets:
    """The paper's regions, the same at every step; ``actual`` predicts what the thrusters deliver
    (rate-unaware: predicted only, tau_achieved stays B U)."""

    def __init__(self, vessel, forms: list[QpForm], relaxed: list, actual: ActualForces | Unpredicted, bounded: bool):
        self._thrusters = vessel.thrusters
        self._b_matrix = vessel.configuration_matrix
        self._forms = forms
        self._index = {f.combination.pieces: k for k, f in enumerate(forms)}
        self.relaxed = relaxed  # per combination: the solver of its form without the limits
        self._actual = actual
        self.bounds = DualBounds(forms) if bounded else NoBounds()
        self._bounded = bounded
        self.closed = [False] * len(forms)  # every combination is open
        self.solve = None  # solve(pieces), made by bind
        # Per combination, the thrusters whose piece is one point (a failed thruster: the origin), with
        # that point: set exactly, whatever the solver's tolerance left there.
        self._points = [
            [(i, r.single_point) for i, r in enumerate(f.combination.regions) if r.single_point is not None]
            for f in forms
        ]
        self._tau = np.zeros(3)  # this step's (begin)

    def begin(self, tau: np.ndarray) -> None:
        self._tau = tau

    def bind(self, solve_qp, solver_of) -> None:
        """Make ``solve`` from the allocator's ``solve_qp`` and the search's ``solver_of``."""
        keep, index = self.bounds.keep, self._index

        def solve(pieces: tuple[int, ...]):
            return solve_qp(solver_of(pieces), self._tau)

        def solve_and_keep(pieces: tuple[int, ...]):
            sol = solve_qp(solver_of(pieces), self._tau)
            keep(index[pieces], sol.y)
            return sol

        self.solve = solve_and_keep if self._bounded else solve

    def lower_bounds(self, k_previous: int) -> np.ndarray:
        # The previous combination's is not needed: solved first.
        return self.bounds.bounds(self._tau, skip=k_previous)

    def settle(self, best: Candidate, solver_of) -> tuple[int, np.ndarray, tuple[int, ...], float, bool]:
        """(combination k, setpoints (h, 2) N, pieces, largest residual N, whether a limit binds)."""
        k = self._index[best.pieces]
        form = self._forms[k]
        u = best.u.copy()  # the solver's own buffer is overwritten by its next solve
        flat = u.reshape(-1)
        for i, point in self._points[k]:
            u[i] = point
        residuals = form.residuals(flat).tolist()  # a few values: Python's max is cheaper than numpy's
        worst = max(residuals)
        if worst > PROJECT_TOL_N:
            u = np.array(
                [t.regions[p].project(pair) for t, p, pair in zip(self._thrusters, best.pieces, u, strict=True)]
            )
            flat = u.reshape(-1)
            residuals = form.residuals(flat).tolist()
            worst = max(residuals)
        return k, u, best.pieces, max(worst, 0.0), form.limits_binding(flat, LIMIT_BINDING_TOL_N, residuals)

    def words(self, found: SearchResult, resolved: list[str]) -> tuple[int, str]:
        return qp_words(found, resolved)

    def shortfall(self, k: int, tau: np.ndarray, achieved: np.ndarray, solve) -> np.ndarray:
        """B U - B U_free (3,) for the optimal U of combination k (qp_problem docstring), ``achieved``
        = B U; ``solve``: the allocator's solve with its robust path."""
        sol = solve(self.relaxed[k], tau)
        if not sol.ok:
            return achieved - tau
        return achieved - self._b_matrix @ sol.z[: self._forms[k].n_u]

    def deliver(self, u: np.ndarray, pieces: tuple[int, ...]) -> tuple[np.ndarray | None, np.ndarray]:
        return self._actual.advance(u, pieces), u


class ReachSets(IdealSets):
    """Rate-aware: each step's QP chooses the force f each thruster delivers over the next step,
    inside what it reaches from its actual force (``reachable``, ``combination_rows``); the setpoints
    are those that give f, and tau_achieved = B f."""

    def __init__(self, vessel, forms, relaxed, actual: ActualForces, reach: ReachableSets, bounded: bool):
        super().__init__(vessel, forms, relaxed, actual, bounded=False)
        self._reach = reach
        self.rows = CombinationRows(reach, [f.combination for f in forms], forms, bounded)
        self._pieces = [f.combination.pieces for f in forms]

    def begin(self, tau: np.ndarray) -> None:
        self._tau = tau
        actual = self._actual
        rows = self._reach.step(actual.actual, actual.allowed())
        self.rows.begin(tau, rows)
        self.closed = [any(rows.empty[i][p] for i, p in enumerate(pieces)) for pieces in self._pieces]

    def bind(self, solve_qp, solver_of) -> None:
        prepare, keep, index = self.rows.prepare, self.rows.keep, self._index

        def solve(pieces: tuple[int, ...]):
            k, solver = index[pieces], solver_of(pieces)
            prepare(k, solver)  # this step's bounds and cone rows
            sol = solve_qp(solver, self._tau)
            keep(k, sol.y)
            return sol

        self.solve = solve

    def lower_bounds(self, k_previous: int) -> np.ndarray:
        # Bounds only of the combinations the search may solve after the previous one: with rates,
        # reach usually closes all but one or two.
        return self.rows.lower_bounds([k for k, shut in enumerate(self.closed) if not shut and k != k_previous])

    def settle(self, best: Candidate, solver_of):
        f, pieces = best.u, best.pieces
        k = self._index[pieces]
        u = self._actual.setpoints(f, pieces)
        violation = 0.0
        for i, p in enumerate(pieces):
            region = self._thrusters[i].regions[p]
            outside = region.constraint_violation(u[i])
            if outside > PROJECT_TOL_N:  # the inverse lag amplifies the solver's tolerance
                u[i] = region.project(u[i])
                outside = region.constraint_violation(u[i])
            violation = max(violation, outside)
        matrix = solver_of(pieces).rows_and_bounds()[2]
        binding = self.rows.limits_bind(k, matrix, f.reshape(-1), LIMIT_BINDING_TOL_N)
        return k, u, pieces, violation, binding

    def shortfall(self, k: int, tau: np.ndarray, achieved: np.ndarray, solve) -> np.ndarray:
        # This step's rows without the limits (``combination_rows``).
        self.relaxed[k].set_bounds(*self.rows.relaxed_bounds(k))
        return super().shortfall(k, tau, achieved, solve)

    def deliver(self, u: np.ndarray, pieces: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
        delivered = self._actual.advance(u, pieces)
        return delivered, delivered


class NoSets(IdealSets):
    """The pseudo-inverse baseline's: regions ignored. Its pairs are published as computed; it
    reports how far outside they are, and as limit-caused shortfall what the plant's clipping into
    the regions takes away."""

    def __init__(self, vessel, forms, actual: ActualForces | Unpredicted, nearest: NearestPieces) -> None:
        """``nearest``: the vessel's pieces nearest to a pair (the allocator's, as its fallback uses)."""
        super().__init__(vessel, forms, [], actual, bounded=False)
        self._nearest = nearest
        self._clipped = np.zeros(3)

    def settle(self, best: Candidate, solver_of):
        u = best.u
        pieces, clipped, distances = self._nearest(u)
        self._clipped = self._b_matrix @ (clipped - u).reshape(-1)
        return self._index[pieces], u, pieces, max(distances), True

    def words(self, found: SearchResult, resolved: list[str]) -> tuple[int, str]:
        return STATUS_UNCONSTRAINED, "pseudo-inverse, regions ignored"

    def shortfall(self, k: int, tau: np.ndarray, achieved: np.ndarray, solve) -> np.ndarray:
        return self._clipped
