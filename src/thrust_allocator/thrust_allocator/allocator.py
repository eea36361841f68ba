"""Thrust allocation over the region combinations (paper sections 3.3 and 4.2).

Each step finds the cheapest combination of the thrusters' convex pieces
(Table 3 for Cybership II) for eq. (38): solving a combination only where
its dual bound could beat the previous step's (``search`` bounded, the
default), one QP per combination (enumerate, the paper), or by branch and
bound over the union regions (``search.py``). An
optional switching penalty is added to the cost of every combination other
than the previous step's (default 0, as in the paper).

No answer is called optimal without proof. A QP that fails is solved again
by the robust path (``solvers.RobustQp``: DAQP from a cold start); one that
still fails and whose bound does not rule it out makes the step
``STATUS_SUBOPTIMAL`` (the best combination solved, the others named). When
every combination fails: the previous valid setpoints if they still lie in
their regions, else the least-squares solution projected into the regions;
the status says which.
The ``pinv`` solver is the unconstrained pseudo-inverse baseline (regions
ignored). Whatever the path, the setpoints of the QP solvers and fallbacks
lie inside their regions: a solver's pair outside its piece by more than
``PROJECT_TOL_N`` is projected onto it (a change of solver-tolerance size).

Each result also carries the limit-caused shortfall B U - B U_free (see
``qp_problem``): zero when no thrust limit binds, else from one more QP,
the relaxed form of the chosen combination. When every solver failed, the
whole slack counts as limit-caused (nothing better is known).

With actuator dynamics (``dynamics``, from the vessel file) the allocator
predicts each thruster's actual force from its own setpoints
(``actual_forces``). Rate-aware (``rate_limits``, the default then), each
step's QP chooses the force f each thruster delivers over the next step,
inside what the model can reach from its actual force (``reachable``): the
result's ``delivered`` is f and tau_achieved = B f, what the plant will
apply; the setpoints (``u``) are those that give f. A piece with nothing
within reach is left out; the bounded search keeps exact with bounds worked
out at each step's rows (``dual_bounds.StepDualBounds``). Rate-unaware, the
QP is the paper's and ``delivered`` is only predicted.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from marine_common.actuator_model import ThrusterDynamics
from marine_common.thrust_regions import NearestPieces, convex_hull
from marine_common.thruster_health import in_use
from marine_common.vessel import Vessel
from thrust_allocator.actual_forces import ActualForces
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.dual_bounds import DualBounds
from thrust_allocator.qp_problem import AllocationWeights, Combination, QpForm, combinations, paper_weights
from thrust_allocator.reachable import ReachableSets
from thrust_allocator.search import HULL, bounded_enumeration, branch_and_bound, enumerate_all
from thrust_allocator.solvers import SOLVERS, OsqpSettings, QpSolution, RobustQp, make_qp_solver
from thrust_allocator.step_rows import StepRowsIndex, extra_rows

# marine_msgs/AllocationStatus STATUS_* (a test checks that they agree)
STATUS_OPTIMAL = 0
STATUS_FALLBACK_PREVIOUS = 1
STATUS_FALLBACK_PROJECTED = 2
STATUS_REJECTED_INPUT = 3
STATUS_UNCONSTRAINED = 4
STATUS_SUBOPTIMAL = 5
STATUS_NAMES = {
    STATUS_OPTIMAL: "optimal",
    STATUS_FALLBACK_PREVIOUS: "fallback_previous",
    STATUS_FALLBACK_PROJECTED: "fallback_projected",
    STATUS_REJECTED_INPUT: "rejected_input",
    STATUS_UNCONSTRAINED: "unconstrained",
    STATUS_SUBOPTIMAL: "suboptimal",
}
# The statuses of a step whose setpoints are not the optimum of its QPs over every combination.
NOT_OPTIMAL = frozenset((STATUS_FALLBACK_PREVIOUS, STATUS_FALLBACK_PROJECTED, STATUS_SUBOPTIMAL))

# A limit row this close to its bound (N) counts as binding: the shortfall is then solved for, not
# assumed zero. Wider than the solvers' tolerance so that no binding limit is missed (OSQP at
# eps 1e-4 has stopped 1.07e-3 N inside a 5.5 N bound it should sit on, for a demand far beyond
# the limits); a row that only touches its bound gives U_free = U and a shortfall at solver precision.
LIMIT_BINDING_TOL_N = 1e-2
# A relaxed setpoint this close to a piece (N) has landed in it (the projection then puts it inside).
LANDED_TOL_N = 1e-7
# A solver's pair outside its piece by more than this (N) is projected onto it; what lies within it
# is published as solved (1e-9 N is far below any thruster's resolution; DAQP and polished OSQP
# results are usually inside it, so the projection rarely runs).
PROJECT_TOL_N = 1e-9
SEARCHES = ("enumerate", "bounded", "branch_and_bound")


@dataclass(slots=True)
class AllocationResult:
    """One allocation. Forces in N (body frame FRD); generalized forces [X, Y, N] in N, N, Nm."""

    u: np.ndarray  # (h, 2) thrust pairs
    pieces: tuple[int, ...]  # region piece of each thruster
    combination: int  # 1-based, Table 3 numbering
    tau_desired: np.ndarray
    tau_achieved: np.ndarray  # B U
    slack: np.ndarray  # S = B U - tau
    limit_shortfall: np.ndarray  # B U - B U_free: the part of S the thrust limits cause (zero when none binds)
    cost: float  # eq. (38) objective of the chosen combination (no switching penalty)
    status: int
    status_text: str
    solve_time_us: float
    iterations: int
    max_violation_n: float  # largest constraint residual (N) of a returned pair in its piece (pinv: distance)
    qp_solves: int = 0  # QPs solved this step
    robust_solves: int = 0  # of them, failed QPs the robust path solved
    delivered: np.ndarray | None = None  # (h, 2) N the thrusters' actual forces over the step (None: u)
    solve_cpu_us: float = 0.0  # the calling thread's CPU time of the step (us): solve_time_us less preemption

    @property
    def slack_norm(self) -> float:
        """|S| of eq. (38), mixed units (N and Nm) as the status reports it."""
        return math.hypot(*self.slack.tolist())


def _stacked_rows(regions) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, b, starts) of every piece's half-planes A u <= b stacked, and where each piece's rows start."""
    blocks = [r.inequalities() for r in regions]
    starts = np.cumsum([0] + [a.shape[0] for a, _ in blocks[:-1]])
    return np.vstack([a for a, _ in blocks]), np.concatenate([b for _, b in blocks]), starts


class ThrustAllocator:
    """Allocates a body-frame tau = [X, Y, N] to the vessel's thrusters."""

    def __init__(
        self,
        vessel: Vessel,
        weights: AllocationWeights | None = None,
        solver: str = AllocatorConfig.solver,
        switching_penalty: float = AllocatorConfig.switching_penalty,
        osqp_settings: OsqpSettings | None = None,
        search: str = AllocatorConfig.search,
        dynamics: list[ThrusterDynamics] | None = None,
        dt: float = AllocatorConfig.dt,
        rate_limits: bool = AllocatorConfig.rate_limits,
    ) -> None:
        """``weights``: None, the paper's (``AllocatorConfig``'s); ``dynamics``: per thruster (None:
        ideal thrusters, the paper); ``dt`` (s): one allocation step; ``rate_limits``: plan within
        what the dynamics can reach (module docstring)."""
        if solver not in SOLVERS:
            raise ValueError(f"unknown solver {solver!r} ({', '.join(SOLVERS)})")
        if search not in SEARCHES:
            raise ValueError(f"unknown search {search!r} ({', '.join(SEARCHES)})")
        self.search = search
        if not (np.isfinite(switching_penalty) and switching_penalty >= 0.0):
            raise ValueError("switching penalty must be finite and >= 0")
        self.vessel = vessel
        self.b_matrix = vessel.configuration_matrix
        self.b_pinv = np.linalg.pinv(self.b_matrix)
        h = len(vessel.thrusters)
        self.weights = weights.sized(h) if weights is not None else paper_weights(h)
        self.solver = solver
        self.switching_penalty = float(switching_penalty)
        self.combinations = combinations(vessel)
        if not (np.isfinite(dt) and dt > 0.0):
            raise ValueError(f"dt must be a positive finite number of seconds, got {dt}")
        if dynamics is not None and len(dynamics) != h:
            raise ValueError(f"dynamics: one per thruster ({h}), got {len(dynamics)}")
        enabled = dynamics is not None and any(d.enabled for d in dynamics)
        self.actual = ActualForces(vessel, dynamics, dt) if enabled else None
        self.rate_limits = bool(rate_limits and enabled and solver != "pinv")
        if self.rate_limits and search == "branch_and_bound":
            raise ValueError("rate limits: the search must be bounded or enumerate (branch_and_bound relaxes pieces)")
        self._reach = ReachableSets(vessel.thrusters, list(dynamics), dt) if self.rate_limits else None
        self.forms = [QpForm(self.b_matrix, c, self.weights, extra_rows=self._extra(c)) for c in self.combinations]
        settings = osqp_settings or OsqpSettings()
        self._settings = settings
        self._robust: dict[object, RobustQp] = {}  # a primary solver -> its robust path, made on its first failure
        self._resolved: list[str] = []  # this step's QPs that the robust path solved after the primary failed
        self._piece_counts = tuple(len(t.regions) for t in vessel.thrusters)
        # Branch and bound only: each thruster's hull (scipy's Qhull, imported then) and every piece's
        # half-planes stacked (eqs. (32), (37)), one product per landing test. Enumeration needs neither,
        # and the allocator is rebuilt on every reconfiguration.
        bnb = search == "branch_and_bound"
        self._hulls = tuple(convex_hull(t.regions) for t in vessel.thrusters) if bnb else ()
        self._piece_rows = [_stacked_rows(t.regions) for t in vessel.thrusters] if bnb else []
        self._nearest = NearestPieces([t.regions for t in vessel.thrusters])
        # Search node (pieces, HULL for a relaxed thruster) -> its QP solver; every combination's at once.
        self._qp_of: dict[tuple[int, ...], object] = (
            {}
            if solver == "pinv"
            else {
                c.pieces: make_qp_solver(solver, f, settings)
                for c, f in zip(self.combinations, self.forms, strict=True)
            }
        )
        # Combination number -> the solver of its relaxed form (the limit-caused shortfall), made here and
        # not at its first use: an OSQP setup (about 4 ms) inside a step made the run's first steps late.
        self._relaxed = (
            {}
            if solver == "pinv"
            else {
                c.number: make_qp_solver(
                    solver,
                    QpForm(self.b_matrix, c, self.weights, limits=False, extra_rows=self._extra(c)),
                    settings,
                )
                for c in self.combinations
            }
        )
        self._all_pieces = [c.pieces for c in self.combinations]
        self._index_of = {pieces: k for k, pieces in enumerate(self._all_pieces)}
        # Bounded enumeration only: each combination's dual bound, kept from its last solve.
        bounded = search == "bounded" and solver != "pinv"
        self._dual = DualBounds(self.forms) if bounded and not self.rate_limits else None
        self._steps = StepRowsIndex(self._reach, self.combinations, self.forms, bounded) if self.rate_limits else None
        # Per combination, the thrusters whose piece is one point (a failed thruster: the origin), with
        # that point: set exactly, whatever the solver's tolerance left there.
        self._points = [
            [(i, r.single_point) for i, r in enumerate(c.regions) if r.single_point is not None]
            for c in self.combinations
        ]
        self._pieces_of = {c.number: c.pieces for c in self.combinations}
        self._by_pieces = {c.pieces: c.number for c in self.combinations}
        h = len(vessel.thrusters)
        self._previous: tuple[np.ndarray, tuple[int, ...]] | None = None
        self._previous_combination = 1
        working = set(in_use(vessel))
        self._whole = [t.name in working for t in vessel.thrusters]  # the thrusters a measurement may set
        self._zero = (np.zeros((h, 2)), tuple(0 for _ in range(h)))

    def _extra(self, combination: Combination) -> list[np.ndarray] | None:
        """The rate rows of each thruster's piece in ``combination`` (``reachable``), or None."""
        return None if self._reach is None else extra_rows(self._reach, self.vessel.thrusters, combination.pieces)

    def _node_solver(self, pieces: tuple[int, ...]):
        """The QP solver of a search node (``HULL`` for a relaxed thruster), made once, warm from then on."""
        solver = self._qp_of.get(pieces)
        if solver is None:
            regions = tuple(
                self._hulls[i] if p == HULL else t.regions[p]
                for i, (t, p) in enumerate(zip(self.vessel.thrusters, pieces, strict=True))
            )
            form = QpForm(self.b_matrix, Combination(0, pieces, regions), self.weights)
            solver = self._qp_of[pieces] = make_qp_solver(self.solver, form, self._settings)
        return solver

    def _solve(self, primary, tau: np.ndarray) -> QpSolution:
        """``primary``'s solution at tau, or when it fails, the robust path's (status: both words)."""
        sol = primary.solve(tau)
        if sol.ok:
            return sol
        robust = self._robust.get(primary)
        if robust is None:
            robust = self._robust[primary] = RobustQp(primary.form)
        if self.rate_limits:
            robust.load(primary)  # this step's rows and bounds
        again = robust.solve(tau)
        again.iterations += sol.iterations
        if again.ok:
            self._resolved.append(f"{primary.form.combination.pieces}: {sol.status}")
        else:
            again.status = f"{sol.status}, then {robust.name}: {again.status}"
        return again

    def _locate(self, i: int, u: np.ndarray) -> tuple[int | None, list[float]]:
        """The piece of thruster i holding u (N) within LANDED_TOL_N, or None; the distance to each piece."""
        a, b, starts = self._piece_rows[i]
        distances = np.maximum.reduceat(a @ u - b, starts).tolist()  # largest residual per piece (N)
        inside = [k for k, d in enumerate(distances) if d <= LANDED_TOL_N]
        return (inside[0] if inside else None), distances

    def observe(self, measured: np.ndarray) -> int:
        """The thrusters' actual forces (h, 2) N measured at the start of the step to plan
        (``actual_forces``); returns how many differed from the prediction (0 without dynamics)."""
        if self.actual is None:
            return 0
        return self.actual.observe(measured, self._whole)

    def reset(self) -> None:
        self._previous = None
        self._previous_combination = 1
        if self.actual is not None:
            self.actual.reset()

    def _onto_pieces(self, u: np.ndarray, pieces: tuple[int, ...]) -> np.ndarray:
        """Each pair (h, 2) of ``u`` onto its piece of ``pieces`` (N)."""
        return np.array(
            [t.regions[p].project(pair) for t, p, pair in zip(self.vessel.thrusters, pieces, u, strict=True)]
        )

    def _limit_shortfall(self, number: int, tau: np.ndarray, achieved: np.ndarray) -> np.ndarray:
        """B U - B U_free (3,) for the optimal U of combination ``number`` (qp_problem docstring), where
        a thrust limit binds (zero elsewhere), ``achieved`` = B U. Rate-aware, U is the delivered f and
        the relaxed QP takes this step's rows without the limits (``step_rows``)."""
        form = self.forms[number - 1]
        relaxed = self._relaxed[number]
        if self._steps is not None:
            relaxed.set_bounds(*self._steps.relaxed_bounds(number - 1))
        sol = self._solve(relaxed, tau)
        if not sol.ok:
            return achieved - tau
        return achieved - self.b_matrix @ sol.z[: form.n_u]

    def _result(
        self, u, pieces, tau, status, text, started, iterations, violation=None, limit_shortfall=None, delivered=None
    ) -> AllocationResult:
        """The result; ``limit_shortfall`` None: the whole slack counted as limit-caused.

        ``violation`` None: measured here on ``u``, the pairs that are returned and published.
        ``delivered``: the forces the plant will apply (rate-aware), tau_achieved = B delivered.
        """
        if violation is None:
            violation = self.max_violation(u, pieces)
        flat = (u if delivered is None else delivered).reshape(-1)
        achieved = self.b_matrix @ flat
        slack = achieved - tau
        number = self._by_pieces[pieces]  # every thruster's piece: one of the combinations
        cost = self.forms[number - 1].cost(flat, slack)
        # Positional, in the fields' order: a third of the keyword form's cost, once per step.
        return AllocationResult(
            u,
            pieces,
            number,  # combination
            tau.copy(),  # tau_desired
            achieved,  # tau_achieved
            slack,
            slack.copy() if limit_shortfall is None else limit_shortfall,
            cost,
            status,
            text,  # status_text
            (time.perf_counter() - started) * 1e6,  # solve_time_us
            iterations,
            violation,  # max_violation_n
            0,  # qp_solves
            0,  # robust_solves
            delivered,
        )

    def max_violation(self, u: np.ndarray, pieces: tuple[int, ...]) -> float:
        """Largest constraint residual (N) of a pair in its region piece."""
        return max(
            t.regions[p].constraint_violation(u[i])
            for i, (t, p) in enumerate(zip(self.vessel.thrusters, pieces, strict=True))
        )

    def allocate(self, tau: np.ndarray) -> AllocationResult:
        """Allocate tau = [X, Y, N] (N, N, Nm); tau must be finite (the node checks)."""
        started, cpu_started = time.perf_counter(), time.thread_time_ns()
        tau = np.asarray(tau, dtype=float)
        self._resolved = []
        if self.rate_limits:
            result = self._within_reach(tau, started)
        else:
            result = self._allocate(tau, started)
            if self.actual is not None:  # rate-unaware: the plant's response only predicted
                result.delivered = self.actual.advance(result.u, result.pieces)
        result.solve_cpu_us = (time.thread_time_ns() - cpu_started) / 1e3
        return result

    def _allocate(self, tau: np.ndarray, started: float) -> AllocationResult:
        """The paper's allocation of tau (3,), with no regard to actuator dynamics."""
        h = len(self.vessel.thrusters)
        if self.solver == "pinv":
            u = (self.b_pinv @ tau).reshape(h, 2)
            pieces, clipped, distances = self._nearest(u)
            outside = max(distances)
            # The baseline's pairs are published as computed: report how far outside they are, and
            # as limit-caused shortfall what the plant's clipping into the regions takes away.
            shortfall = self.b_matrix @ (clipped - u).reshape(-1)
            return self._result(
                u, pieces, tau, STATUS_UNCONSTRAINED, "pseudo-inverse, regions ignored", started, 0, outside, shortfall
            )

        # The solvers' objective is the eq. (38) cost of their solution.
        if self._dual is not None:
            dual, numbers, solvers = self._dual, self._by_pieces, self._qp_of  # every combination's, made

            def solve_and_keep_bound(pieces: tuple[int, ...]):
                sol = self._solve(solvers[pieces], tau)
                dual.keep(numbers[pieces] - 1, sol.y)
                return sol

            k_previous = self._previous_combination - 1
            lower_bounds = dual.bounds(tau, skip=k_previous)  # the previous one's is not needed: solved first
            found = bounded_enumeration(
                self._all_pieces, solve_and_keep_bound, lower_bounds, k_previous, self.switching_penalty, h
            )
        else:
            previous = self._pieces_of[self._previous_combination]

            def solve(pieces: tuple[int, ...]):
                return self._solve(self._node_solver(pieces), tau)

            if self.search == "enumerate":
                found = enumerate_all(self._all_pieces, solve, previous, self.switching_penalty, h)
            else:
                found = branch_and_bound(self._piece_counts, solve, self._locate, previous, self.switching_penalty, h)
        best, iterations, failures = found.best, found.iterations, found.failures
        unproven = found.unproven

        if best is not None:
            u, pieces = best.u, best.pieces
            number = self._by_pieces[pieces]
            form = self.forms[number - 1]
            u = u.copy()  # the solver's own buffer is overwritten by its next solve
            flat = u.reshape(-1)
            for i, point in self._points[number - 1]:
                u[i] = point
            residuals = form.residuals(flat).tolist()  # a few values: Python's max is cheaper than numpy's
            worst = max(residuals)
            if worst > PROJECT_TOL_N:
                u = self._onto_pieces(u, pieces)
                flat = u.reshape(-1)
                residuals = form.residuals(flat).tolist()
                worst = max(residuals)
            status, text = self._words(failures, unproven)
            violation = max(worst, 0.0)
            binding = form.limits_binding(flat, LIMIT_BINDING_TOL_N, residuals)
            result = self._result(
                u, pieces, tau, status, text, started, iterations, violation, None if binding else np.zeros(3)
            )
            if binding:
                result.limit_shortfall = self._limit_shortfall(number, tau, result.tau_achieved)
            result.solve_time_us = (time.perf_counter() - started) * 1e6
        else:
            u, pieces, status, text = self._fallback_setpoints(
                tau, "all combinations failed (" + ", ".join(failures) + ")"
            )
            result = self._result(u, pieces, tau, status, text, started, iterations)
        return self._record(result, found)

    def _record(self, result: AllocationResult, found) -> AllocationResult:
        """The step's search counts on its result, which becomes the previous step's."""
        result.qp_solves = found.qp_solves
        result.robust_solves = len(self._resolved)
        self._previous = (result.u.copy(), result.pieces)
        self._previous_combination = result.combination
        return result

    def _fallback_setpoints(self, tau: np.ndarray, reason: str) -> tuple[np.ndarray, tuple[int, ...], int, str]:
        """(setpoints, pieces, status, text) when no QP answered: the previous setpoints if they still
        lie in their pieces, else the least-squares solution projected into the regions."""
        previous = self._previous
        if previous is not None and self.max_violation(*previous) <= PROJECT_TOL_N:
            return previous[0].copy(), previous[1], STATUS_FALLBACK_PREVIOUS, reason + "; previous setpoints reused"
        pieces, u, _ = self._nearest((self.b_pinv @ tau).reshape(len(self.vessel.thrusters), 2))
        text = reason + "; least-squares solution projected into the regions"
        return u, pieces, STATUS_FALLBACK_PROJECTED, text

    def _words(self, failures: list[str], unproven: list[str]) -> tuple[int, str]:
        """(status, status text) of a step that has an answer, from its failed QPs and this step's
        re-solved ones."""
        resolved = "; re-solved by the robust path: " + ", ".join(self._resolved) if self._resolved else ""
        if unproven:
            return STATUS_SUBOPTIMAL, "suboptimal: not solved and not ruled out " + ", ".join(unproven) + resolved
        # failed QPs whose bound cannot beat the answer, or relaxations the search went below
        ruled_out = "; failed and not needed: " + ", ".join(failures) if failures else ""
        return STATUS_OPTIMAL, "optimal" + resolved + ruled_out

    def hold(self, tau_desired: np.ndarray) -> AllocationResult:
        """The previous setpoints again (zero thrust if none), for a rejected input."""
        started = time.perf_counter()
        u, pieces = self._previous if self._previous is not None else self._zero
        delivered = self.actual.advance(u, pieces) if self.actual is not None else None
        result = self._result(
            u.copy(),
            pieces,
            np.asarray(tau_desired, dtype=float),
            STATUS_REJECTED_INPUT,
            "input rejected; previous setpoints repeated",
            started,
            0,
            delivered=delivered if self.rate_limits else None,
        )
        result.delivered = delivered
        result.limit_shortfall = np.zeros(3)  # the rejected tau was never allocated
        return result

    def take_state(self, other: ThrustAllocator) -> None:
        """Carry over from the allocator this one replaces (a reconfiguration, new parameters): the
        previous setpoints where their pieces still hold them, the actual forces and the modes."""
        if other._previous is not None and [len(t.regions) for t in other.vessel.thrusters] == list(self._piece_counts):
            u, pieces = other._previous
            if self.max_violation(u, pieces) <= PROJECT_TOL_N:
                self._previous = (u.copy(), pieces)
                self._previous_combination = self._by_pieces[pieces]
        if self.actual is not None and other.actual is not None:
            self.actual.take_over(other.actual, [not whole for whole in self._whole])

    def _within_reach(self, tau: np.ndarray, started: float) -> AllocationResult:
        """Rate-aware allocation (module docstring): the forces delivered over the next step chosen
        inside what each thruster can reach from its actual force."""
        actual, steps = self.actual, self._steps
        rows = self._reach.step(actual.actual, actual.allowed())
        steps.begin(tau, rows)
        closed = [any(rows.empty[i][p] for i, p in enumerate(pieces)) for pieces in self._all_pieces]
        index = self._index_of

        def solve(pieces: tuple[int, ...]):
            k = index[pieces]
            solver = self._qp_of[pieces]
            steps.prepare(k, solver)
            sol = self._solve(solver, tau)
            steps.keep(k, sol.y)
            return sol

        h = len(self.vessel.thrusters)
        k_previous = self._previous_combination - 1
        if steps.dual is not None:
            # Bounds only of the combinations the search may solve after the previous one: with rates,
            # reach usually closes all but one or two.
            lower_bounds = steps.lower_bounds([k for k, shut in enumerate(closed) if not shut and k != k_previous])
            found = bounded_enumeration(
                self._all_pieces, solve, lower_bounds, k_previous, self.switching_penalty, h, closed
            )
        else:
            previous = self._pieces_of[self._previous_combination]
            found = enumerate_all(self._all_pieces, solve, previous, self.switching_penalty, h, closed)
        failures, unproven = found.failures, found.unproven
        if found.best is None:
            reason = (
                "all combinations failed (" + ", ".join(failures) + ")" if failures else "no combination within reach"
            )
            u, pieces, status, text = self._fallback_setpoints(tau, reason)
            delivered = actual.advance(u, pieces)
            result = self._result(u, pieces, tau, status, text, started, found.iterations, delivered=delivered)
        else:
            f, pieces = found.best.u, found.best.pieces
            u = actual.setpoints(f, pieces)
            violation = 0.0
            for i, p in enumerate(pieces):
                region = self.vessel.thrusters[i].regions[p]
                outside = region.constraint_violation(u[i])
                if outside > PROJECT_TOL_N:  # the inverse lag amplifies the solver's tolerance
                    u[i] = region.project(u[i])
                    outside = region.constraint_violation(u[i])
                violation = max(violation, outside)
            k = index[pieces]
            matrix = self._qp_of[pieces].rows_and_bounds()[2]
            shortfall = None if steps.limits_bind(k, matrix, f.reshape(-1), LIMIT_BINDING_TOL_N) else np.zeros(3)
            delivered = actual.advance(u, pieces)
            status, text = self._words(failures, unproven)
            result = self._result(
                u, pieces, tau, status, text, started, found.iterations, violation, shortfall, delivered=delivered
            )
            if shortfall is None:
                result.limit_shortfall = self._limit_shortfall(k + 1, tau, result.tau_achieved)
        result.solve_time_us = (time.perf_counter() - started) * 1e6
        return self._record(result, found)


def build_allocator(config: AllocatorConfig, vessel: Vessel) -> ThrustAllocator:
    """The allocator of ``config`` (raises ValueError with a reason)."""
    weights = AllocationWeights(np.array(config.p_diag), np.array(config.q_diag), config.beta)
    settings = OsqpSettings(config.osqp_eps_abs, config.osqp_eps_rel, config.osqp_max_iter, config.osqp_polishing)
    dynamics = [t.dynamics for t in vessel.thrusters] if config.actuator_dynamics else None
    return ThrustAllocator(
        vessel,
        weights,
        config.solver,
        config.switching_penalty,
        settings,
        config.search,
        dynamics=dynamics,
        dt=config.dt,
        rate_limits=config.rate_limits,
    )
