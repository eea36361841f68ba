"""QP solvers behind one interface: one solver object per region combination.

``OsqpQp``: OSQP (ADMM), set up once; each step updates only the tau rows
(OSQP takes whole bound vectors, the other entries stay as set up), with
polishing and warm start so that the active set is solved exactly. With
polishing on, a solution counts only when its polish succeeded: ADMM's own
iterate is optimal only to its tolerance, which on ill-conditioned weights
(Q = 1e6 I) can leave the wrong combination cheapest; the allocator then
takes the combination to the robust path. Measured: polishing failed on 2
of 2189 solves of random tau and 1 of 6057 of a smooth sequence (paper
weights).
``DaqpQp``: DAQP (dual active set, exact), one workspace per combination.
``RobustQp``: the path a failed solve is taken again by, DAQP from a cold
start (no working set or iterate carried over: the same answer on every
machine). Each reports success only when its solver says optimal.
"""

from __future__ import annotations

import math
import signal
from dataclasses import dataclass

import numpy as np

from marine_common.finite import all_finite
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.qp.problem import QpForm

# DAQP reads |bound| >= 1e30 as "no bound".
_DAQP_INF = 1e30


@dataclass(slots=True)
class QpSolution:
    z: np.ndarray | None  # (n,) [U, S, ubar] or None on failure
    ok: bool
    status: str
    iterations: int
    objective: float  # 0.5 z^T H z + g^T z = U^T P U + S^T Q S + beta ubar
    y: np.ndarray | None = None  # (rows,) multipliers, H z + g + C^T y = 0 (y > 0: upper bound active)


@dataclass(frozen=True)
class OsqpSettings:
    eps_abs: float = AllocatorConfig.osqp_eps_abs
    eps_rel: float = AllocatorConfig.osqp_eps_rel
    max_iter: int = AllocatorConfig.osqp_max_iter
    polishing: bool = AllocatorConfig.osqp_polishing
    warm_starting: bool = True


def _bound_rows(lower: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(l, h, tau rows): l and h (m,) as the two rows of one array, and the view (2, 3) of both
    bounds of the tau rows, so that a step sets them with one assignment."""
    both = np.vstack([lower, upper])
    return both[0], both[1], both[:, :3]


class OsqpQp:
    """OSQP behind the interface. Its warm start (the last iterate and the step size rho it adapted)
    lives in its C workspace: ``snapshot_extra`` states it as the last solve left it (the solution
    and multipliers OSQP returned, its rho estimate) and ``restore_extra`` sets it again
    (``marine_common.snapshot``)."""

    name = "osqp"

    def __init__(self, form: QpForm, settings: OsqpSettings = OsqpSettings()) -> None:
        import osqp
        import scipy.sparse as sparse

        self.form = form
        self._solved = osqp.SolverStatus.OSQP_SOLVED
        self._polishing = settings.polishing
        self._interrupted = osqp.SolverStatus.OSQP_SIGINT
        self._solver = osqp.OSQP()
        self._lower, self._upper, self._tau_rows = _bound_rows(*form.bounds(np.zeros(3)))
        lower, upper = self._lower, self._upper
        self._zero_x, self._zero_y = np.zeros(form.n), np.zeros(lower.size)
        self._rho0 = 0.1  # OSQP's default initial rho
        self._warm: tuple[np.ndarray, np.ndarray, float] | None = None  # (x, y, rho) after the last solve
        constraints = sparse.csc_matrix(form.constraints)
        self._dense = form.constraints.copy()  # for row updates: the CSC data in its own order
        coo = constraints.tocoo()
        order = np.lexsort((coo.row, coo.col))  # CSC: by column, then row
        self._data_rows, self._data_cols = coo.row[order], coo.col[order]
        self._solver.setup(
            sparse.triu(sparse.csc_matrix(form.hessian), format="csc"),
            form.gradient,
            constraints,
            lower,
            upper,
            verbose=False,
            eps_abs=settings.eps_abs,
            eps_rel=settings.eps_rel,
            max_iter=settings.max_iter,
            polishing=settings.polishing,
            warm_starting=settings.warm_starting,
        )

    SNAPSHOT_SKIP = ("_warm",)  # stated by snapshot_extra

    def snapshot_extra(self) -> dict:
        if self._warm is None:
            return {}
        x, y, rho = self._warm
        return {"x": x, "y": y, "rho": rho}

    def restore_extra(self, extra: dict) -> None:
        """The constraint rows and bounds restored into the arrays go to the workspace, then the warm start."""
        self._solver.update(Ax=self._dense[self._data_rows, self._data_cols], l=self._lower, u=self._upper)
        if "x" in extra:
            x, y, rho = np.asarray(extra["x"]), np.asarray(extra["y"]), float(extra["rho"])
            self._warm = (x.copy(), y.copy(), rho)
            self._solver.update_settings(rho=rho)
            self._solver.warm_start(x=x, y=y)

    def set_bounds(self, lower: np.ndarray, upper: np.ndarray) -> None:
        """Every row's bounds (m,) for the next solves (the tau rows are set by each solve)."""
        self._lower[:], self._upper[:] = lower, upper

    def rows_and_bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(lower, upper, constraint matrix) as the next solve takes them (the tau rows aside)."""
        return self._lower, self._upper, self._dense

    def set_rows(self, rows: np.ndarray, values: np.ndarray) -> None:
        """Rows ``rows`` of the constraint matrix on U take ``values`` (k, n); the sparsity stays."""
        self._dense[rows] = values
        self._solver.update(Ax=self._dense[self._data_rows, self._data_cols])

    def solve(self, tau: np.ndarray) -> QpSolution:
        self._tau_rows[:] = tau  # l = h = tau on the tau rows
        self._solver.update(l=self._lower, u=self._upper)
        result = self._solver.solve(raise_error=False)
        iterations = result.info.iter
        if result.info.status_val == self._interrupted:
            # OSQP takes SIGINT for itself while it solves ("Solver interrupted"): hand the
            # interrupt on to the process's own handler, so that Ctrl-C stops the node.
            signal.raise_signal(signal.SIGINT)
        if result.info.status_val != self._solved:
            # A warm start (iterate and adapted rho) from a distant previous problem can stall
            # ADMM; retry once from zero with the initial step size.
            self._solver.warm_start(x=self._zero_x, y=self._zero_y)
            self._solver.update_settings(rho=self._rho0)
            result = self._solver.solve(raise_error=False)
            iterations += result.info.iter
        info = result.info
        if result.x is not None and result.y is not None:
            self._warm = (result.x.copy(), result.y.copy(), float(info.rho_estimate))
        ok = info.status_val == self._solved and result.x is not None and all_finite(result.x)
        status = info.status
        if ok and self._polishing and info.status_polish != 1:
            ok, status = False, f"{status}, polishing failed"
        return QpSolution(
            result.x if ok else None, bool(ok), status, iterations, info.obj_val, result.y if ok else None
        )


class DaqpQp:
    """DAQP behind the interface. Its working set lives in its C workspace, which its Python
    interface does not expose: a restored DaqpQp (``marine_common.snapshot``) takes the restored rows
    and bounds and starts its next solve cold. These QPs are strictly convex, so the optimum is
    the same; only the path to it (iterations) differs."""

    name = "daqp"

    def __init__(self, form: QpForm, workspace: bool = True) -> None:
        """``workspace`` False: the problem's arrays only, no warm DAQP workspace (``RobustQp``)."""
        import daqp

        self.form = form
        lower, upper = form.bounds(np.zeros(3))
        self._lower, self._upper, self._tau_rows = _bound_rows(
            np.where(np.isfinite(lower), lower, -_DAQP_INF), np.where(np.isfinite(upper), upper, _DAQP_INF)
        )
        self._matrices = (
            np.ascontiguousarray(form.hessian),
            np.ascontiguousarray(form.gradient),
            np.array(form.constraints, order="C"),  # its own copy: rows may be set (set_rows)
        )
        self._sense = np.where(form.equality, 5, 0).astype(np.int32)
        if workspace:
            self._model = daqp.Model()
            self._model.setup(*self._matrices, self._upper, self._lower, self._sense)

    def restore_extra(self, _extra: dict) -> None:
        if hasattr(self, "_model"):
            self._model.update(A=self._matrices[2], bupper=self._upper, blower=self._lower)

    def set_bounds(self, lower: np.ndarray, upper: np.ndarray) -> None:
        """Every row's bounds (m,) for the next solves (infinite ones as DAQP's 1e30)."""
        np.minimum(np.maximum(lower, -_DAQP_INF, out=self._lower), _DAQP_INF, out=self._lower)
        np.minimum(np.maximum(upper, -_DAQP_INF, out=self._upper), _DAQP_INF, out=self._upper)

    def rows_and_bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(lower, upper, constraint matrix) as the next solve takes them (the tau rows aside)."""
        return self._lower, self._upper, self._matrices[2]

    def set_rows(self, rows: np.ndarray, values: np.ndarray) -> None:
        """Rows ``rows`` of the constraint matrix take ``values`` (k, n)."""
        self._matrices[2][rows] = values
        self._model.update(A=self._matrices[2])

    def solve(self, tau: np.ndarray) -> QpSolution:
        self._tau_rows[:] = tau  # l = h = tau on the tau rows
        self._model.update(bupper=self._upper, blower=self._lower)
        return _daqp_solution(*self._model.solve())


def _daqp_solution(x, fval, exitflag, info) -> QpSolution:
    if exitflag == 1 and math.isfinite(fval):
        return QpSolution(x, True, "optimal", info["iterations"], fval, info["lam"])
    return QpSolution(None, False, f"exitflag {exitflag}", info["iterations"], fval)


class RobustQp(DaqpQp):
    """DAQP from a cold start every time (``daqp.solve``): for a combination whose solve failed.

    An active-set method ends in finitely many steps on these strictly convex QPs, and nothing of an
    earlier problem (a warm iterate, an adapted step size, a working set) enters, so the answer does
    not depend on the path the primary solver took. Measured against OSQP with ten times the
    iterations on forced failures: ``scripts/bench_allocation.py --resolve``.
    """

    name = "daqp (cold)"

    def __init__(self, form: QpForm) -> None:
        super().__init__(form, workspace=False)  # each solve sets up its own
        import daqp

        self._solve_cold = daqp.solve

    def set_rows(self, rows: np.ndarray, values: np.ndarray) -> None:
        """Rows ``rows`` of the constraint matrix take ``values`` (k, n), for the next solves."""
        self._matrices[2][rows] = values

    def load(self, primary) -> None:
        """Take the bounds and constraint rows a step gave ``primary`` (rate-aware allocation)."""
        lower, upper, matrix = primary.rows_and_bounds()
        self.set_bounds(lower, upper)
        self._matrices[2][:] = matrix

    def solve(self, tau: np.ndarray) -> QpSolution:
        self._tau_rows[:] = tau
        return _daqp_solution(*self._solve_cold(*self._matrices, self._upper, self._lower, self._sense))


SOLVERS = ("osqp", "daqp", "pinv")


def make_qp_solver(name: str, form: QpForm, osqp_settings: OsqpSettings = OsqpSettings()):
    if name == "osqp":
        return OsqpQp(form, osqp_settings)
    if name == "daqp":
        return DaqpQp(form)
    raise ValueError(f"unknown QP solver {name!r} ({', '.join(SOLVERS[:2])})")
