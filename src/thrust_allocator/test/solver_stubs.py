"""A QP solver that always fails, to make a failure deterministic in a test (no iteration count or
floating-point path of a real solver decides it)."""

from __future__ import annotations

import math

from thrust_allocator.solvers import QpSolution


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


def fail_combination(allocator, pieces: tuple[int, ...], robust_too: bool) -> FailingQp:
    """Make combination ``pieces`` of ``allocator`` fail on its primary solver (and, ``robust_too``, on
    the robust path as well); returns the primary stub."""
    form = allocator._qp_of[pieces].form
    stub = allocator._qp_of[pieces] = FailingQp(form, "primary stub failure")
    if robust_too:
        allocator._robust[stub] = FailingQp(form, "robust stub failure")
    return stub


def fail_everything(allocator) -> None:
    """Every combination fails on both paths, and so does every relaxed (limit shortfall) QP."""
    for pieces in list(allocator._qp_of):
        fail_combination(allocator, pieces, robust_too=True)
    for number, form in enumerate(allocator.forms, start=1):
        relaxed = allocator._relaxed[number] = FailingQp(form, "relaxed stub failure")
        allocator._robust[relaxed] = FailingQp(form, "robust stub failure")
