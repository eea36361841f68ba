"""A search's answer: the best combination found, the QPs it took and the failures it met
(``thrust_allocator.search``)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

Solve = Callable[[tuple[int, ...]], object]  # pieces -> solvers.QpSolution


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

    def offer(self, pieces: tuple[int, ...], sol, extra: float, n_thrusters: int) -> None:
        """Count the solve of combination ``pieces`` and keep it if its cost plus ``extra`` (the
        switching penalty it pays) beats the best so far (a tie keeps the best)."""
        self.iterations += sol.iterations
        self.qp_solves += 1
        if not sol.ok:
            self.fail(pieces, sol)
            return
        ranked = sol.objective + extra
        if self.best is None or ranked < self.best.ranked_cost:
            self.best = Candidate(ranked, sol.z[: 2 * n_thrusters].reshape(n_thrusters, 2), pieces)

    def fail(self, pieces: tuple[int, ...], sol, hides: bool = True) -> None:
        """A failed solve of ``pieces``; ``hides``: whether the optimum may lie there."""
        self.failures.append(f"{pieces}: {sol.status}")
        if hides:
            self.unproven.append(self.failures[-1])


def switching(pieces: tuple[int, ...], previous: tuple[int, ...], penalty: float) -> float:
    """The switching penalty combination ``pieces`` pays: none for the previous step's."""
    return penalty if pieces != previous else 0.0
