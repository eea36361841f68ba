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
    return _Search(piece_counts, solve, locate, previous, penalty, n_thrusters).run()


class _Search:
    """One branch and bound: the stack of nodes to visit, the nodes seen and the answer so far."""

    def __init__(self, piece_counts, solve: Solve, locate: Locate, previous, penalty: float, n_thrusters: int):
        self._counts, self._solve, self._locate = piece_counts, solve, locate
        self._previous, self._penalty, self._n = previous, penalty, n_thrusters
        self.out = SearchResult()
        self._stack = [tuple(HULL if n > 1 else 0 for n in piece_counts)]
        self._seen: set[tuple[int, ...]] = set()

    def run(self) -> SearchResult:
        while self._stack:
            node = self._stack.pop()
            if node not in self._seen:
                self._seen.add(node)
                self._visit(node)
        return self.out

    def _branch(self, node: tuple[int, ...], i: int, pieces) -> None:
        """Push the children of ``node`` that fix thruster i to each of ``pieces``, the last popped first."""
        self._stack.extend((*node[:i], p, *node[i + 1 :]) for p in pieces)

    def _visit(self, node: tuple[int, ...]) -> None:
        out, previous = self.out, self._previous
        sol = self._solve(node)
        out.iterations += sol.iterations
        out.qp_solves += 1
        relaxed = [i for i, p in enumerate(node) if p == HULL]
        if not sol.ok:
            # A relaxed node is searched below all the same: its failure hides no combination.
            out.fail(node, sol, hides=not relaxed)
            if relaxed:
                self._branch(node, relaxed[0], range(self._counts[relaxed[0]]))
            return
        holds_previous = all(p in (HULL, q) for p, q in zip(node, previous, strict=True))
        bound = sol.objective + (0.0 if holds_previous else self._penalty)
        if out.best is not None and bound >= out.best.ranked_cost:
            return  # nothing below beats the incumbent (a tie keeps it)
        u = sol.z[: 2 * self._n].reshape(self._n, 2)
        landed, worst = self._land(node, relaxed, u)
        if worst is None:
            self._offer(landed, sol, u, holds_previous)
            return
        _, i, distances = worst
        self._branch(node, i, sorted(range(self._counts[i]), key=lambda k: -distances[k]))  # nearest popped first
        if out.best is None and holds_previous and previous not in self._seen:
            self._stack.append(previous)  # the previous step's answer first: usually the incumbent that prunes

    def _land(self, node: tuple[int, ...], relaxed: list[int], u: np.ndarray):
        """(the node's pieces with each relaxed thruster's landing piece, the relaxed thruster farthest
        outside its pieces as (distance N, thruster, distances), or None when every one landed)."""
        landed, worst = list(node), None
        for i in relaxed:
            piece, distances = self._locate(i, u[i])
            if piece is not None:
                landed[i] = piece
            elif worst is None or min(distances) > worst[0]:
                worst = (min(distances), i, distances)
        return tuple(landed), worst

    def _offer(self, pieces: tuple[int, ...], sol, u: np.ndarray, holds_previous: bool) -> None:
        """A relaxation that landed: feasible for the combination ``pieces``, so its optimum there."""
        out, previous, penalty = self.out, self._previous, self._penalty
        ranked = sol.objective + switching(pieces, previous, penalty)
        if out.best is None or ranked < out.best.ranked_cost:
            out.best = Candidate(ranked, u, pieces)
        if penalty > 0.0 and holds_previous and pieces != previous:
            self._stack.append(previous)  # it may win by the penalty it does not pay


class BranchAndBound(Enumeration):
    """Branch and bound over the union regions. ``relaxed_solver(pieces)``: the QP solver of a node
    that relaxes some thrusters (``HULL``), made at its first visit and warm from then on."""

    def __init__(self, solvers, combinations, penalty: float, piece_counts, locate: Locate, relaxed_solver) -> None:
        super().__init__(solvers, combinations, penalty)
        self._piece_counts = tuple(piece_counts)
        self._locate = locate
        self._relaxed_solver = relaxed_solver
        self.solver_of = self._solver_of

    def _solver_of(self, pieces: tuple[int, ...]):
        solver = self.solvers.get(pieces)
        if solver is None:
            solver = self.solvers[pieces] = self._relaxed_solver(pieces)
        return solver

    def run(self, tau: np.ndarray, solve: Solve, k_previous: int, sets) -> SearchResult:
        previous = self._all[k_previous]
        return branch_and_bound(self._piece_counts, solve, self._locate, previous, self._penalty, self._n_thrusters)
