"""Branch and bound over the union regions: relaxations to each thruster's convex hull bound
the combinations below them (``thrust_allocator.search``)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from thrust_allocator.search.enumeration import Enumeration
from thrust_allocator.search.result import Candidate, SearchResult, Solve, switching

HULL = -1  # a thruster relaxed to the convex hull of its pieces

Locate = Callable[[int, np.ndarray], tuple[int | None, list[float]]]  # (thruster, u_i) -> (piece or None, distances)


def branch_and_bound(
    piece_counts: tuple[int, ...],
    solve: Solve,
    locate: Locate,
    previous: tuple[int, ...],
    penalty: float,
    n_thrusters: int,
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
        u = sol.z[: 2 * n_thrusters].reshape(n_thrusters, 2)
        landed, worst = list(node), None
        for i in relaxed:
            piece, distances = locate(i, u[i])
            if piece is not None:
                landed[i] = piece
            elif worst is None or min(distances) > worst[0]:
                worst = (min(distances), i, distances)
        if worst is None:
            pieces = tuple(landed)
            ranked = sol.objective + switching(pieces, previous, penalty)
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
        return branch_and_bound(self._piece_counts, solve, self._locate, previous, self._penalty, self._n_thrusters)
