"""A QP solver that always fails, to make a failure deterministic in a test (no iteration count or
floating-point path of a real solver decides it)."""

from __future__ import annotations

import math

import numpy as np

from thrust_allocator.qp.solvers import QpSolution


class FailingQp:
    """Stands in for a solver of ``form``: every solve fails, after one counted iteration."""

    name = "stub"

    def __init__(self, form, status: str = "stub failure") -> None:
        self.form = form
        self.status = status
        self.calls = 0

    def solve(self, tau) -> QpSolution:
        self.calls += 1
        return QpSolution(None, False, self.status, 1, math.nan)

    def rows_and_bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The form's own rows and bounds (a robust path takes them after a failure)."""
        lower, upper = self.form.bounds(np.zeros(3))
        return lower, upper, self.form.constraints.copy()

    def load(self, primary) -> None:
        """As the robust path takes a failed primary's rows: nothing to take, it fails anyway."""


def fail_combination(allocator, pieces: tuple[int, ...], robust_too: bool) -> FailingQp:
    """Make combination ``pieces`` of ``allocator`` fail on its primary solver (and, ``robust_too``, on
    the robust path as well); returns the primary stub."""
    form = allocator._search.solvers[pieces].form
    stub = allocator._search.solvers[pieces] = FailingQp(form, "primary stub failure")
    if robust_too:
        allocator._robust[stub] = FailingQp(form, "robust stub failure")
    return stub


def fail_everything(allocator) -> None:
    """Every combination fails on both paths, and so does every relaxed (limit shortfall) QP."""
    for pieces in list(allocator._search.solvers):
        fail_combination(allocator, pieces, robust_too=True)
    for k, form in enumerate(allocator.forms):
        relaxed = allocator._sets.relaxed[k] = FailingQp(form, "relaxed stub failure")
        allocator._robust[relaxed] = FailingQp(form, "robust stub failure")
