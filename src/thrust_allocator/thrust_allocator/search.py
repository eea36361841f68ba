"""Which region combination: every one (paper section 3.3), or bounded searches with the same optimum.

Enumeration solves eq. (38) once per combination of the thrusters' convex
pieces (2^k for k two-piece thrusters) and keeps the cheapest. Bounded
enumeration skips every combination whose lower bound from the multipliers
of its last solve (``dual_bounds``) cannot beat the best found. Branch and
bound gets the same optimum, often with one QP: a node fixes some
thrusters to a piece and relaxes the others to the convex hull of their
pieces (``HULL``). The relaxation's optimum is a lower bound of every
combination below the node; when each relaxed thruster's setpoint lands in
one of its pieces, that point is feasible for the combination it names and
so is its optimum. Otherwise the search branches on the thruster farthest
outside its pieces, nearest piece first, and prunes nodes whose bound is no
better than the incumbent. With a switching penalty, a node that cannot
contain the previous combination has the penalty in its bound, and a landing
elsewhere is compared with the previous combination solved on its own.

A combination whose QP failed (after the allocator's robust re-solve) may
hold the optimum: such a failure is ``unproven``, and the answer is then not
known to be optimal. Enumeration solves every combination; bounded
enumeration solves one only while its bound could beat the incumbent, and
a later incumbent never costs less than that bound (it comes from a
combination with a bound at least as high), so every failure of either is
unproven. Branch and bound searches below a failed relaxation, so only a
failed leaf (no relaxed thruster) is.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

HULL = -1  # a thruster relaxed to the convex hull of its pieces

Solve = Callable[[tuple[int, ...]], object]  # pieces -> solvers.QpSolution
Locate = Callable[[int, np.ndarray], tuple[int | None, list[float]]]  # (thruster, u_i) -> (piece or None, distances)


class Candidate(NamedTuple):
    """The best combination found so far."""

    ranked_cost: float  # its eq. (38) cost plus the switching penalty it pays
    u: np.ndarray  # (h, 2) N its optimal pairs (the solver's buffer: copy before the next solve)
    pieces: tuple[int, ...]  # each thruster's piece


@dataclass(slots=True)
class SearchResult:
    best: Candidate | None = None
    iterations: int = 0
    qp_solves: int = 0
    failures: list[str] = field(default_factory=list)
    unproven: list[str] = field(default_factory=list)  # the failures that may hide the optimum

    def offer(self, pieces: tuple[int, ...], sol, extra: float, h: int) -> None:
        """Count the solve of combination ``pieces`` and keep it if its cost plus ``extra`` (the
        switching penalty it pays) beats the best so far (a tie keeps the best)."""
        self.iterations += sol.iterations
        self.qp_solves += 1
        if not sol.ok:
            self.fail(pieces, sol)
            return
        ranked = sol.objective + extra
        if self.best is None or ranked < self.best.ranked_cost:
            self.best = Candidate(ranked, sol.z[: 2 * h].reshape(h, 2), pieces)

    def fail(self, pieces: tuple[int, ...], sol, hides: bool = True) -> None:
        """A failed solve of ``pieces``; ``hides``: whether the optimum may lie there."""
        self.failures.append(f"{pieces}: {sol.status}")
        if hides:
            self.unproven.append(self.failures[-1])


def _switching(pieces: tuple[int, ...], previous: tuple[int, ...], penalty: float) -> float:
    """The switching penalty combination ``pieces`` pays: none for the previous step's."""
    return penalty if pieces != previous else 0.0


def enumerate_all(
    combinations: list[tuple[int, ...]],
    solve: Solve,
    previous: tuple[int, ...],
    penalty: float,
    h: int,
    closed: list[bool] | None = None,
) -> SearchResult:
    """One QP per combination, in the given order (ties keep the first); ``closed``: combinations
    left out (a piece with nothing within reach)."""
    out = SearchResult()
    for k, pieces in enumerate(combinations):
        if closed is None or not closed[k]:
            out.offer(pieces, solve(pieces), _switching(pieces, previous, penalty), h)
    return out


def bounded_enumeration(
    combinations: list[tuple[int, ...]],
    solve: Solve,
    lower_bounds: np.ndarray,
    k_previous: int,
    penalty: float,
    h: int,
    closed: list[bool] | None = None,
) -> SearchResult:
    """The cheapest combination, solving only those whose lower bound (``dual_bounds``: -inf when
    none is known) could beat the best found: the previous step's combination (index ``k_previous``)
    first, then the others by increasing bound. Exact: a combination is skipped only when its
    optimum cannot be below the incumbent's (a tie keeps the incumbent). ``closed``: combinations
    left out (a piece with nothing within reach), the previous one too."""
    out = SearchResult()
    if closed is None or not closed[k_previous]:
        out.offer(combinations[k_previous], solve(combinations[k_previous]), 0.0, h)
    # The others (not the previous one, solved first also when it failed, nor the closed ones) by
    # increasing bound; each pays the penalty: its bound plus it. In closed loop the first of them
    # usually cannot beat the previous one, and the search ends there.
    others = lower_bounds.tolist()  # a few values: Python's sort is cheaper than numpy's
    rest = [k for k in range(len(others)) if k != k_previous and (closed is None or not closed[k])]
    for k in sorted(rest, key=others.__getitem__):  # stable, as argsort kind="stable"
        if out.best is not None and others[k] + penalty >= out.best.ranked_cost:
            break  # the rest have bounds at least as high
        out.offer(combinations[k], solve(combinations[k]), penalty, h)
    return out


def branch_and_bound(
    piece_counts: tuple[int, ...], solve: Solve, locate: Locate, previous: tuple[int, ...], penalty: float, h: int
) -> SearchResult:
    """The cheapest combination (ranked cost with the switching penalty), exact up to the QP solver."""
    out = SearchResult()
    root = tuple(HULL if n > 1 else 0 for n in piece_counts)
    stack, seen = [root], set()
    while stack:
        node = stack.pop()
        if node in seen:
            continue
        seen.add(node)
        sol = solve(node)
        out.iterations += sol.iterations
        out.qp_solves += 1
        relaxed = [i for i, p in enumerate(node) if p == HULL]
        if not sol.ok:
            # A relaxed node is searched below all the same: its failure hides no combination.
            out.fail(node, sol, hides=not relaxed)
            if relaxed:
                i = relaxed[0]
                stack.extend((*node[:i], p, *node[i + 1 :]) for p in range(piece_counts[i]))
            continue
        holds_previous = all(p in (HULL, q) for p, q in zip(node, previous, strict=True))
        bound = sol.objective + (0.0 if holds_previous else penalty)
        if out.best is not None and bound >= out.best.ranked_cost:
            continue  # nothing below beats the incumbent (a tie keeps it)
        u = sol.z[: 2 * h].reshape(h, 2)
        landed, worst = list(node), None
        for i in relaxed:
            piece, distances = locate(i, u[i])
            if piece is not None:
                landed[i] = piece
            elif worst is None or min(distances) > worst[0]:
                worst = (min(distances), i, distances)
        if worst is None:
            pieces = tuple(landed)
            ranked = sol.objective + _switching(pieces, previous, penalty)
            if out.best is None or ranked < out.best.ranked_cost:
                out.best = Candidate(ranked, u, pieces)
            if penalty > 0.0 and holds_previous and pieces != previous:
                stack.append(previous)  # it may win by the penalty it does not pay
            continue
        _, i, distances = worst
        for p in sorted(range(piece_counts[i]), key=lambda k: -distances[k]):  # nearest popped first
            stack.append((*node[:i], p, *node[i + 1 :]))
        if out.best is None and holds_previous and previous not in seen:
            stack.append(previous)  # the previous step's answer first: usually the incumbent that prunes
    return out


class Enumeration:
    """One QP per open combination (the paper). ``solvers``: each combination's QP solver, by pieces.

    Every search has this interface: ``solver_of(pieces)`` and ``run(tau, solve, k_previous, sets)``,
    ``sets`` the step's (``step_sets``): the combinations they close and their lower bounds."""

    def __init__(self, solvers: dict, combinations: list[tuple[int, ...]], penalty: float) -> None:
        self.solvers = solvers
        self._all = combinations
        self._penalty = penalty
        self._h = len(combinations[0])

    def solver_of(self, pieces: tuple[int, ...]):
        return self.solvers[pieces]

    def run(self, tau: np.ndarray, solve: Solve, k_previous: int, sets) -> SearchResult:
        return enumerate_all(self._all, solve, self._all[k_previous], self._penalty, self._h, sets.closed)


class BoundedEnumeration(Enumeration):
    """Enumeration that solves a combination only where its dual bound could beat the best found."""

    def run(self, tau: np.ndarray, solve: Solve, k_previous: int, sets) -> SearchResult:
        bounds = sets.lower_bounds(k_previous)
        return bounded_enumeration(self._all, solve, bounds, k_previous, self._penalty, self._h, sets.closed)


class BranchAndBound(Enumeration):
    """Branch and bound over the union regions. ``relaxed_solver(pieces)``: the QP solver of a node
    that relaxes some thrusters (``HULL``), made at its first visit and warm from then on."""

    def __init__(self, solvers, combinations, penalty: float, piece_counts, locate: Locate, relaxed_solver) -> None:
        super().__init__(solvers, combinations, penalty)
        self._piece_counts = tuple(piece_counts)
        self._locate = locate
        self._relaxed_solver = relaxed_solver

    def solver_of(self, pieces: tuple[int, ...]):
        solver = self.solvers.get(pieces)
        if solver is None:
            solver = self.solvers[pieces] = self._relaxed_solver(pieces)
        return solver

    def run(self, tau: np.ndarray, solve: Solve, k_previous: int, sets) -> SearchResult:
        previous = self._all[k_previous]
        return branch_and_bound(self._piece_counts, solve, self._locate, previous, self._penalty, self._h)


class PseudoInverse:
    """The unconstrained baseline: U = B^+ tau, no QP; its answer names no piece (``step_sets.NoSets``
    finds the nearest)."""

    def __init__(self, b_matrix: np.ndarray) -> None:
        self._b_pinv = np.linalg.pinv(b_matrix)
        self._h = b_matrix.shape[1] // 2

    def solver_of(self, pieces) -> None:
        return None

    def run(self, tau: np.ndarray, solve: Solve, k_previous: int, sets) -> SearchResult:
        return SearchResult(best=Candidate(0.0, (self._b_pinv @ tau).reshape(self._h, 2), None))
