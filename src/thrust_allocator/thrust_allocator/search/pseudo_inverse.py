"""The unconstrained baseline's search: no QP at all."""

from __future__ import annotations

import numpy as np

from thrust_allocator.search.result import Candidate, SearchResult, Solve


class PseudoInverse:
    """The unconstrained baseline: U = B^+ tau, no QP; its answer names no piece (``step_sets.NoSets``
    finds the nearest)."""

    def __init__(self, b_pinv: np.ndarray) -> None:
        """``b_pinv``: B^+ (2h, 3), the allocator's."""
        self._b_pinv = b_pinv
        self._n_thrusters = b_pinv.shape[0] // 2

    def solver_of(self, pieces) -> None:
        return None

    def run(self, tau: np.ndarray, solve: Solve, k_previous: int, sets) -> SearchResult:
        return SearchResult(best=Candidate(0.0, (self._b_pinv @ tau).reshape(self._n_thrusters, 2), None))
