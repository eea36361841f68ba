"""Enumeration, every open combination (the paper), and bounded enumeration, which solves a
combination only where its dual bound could beat the best found (``thrust_allocator.search``)."""

from __future__ import annotations

import numpy as np

from thrust_allocator.search.result import SearchResult, Solve, switching


def enumerate_all(
    combinations: list[tuple[int, ...]],
    solve: Solve,
    previous: tuple[int, ...],
    penalty: float,
    n_thrusters: int,
    closed: list[bool] | None = None,
) -> SearchResult:
    """One QP per combination, in the given order (ties keep the first); ``closed``: combinations
    left out (a piece with nothing within reach)."""
    out = SearchResult()
    for k, pieces in enumerate(combinations):
        if closed is None or not closed[k]:
            out.offer(pieces, solve(pieces), switching(pieces, previous, penalty), n_thrusters)
    return out


def bounded_enumeration(
    combinations: list[tuple[int, ...]],
    solve: Solve,
    lower_bounds: np.ndarray,
    k_previous: int,
    penalty: float,
    n_thrusters: int,
    closed: list[bool] | None = None,
) -> SearchResult:
    """The cheapest combination, solving only those whose lower bound (``dual_bounds``: -inf when
    none is known) could beat the best found: the previous step's combination (index ``k_previous``)
    first, then the others by increasing bound. Exact: a combination is skipped only when its
    optimum cannot be below the incumbent's (a tie keeps the incumbent). ``closed``: combinations
    left out (a piece with nothing within reach), the previous one too."""
    out = SearchResult()
    if closed is None or not closed[k_previous]:
        out.offer(combinations[k_previous], solve(combinations[k_previous]), 0.0, n_thrusters)
    # The others (not the previous one, solved first also when it failed, nor the closed ones) by
    # increasing bound; each pays the penalty: its bound plus it. In closed loop the first of them
    # usually cannot beat the previous one, and the search ends there.
    others = lower_bounds.tolist()  # a few values: Python's sort is cheaper than numpy's
    rest = [k for k in range(len(others)) if k != k_previous and (closed is None or not closed[k])]
    for k in sorted(rest, key=others.__getitem__):  # stable, as argsort kind="stable"
        if out.best is not None and others[k] + penalty >= out.best.ranked_cost:
            break  # the rest have bounds at least as high
        out.offer(combinations[k], solve(combinations[k]), penalty, n_thrusters)
    return out


class Enumeration:
    """One QP per open combination (the paper). ``solvers``: each combination's QP solver, by pieces.

    Every search has this interface: ``solver_of(pieces)`` and ``run(tau, solve, k_previous, sets)``,
    ``sets`` the step's (``step_sets``): the combinations they close and their lower bounds."""

    def __init__(self, solvers: dict, combinations: list[tuple[int, ...]], penalty: float) -> None:
        self.solvers = solvers
        self.solver_of = solvers.__getitem__  # solver_of(pieces): the QP solver of a search node
        self._all = combinations
        self._penalty = penalty
        self._n_thrusters = len(combinations[0])

    def run(self, tau: np.ndarray, solve: Solve, k_previous: int, sets) -> SearchResult:
        return enumerate_all(self._all, solve, self._all[k_previous], self._penalty, self._n_thrusters, sets.closed)


class BoundedEnumeration(Enumeration):
    """Enumeration that solves a combination only where its dual bound could beat the best found."""

    def run(self, tau: np.ndarray, solve: Solve, k_previous: int, sets) -> SearchResult:
        bounds = sets.lower_bounds(k_previous)
        return bounded_enumeration(self._all, solve, bounds, k_previous, self._penalty, self._n_thrusters, sets.closed)
