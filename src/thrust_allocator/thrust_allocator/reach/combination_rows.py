"""Each combination's QP rows at one step of rate-aware allocation (``reachable`` gives their bounds).

A combination's rows are the tau rows, each thruster's piece rows (its own,
then its rate rows) and the ubar box rows (``qp_problem``). Every step's
bounds live in one extended vector [tau (3) | every piece's rows (M) | box
rows (4h) | 0]; a combination takes its rows from it by an index (the last
slot pads the shorter ones). This module sets a solver's rows for a step
(bounds and the turn-rate cone's entries), keeps and evaluates the dual
bounds at the step's rows, and tells whether a limit binds.
"""

from __future__ import annotations

import numpy as np

from thrust_allocator.qp.dual_bounds import StepDualBounds
from thrust_allocator.reach.reachable import CONE, ReachableSets, ReachBounds


def combination_rate_rows(reach: ReachableSets, thrusters, pieces: tuple[int, ...]) -> list[np.ndarray]:
    """The rate rows' normals (k, 2) of each thruster's piece of ``pieces``: its block's rows after
    the piece's own (a segment has two own rows, a polygon one per edge)."""
    out = []
    for i, (thruster, p) in enumerate(zip(thrusters, pieces, strict=True)):
        own = len(thruster.regions[p].interval_rows()[1])
        out.append(reach.normals[reach.blocks[(i, p)]][own:])
    return out


class CombinationRows:
    """Where each combination's rows take their bounds, and this step's extended bounds."""

    def __init__(self, reach: ReachableSets, combinations, forms, bounded: bool) -> None:
        n_thrusters = len(reach.pieces)
        self._reach = reach
        self._m_rows = m_rows = reach.lo.size
        self._n_thrusters = n_thrusters
        self.lo = np.concatenate([np.zeros(3), reach.lo, np.full(4 * n_thrusters, -np.inf), [0.0]])
        self.hi = np.concatenate([np.zeros(3), reach.hi, np.zeros(4 * n_thrusters), [0.0]])
        self._relaxed_lo, self._relaxed_hi = self.lo.copy(), self.hi.copy()
        self.index = np.full((len(forms), max(f.lower.size for f in forms)), self.lo.size - 1)
        self.sizes = [f.lower.size for f in forms]
        self._cone_thrusters: list[list[int]] = []  # per combination: the thrusters with cone rows, in order
        cone_rows = []
        for k, c in enumerate(combinations):
            idx, cones, turning = [0, 1, 2], [], []
            for i, p in enumerate(c.pieces):
                block = reach.blocks[(i, p)]
                local = np.flatnonzero(reach.kinds[block] == CONE)
                if local.size:
                    cones.append(len(idx) + local)
                    turning.append(i)
                idx += [3 + g for g in range(block.start, block.stop)]
            idx += [3 + m_rows + j for j in range(4 * n_thrusters)]
            if len(idx) != self.sizes[k]:
                raise ValueError(f"combination {c.number}: {len(idx)} step rows for a form of {self.sizes[k]}")
            self.index[k, : len(idx)] = idx
            self._cone_thrusters.append(turning)
            cone_rows.append(np.concatenate(cones) if cones else np.zeros(0, dtype=int))
        # Per combination, every cone row in one block: its solver takes them in one update. A thruster
        # whose cone is inactive keeps its rows' last values (unbounded rows: they do not matter).
        self._cone_all = cone_rows
        self._cone_values = [f.constraints[r] for f, r in zip(forms, cone_rows, strict=True)]
        # Bounded search only: each combination's dual bound at the step's rows.
        self.dual = StepDualBounds(forms, cone_rows) if bounded else None
        self.rows: ReachBounds | None = None

    def begin(self, tau: np.ndarray, rows: ReachBounds) -> None:
        """This step's bounds: tau (3,) on the tau rows, ``rows`` (``ReachableSets.step``) on the rest."""
        m = self._m_rows
        self.lo[:3] = tau
        self.hi[:3] = tau
        self.lo[3 : 3 + m] = rows.lo
        self.hi[3 : 3 + m] = rows.hi
        self._relaxed_lo[3 : 3 + m] = rows.relaxed_lo
        self._relaxed_hi[3 : 3 + m] = rows.relaxed_hi
        self.rows = rows

    def prepare(self, k: int, solver) -> None:
        """Combination k's solver takes this step's bounds and cone rows."""
        idx = self.index[k, : self.sizes[k]]
        solver.set_bounds(self.lo[idx], self.hi[idx])
        values, changed = self._cone_values[k], False
        for j, i in enumerate(self._cone_thrusters[k]):  # two rows each
            cone = self.rows.cones[i]
            if cone is not None:
                values[2 * j : 2 * j + 2, 2 * i : 2 * i + 2] = cone
                changed = True
        if changed:
            solver.set_rows(self._cone_all[k], values)

    def keep(self, k: int, y: np.ndarray | None) -> None:
        """Combination k's multipliers from this step's solve (bounded search)."""
        if self.dual is not None:
            idx = self.index[k, : self.sizes[k]]
            self.dual.keep(k, y, self.lo[idx], self.hi[idx])

    def lower_bounds(self, wanted: list[int]) -> np.ndarray:
        """(K,) the lower bound of each combination in ``wanted`` at this step's rows (inf elsewhere:
        the search reads only those it may solve)."""
        out = np.full(len(self.sizes), np.inf)
        if wanted:
            index = self.index[wanted]
            out[wanted] = self.dual.bounds(self.lo[index], self.hi[index], wanted)
        return out

    def limits_bind(self, k: int, matrix: np.ndarray, f: np.ndarray, tol_n: float) -> bool:
        """Whether a limit side of combination k binds at f (2h,) within ``tol_n`` (N); ``matrix``: its
        solver's constraint rows. A side is a limit when its bound is tighter than without the limits."""
        idx = self.index[k, 3 : self.sizes[k] - 4 * self._n_thrusters]
        values = matrix[3 : 3 + idx.size, : f.size] @ f
        lo, hi = self.lo[idx], self.hi[idx]
        r_lo, r_hi = self._relaxed_lo[idx], self._relaxed_hi[idx]
        return bool((((hi < r_hi) & (values >= hi - tol_n)) | ((lo > r_lo) & (values <= lo + tol_n))).any())

    def relaxed_bounds(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Combination k's bounds this step without the limits (the tau rows aside)."""
        idx = self.index[k, : self.sizes[k]]
        return self._relaxed_lo[idx], self._relaxed_hi[idx]
