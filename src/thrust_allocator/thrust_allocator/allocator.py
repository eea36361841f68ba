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
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.qp.problem import AllocationWeights, Combination, QpForm, combinations, paper_weights
from thrust_allocator.qp.solvers import SOLVERS, OsqpSettings, QpSolution, RobustQp, make_qp_solver
from thrust_allocator.reach.actual_forces import ActualForces, Unpredicted
from thrust_allocator.reach.combination_rows import combination_rate_rows
from thrust_allocator.reach.reachable import ReachableSets
from thrust_allocator.search.branch_and_bound import HULL, BranchAndBound
from thrust_allocator.search.enumeration import BoundedEnumeration, Enumeration
from thrust_allocator.search.pseudo_inverse import PseudoInverse
from thrust_allocator.search.result import SearchResult
from thrust_allocator.status import STATUS_FALLBACK_PREVIOUS, STATUS_FALLBACK_PROJECTED, STATUS_REJECTED_INPUT
from thrust_allocator.step_sets import PROJECT_TOL_N, IdealSets, NoSets, ReachSets

# A relaxed setpoint this close to a piece (N) has landed in it (the projection then puts it inside).
LANDED_TOL_N = 1e-7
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
    # The calling thread's CPU time of the step (us): solve_time_us less preemption. Measured by the
    # allocation loop, not here: a thread's CPU clock is a system call, about 3 us a step of the core's 45.
    solve_cpu_us: float = 0.0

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
    """Allocates a body-frame tau = [X, Y, N] to the vessel's thrusters.

    What differs between modes is chosen once here: the search (``search``: enumeration, bounded,
    branch and bound, or the pseudo-inverse) and the step's sets (``step_sets``: the paper's
    regions, what the thrusters reach this step, or none). ``allocate`` runs one sequence for all.
    Combinations are 0-based indices k inside; the paper's numbering is ``Combination.number``.
    """

    # a cache: each robust solve loads its rows and bounds from its primary first (``_solve``)
    SNAPSHOT_SKIP = ("_robust",)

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
        h = len(vessel.thrusters)
        _check(vessel, solver, search, switching_penalty, dynamics, dt)
        self.vessel = vessel
        self.search = search
        self.solver = solver
        self.switching_penalty = float(switching_penalty)
        self.b_matrix = vessel.configuration_matrix
        self.b_pinv = np.linalg.pinv(self.b_matrix)
        self.weights = weights.sized(h) if weights is not None else paper_weights(h)
        self.combinations = combinations(vessel)
        enabled = dynamics is not None and any(d.enabled for d in dynamics)
        self.actual = ActualForces(vessel, dynamics, dt) if enabled else Unpredicted()
        self.rate_limits = bool(rate_limits and enabled and solver != "pinv")
        if self.rate_limits and search == "branch_and_bound":
            raise ValueError("rate limits: the search must be bounded or enumerate (branch_and_bound relaxes pieces)")
        reach = ReachableSets(vessel.thrusters, list(dynamics), dt) if self.rate_limits else None
        rate_rows = [_rate_rows(reach, vessel, c) for c in self.combinations]
        self.forms = [
            QpForm(self.b_matrix, c, self.weights, extra_rows=r)
            for c, r in zip(self.combinations, rate_rows, strict=True)
        ]
        self._settings = osqp_settings or OsqpSettings()
        self._robust: dict[object, RobustQp] = {}  # a primary solver -> its robust path, made on its first failure
        self._resolved: list[str] = []  # this step's QPs that the robust path solved after the primary failed
        self._index_of = {c.pieces: k for k, c in enumerate(self.combinations)}
        self._nearest = NearestPieces([t.regions for t in vessel.thrusters])
        self._search, self._sets = self._modes(reach, rate_rows)
        self._sets.bind(self._solve, self._search.solver_of)
        self._previous: tuple[np.ndarray, tuple[int, ...]] | None = None
        self._previous_k = 0
        working = set(in_use(vessel))
        self._whole = [t.name in working for t in vessel.thrusters]  # the thrusters a measurement may set
        self._zero = (np.zeros((h, 2)), tuple(0 for _ in range(h)))

    def _modes(self, reach: ReachableSets | None, rate_rows: list):
        """(search, sets) of this allocator's modes; ``rate_rows``: each combination's (or None)."""
        if self.solver == "pinv":
            return PseudoInverse(self.b_pinv), NoSets(self.vessel, self.forms, self.actual, self._nearest)
        # Every combination's QP solver at once, and each one's relaxed form (the limit-caused
        # shortfall) made here, not at its first use: an OSQP setup (about 4 ms) inside a step made
        # the run's first steps late.
        solvers = {
            c.pieces: make_qp_solver(self.solver, f, self._settings)
            for c, f in zip(self.combinations, self.forms, strict=True)
        }
        relaxed = [
            make_qp_solver(
                self.solver, QpForm(self.b_matrix, c, self.weights, limits=False, extra_rows=r), self._settings
            )
            for c, r in zip(self.combinations, rate_rows, strict=True)
        ]
        bounded = self.search == "bounded"
        pieces = [c.pieces for c in self.combinations]
        if self.search == "branch_and_bound":
            search = self._branch_and_bound(solvers, pieces)
        else:
            search = (BoundedEnumeration if bounded else Enumeration)(solvers, pieces, self.switching_penalty)
        if reach is None:
            return search, IdealSets(self.vessel, self.forms, relaxed, self.actual, bounded)
        return search, ReachSets(self.vessel, self.forms, relaxed, self.actual, reach, bounded)

    def _branch_and_bound(self, solvers: dict, pieces: list[tuple[int, ...]]) -> BranchAndBound:
        """The search over the union regions: each thruster's hull (scipy's Qhull, imported then)
        and every piece's half-planes stacked (eqs. (32), (37)), one product per landing test."""
        thrusters = self.vessel.thrusters
        hulls = tuple(convex_hull(t.regions) for t in thrusters)
        piece_rows = [_stacked_rows(t.regions) for t in thrusters]

        def locate(i: int, u: np.ndarray) -> tuple[int | None, list[float]]:
            """The piece of thruster i holding u (N) within LANDED_TOL_N, or None; the distance to each."""
            a, b, starts = piece_rows[i]
            distances = np.maximum.reduceat(a @ u - b, starts).tolist()  # largest residual per piece (N)
            inside = [k for k, d in enumerate(distances) if d <= LANDED_TOL_N]
            return (inside[0] if inside else None), distances

        def relaxed_solver(node: tuple[int, ...]):
            regions = tuple(
                hulls[i] if p == HULL else t.regions[p] for i, (t, p) in enumerate(zip(thrusters, node, strict=True))
            )
            form = QpForm(self.b_matrix, Combination(0, node, regions), self.weights)
            return make_qp_solver(self.solver, form, self._settings)

        counts = [len(t.regions) for t in thrusters]
        return BranchAndBound(solvers, pieces, self.switching_penalty, counts, locate, relaxed_solver)

    def _solve(self, primary, tau: np.ndarray) -> QpSolution:
        """``primary``'s solution at tau, or when it fails, the robust path's (status: both words)."""
        sol = primary.solve(tau)
        if sol.ok:
            return sol
        robust = self._robust.get(primary)
        if robust is None:
            robust = self._robust[primary] = RobustQp(primary.form)
        robust.load(primary)  # the rows and bounds the step gave the primary
        again = robust.solve(tau)
        again.iterations += sol.iterations
        if again.ok:
            self._resolved.append(f"{primary.form.combination.pieces}: {sol.status}")
        else:
            again.status = f"{sol.status}, then {robust.name}: {again.status}"
        return again

    def observe(self, measured: np.ndarray) -> int:
        """The thrusters' actual forces (h, 2) N measured at the start of the step to plan
        (``actual_forces``); returns how many differed from the prediction (0 without dynamics)."""
        return self.actual.observe(measured, self._whole)

    def reset(self) -> None:
        self._previous = None
        self._previous_k = 0
        self.actual.reset()

    def _result(
        self, u, pieces, tau, status, text, started, iterations, violation, shortfall, delivered, applied
    ) -> AllocationResult:
        """The result: tau_achieved = B ``applied`` (the pairs, or rate-aware the delivered forces)."""
        flat = applied.reshape(-1)
        achieved = self.b_matrix @ flat
        slack = achieved - tau
        k = self._index_of[pieces]  # every thruster's piece: one of the combinations
        cost = self.forms[k].cost(flat, slack)
        # Positional, in the fields' order: a third of the keyword form's cost, once per step.
        return AllocationResult(
            u,
            pieces,
            self.combinations[k].number,  # combination
            tau.copy(),  # tau_desired
            achieved,  # tau_achieved
            slack,
            shortfall,  # limit_shortfall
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
        """Allocate tau = [X, Y, N] (N, N, Nm); tau must be finite (the node checks).

        The same sequence in every mode: the step's sets, the search, the setpoints settled in their
        pieces, the status, the limit-caused shortfall; the fallback when no QP answered."""
        started = time.perf_counter()
        tau = np.asarray(tau, dtype=float)
        self._resolved = []
        sets, search = self._sets, self._search
        sets.begin(tau)
        found = search.run(tau, sets.solve, self._previous_k, sets)
        if found.best is None:
            result = self._fallback(tau, found, started)
        else:
            k, u, pieces, violation, binding = sets.settle(found.best, search.solver_of)
            status, text = sets.words(found, self._resolved)
            delivered, applied = sets.deliver(u, pieces)
            result = self._result(
                u, pieces, tau, status, text, started, found.iterations, violation, None, delivered, applied
            )
            shortfall = sets.shortfall(k, tau, result.tau_achieved, self._solve) if binding else np.zeros(3)
            result.limit_shortfall = shortfall
        result.solve_time_us = (time.perf_counter() - started) * 1e6
        return self._record(result, found)

    def _fallback(self, tau: np.ndarray, found: SearchResult, started: float) -> AllocationResult:
        """When no QP answered: the previous setpoints if they still lie in their pieces, else the
        least-squares solution projected into the regions (the whole slack counted as limit-caused:
        nothing better is known)."""
        failures = found.failures
        reason = "all combinations failed (" + ", ".join(failures) + ")" if failures else "no combination within reach"
        previous = self._previous
        if previous is not None and self.max_violation(*previous) <= PROJECT_TOL_N:
            u, pieces = previous[0].copy(), previous[1]
            status, text = STATUS_FALLBACK_PREVIOUS, reason + "; previous setpoints reused"
        else:
            pieces, u, _ = self._nearest((self.b_pinv @ tau).reshape(len(self.vessel.thrusters), 2))
            status, text = STATUS_FALLBACK_PROJECTED, reason + "; least-squares solution projected into the regions"
        delivered, applied = self._sets.deliver(u, pieces)
        violation = self.max_violation(u, pieces)
        result = self._result(
            u, pieces, tau, status, text, started, found.iterations, violation, None, delivered, applied
        )
        result.limit_shortfall = result.slack.copy()
        return result

    def _record(self, result: AllocationResult, found: SearchResult) -> AllocationResult:
        """The step's search counts on its result, which becomes the previous step's."""
        result.qp_solves = found.qp_solves
        result.robust_solves = len(self._resolved)
        self._previous = (result.u.copy(), result.pieces)
        self._previous_k = self._index_of[result.pieces]
        return result

    def hold(self, tau_desired: np.ndarray) -> AllocationResult:
        """The previous setpoints again (zero thrust if none), for a rejected input; the rejected tau
        was never allocated: no limit-caused shortfall."""
        started = time.perf_counter()
        u, pieces = self._previous if self._previous is not None else self._zero
        delivered, applied = self._sets.deliver(u, pieces)
        text = "input rejected; previous setpoints repeated"
        tau = np.asarray(tau_desired, dtype=float)
        violation = self.max_violation(u, pieces)
        return self._result(
            u.copy(), pieces, tau, STATUS_REJECTED_INPUT, text, started, 0, violation, np.zeros(3), delivered, applied
        )

    def take_state(self, other: ThrustAllocator) -> None:
        """Carry over from the allocator this one replaces (a reconfiguration, new parameters): the
        previous setpoints where their pieces still hold them, the actual forces and the modes."""
        if other._previous is not None and [len(t.regions) for t in other.vessel.thrusters] == [
            len(t.regions) for t in self.vessel.thrusters
        ]:
            u, pieces = other._previous
            if self.max_violation(u, pieces) <= PROJECT_TOL_N:
                self._previous = (u.copy(), pieces)
                self._previous_k = self._index_of[pieces]
        self.actual.take_over(other.actual, [not whole for whole in self._whole])


def _check(vessel: Vessel, solver: str, search: str, switching_penalty: float, dynamics, dt: float) -> None:
    """ValueError with a reason for modes and values the allocator does not take."""
    if solver not in SOLVERS:
        raise ValueError(f"unknown solver {solver!r} ({', '.join(SOLVERS)})")
    if search not in SEARCHES:
        raise ValueError(f"unknown search {search!r} ({', '.join(SEARCHES)})")
    if not (np.isfinite(switching_penalty) and switching_penalty >= 0.0):
        raise ValueError("switching penalty must be finite and >= 0")
    if not (np.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt must be a positive finite number of seconds, got {dt}")
    if dynamics is not None and len(dynamics) != len(vessel.thrusters):
        raise ValueError(f"dynamics: one per thruster ({len(vessel.thrusters)}), got {len(dynamics)}")


def _rate_rows(reach: ReachableSets | None, vessel: Vessel, combination: Combination) -> list[np.ndarray] | None:
    """The rate rows of each thruster's piece in ``combination`` (``reachable``), or None."""
    return None if reach is None else combination_rate_rows(reach, vessel.thrusters, combination.pieces)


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
