#!/usr/bin/env python3
"""Thrust-allocation speed and accuracy: OSQP, DAQP, SciPy SLSQP (the paper's SQP method), pinv.

The same tau sequences go through every method: ``smooth`` (a slowly varying
command, as in closed loop, where warm starts help) and ``random`` (seeded,
uniform in [-8, 8] N x [-8, 8] N x [-3, 3] Nm: every step a new problem).
Per method and sequence: per-step time (median, p99), QPs solved per step,
the largest cost gap to an exact reference (Clarabel, interior point, tight
tolerances) and the largest region violation of the setpoints; and the speed
ratio to SLSQP measured in the same run, the methods taking turns over
slices of the sequence (each with its own warm state), so that the
machine's drift hits them alike. Methods: ``osqp`` and ``daqp`` with
the allocator's default search (``bounded``: enumeration pruned by dual
bounds), ``*_enumerate`` with one QP per combination (the paper),
``*_branch_and_bound`` with the convex-hull branch and bound, ``pinv`` and
``slsqp``. The ``vessels`` section repeats the QP methods on the
six-thruster vessel (16 combinations).

The ``rate_limited`` sequence is the smooth one allocated with Cybership
II's thruster dynamics (the vessel file's: lag, force and turn rates):
``*_rate_limited`` plans within what the thrusters can reach each step
(rate-aware, its own QPs: no Clarabel gap of eq. (38)), beside ``daqp``
without rates on the same tau, taking turns; the ratio to ``daqp`` is
printed (goal: 1.3x). Then rate-aware bounded search against rate-aware
enumeration (``daqp_rate_limited_enumerate``) on Cybership II and on the
six-thruster vessel with its dynamics (16 combinations): the largest
relative cost gap of a step (goal: 1e-9) and how much faster bounded is
(goal on six thrusters: 3x).

``--resolve`` measures instead which path a failed QP should be taken
again by: every OSQP failure (iteration limit, inaccurate, polish failed) on
attainable tau with Q = 1e6 I, where ADMM is ill-conditioned, is solved by
each candidate (OSQP from a cold start with ten times the iterations, OSQP
warm from the failed iterate with ten times the iterations, DAQP from a cold
start): how many it solves, its largest cost above the cheapest point any
path found (Clarabel stops short on these weights), and its median time.

    scripts/bench_allocation.py [--steps N] [--slsqp-steps N] [--json FILE]
    scripts/bench_allocation.py --resolve [--steps N]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import timeit
from pathlib import Path

import numpy as np

from marine_common.thrust_regions import attainable_forces
from marine_common.vessel import default_vessel_path, load_vessel, vessel_path
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.qp.problem import QpForm, combinations, paper_weights
from thrust_allocator.qp.solvers import OsqpQp, OsqpSettings, RobustQp
from thrust_allocator.testing.reference_qp import solve_reference

DEFAULT_SEARCH = AllocatorConfig().search


class SlsqpAllocator:
    """eq. (38) per combination with scipy.optimize.minimize(method="SLSQP"), warm-started."""

    def __init__(self, vessel) -> None:
        self.vessel = vessel
        self.forms = [QpForm(vessel.configuration_matrix, c, paper_weights(3)) for c in combinations(vessel)]
        self._x0 = [np.zeros(f.n) for f in self.forms]

    def allocate(self, tau: np.ndarray) -> tuple[np.ndarray, tuple[int, ...], float]:
        from scipy.optimize import minimize

        best = None
        for k, form in enumerate(self.forms):
            lower, upper = form.bounds(tau)
            c, eq = form.constraints, form.equality
            fin_lo, fin_hi = np.isfinite(lower) & ~eq, np.isfinite(upper) & ~eq
            cons = [
                {"type": "eq", "fun": lambda z, c=c[eq], b=lower[eq]: c @ z - b, "jac": lambda z, c=c[eq]: c},
                {
                    "type": "ineq",
                    "fun": lambda z, c=c[fin_hi], b=upper[fin_hi]: b - c @ z,
                    "jac": lambda z, c=c[fin_hi]: -c,
                },
            ]
            if fin_lo.any():
                cons.append(
                    {
                        "type": "ineq",
                        "fun": lambda z, c=c[fin_lo], b=lower[fin_lo]: c @ z - b,
                        "jac": lambda z, c=c[fin_lo]: c,
                    }
                )
            h, g = form.hessian, form.gradient
            res = minimize(
                lambda z, h=h, g=g: 0.5 * z @ h @ z + g @ z,
                self._x0[k],
                jac=lambda z, h=h, g=g: h @ z + g,
                constraints=cons,
                method="SLSQP",
                options={"maxiter": 200, "ftol": 1e-10},
            )
            if not res.success:
                continue
            self._x0[k] = res.x
            cost = 0.5 * res.x @ h @ res.x + g @ res.x
            if best is None or cost < best[0]:
                best = (cost, res.x[: form.n_u].reshape(-1, 2), form.combination.pieces)
        return best[1], best[2], best[0]


def sequences(steps: int) -> dict[str, np.ndarray]:
    t = 50.0 + 0.01 * np.arange(steps)
    smooth = np.column_stack([3 * np.sin(0.1 * t) + 1.0, 2 * np.cos(0.13 * t), 0.5 * np.sin(0.2 * t)])
    rand = np.random.default_rng(20261213).uniform([-8, -8, -3], [8, 8, 3], size=(steps, 3))
    return {"smooth": smooth, "random": rand}


def eq38_cost(vessel, weights, u: np.ndarray, tau: np.ndarray) -> float:
    """U^T P U + S^T Q S + beta max|U| with S = B U - tau (paper eq. (38)) of the pairs u (h, 2)."""
    flat = np.asarray(u, dtype=float).reshape(-1)
    slack = vessel.configuration_matrix @ flat - tau
    return float(flat @ (weights.p_diag * flat) + slack @ (weights.q_diag * slack) + weights.beta * np.abs(flat).max())


def violation(vessel, u, pieces) -> float:
    return max(t.regions[p].violation(u[i]) for i, (t, p) in enumerate(zip(vessel.thrusters, pieces, strict=True)))


METHODS = {  # name: (solver, search); the bare solver names use the allocator's default search
    "osqp": ("osqp", DEFAULT_SEARCH),
    "daqp": ("daqp", DEFAULT_SEARCH),
    "osqp_enumerate": ("osqp", "enumerate"),
    "daqp_enumerate": ("daqp", "enumerate"),
    "osqp_branch_and_bound": ("osqp", "branch_and_bound"),
    "daqp_branch_and_bound": ("daqp", "branch_and_bound"),
    "pinv": ("pinv", DEFAULT_SEARCH),
}
RATE_METHODS = {
    "daqp_rate_limited": ("daqp", DEFAULT_SEARCH),
    "osqp_rate_limited": ("osqp", DEFAULT_SEARCH),
    "daqp_rate_limited_enumerate": ("daqp", "enumerate"),
}


# Each method steps through its sequence in this many slices, the methods taking turns slice by
# slice: a drift of the machine's speed (up to 2x within minutes here) then hits every method alike.
SLICES = 20


class Measurement:
    """One method's steps over a tau sequence, taken a slice at a time, and what they measured."""

    def __init__(self, vessel, weights, method: str, taus: np.ndarray, refs: list[float]) -> None:
        self.vessel, self.weights, self.method, self.taus, self.refs = vessel, weights, method, taus, refs
        if method == "slsqp":
            self.alloc = SlsqpAllocator(vessel)
        elif method in RATE_METHODS:
            solver, search = RATE_METHODS[method]
            dynamics = [t.dynamics for t in vessel.thrusters]
            self.alloc = ThrustAllocator(vessel, weights, solver, search=search, dynamics=dynamics)
        else:
            self.alloc = ThrustAllocator(vessel, weights, *METHODS[method][:1], search=METHODS[method][1])
        self.done = 0
        self.times: list[float] = []
        self.gaps: list[float] = []
        self.reported: list[float] = []
        self.qps: list[int] = []
        self.costs: list[float] = []  # the cost each step reports (rate-aware: compared between searches)
        self.worst = 0.0

    def run_slice(self, k: int) -> None:
        """Steps up to the end of slice k (of SLICES); each method keeps its own warm state."""
        end = round(len(self.taus) * (k + 1) / SLICES)
        for tau, ref in zip(self.taus[self.done : end], self.refs[self.done : end], strict=True):
            t0 = time.perf_counter()
            out = self.alloc.allocate(tau)
            self.times.append(time.perf_counter() - t0)
            if self.method == "slsqp":
                (u, pieces, claimed), solves = out, len(self.alloc.forms)
            else:
                u, pieces, claimed, solves = out.u, out.pieces, out.cost, out.qp_solves
            self.qps.append(solves)
            self.costs.append(claimed)
            self.worst = max(self.worst, violation(self.vessel, u, pieces))
            if self.method != "pinv" and self.method not in RATE_METHODS:
                # The gap is of the setpoints themselves: their eq. (38) cost worked out here, not the
                # cost the method reports (which is checked against it separately).
                cost = eq38_cost(self.vessel, self.weights, u, tau)
                self.gaps.append(abs(cost - ref) / max(abs(ref), 1e-9))
                self.reported.append(abs(claimed - cost) / max(abs(ref), 1e-9))
        self.done = end

    def row(self) -> dict:
        times_us = np.array(self.times) * 1e6
        return {
            "steps": len(self.taus),
            "median_us": float(np.median(times_us)),
            "p99_us": float(np.percentile(times_us, 99)),
            "qps_per_step": float(np.mean(self.qps)),
            "max_rel_cost_gap": float(max(self.gaps)) if self.gaps else None,
            "max_rel_reported_cost_error": float(max(self.reported)) if self.reported else None,
            "max_region_violation_n": self.worst,
        }


def measure_all(vessel, weights, methods: dict[str, int], taus: np.ndarray, refs: list[float]) -> dict:
    """{method: row} for methods {name: steps} (each on the first ``steps`` tau), taking turns."""
    rows, _ = measure_runs(vessel, weights, methods, taus, refs)
    return rows


def measure_runs(vessel, weights, methods: dict[str, int], taus: np.ndarray, refs: list[float]):
    """({method: row}, {method: Measurement}) for methods {name: steps}, taking turns."""
    runs = {m: Measurement(vessel, weights, m, taus[:n], refs[:n]) for m, n in methods.items()}
    for k in range(SLICES):
        for run in runs.values():
            run.run_slice(k)
    return {m: run.row() for m, run in runs.items()}, runs


def rate_aware_searches(vessel, weights, taus: np.ndarray, title: str) -> dict:
    """Rate-aware bounded search against rate-aware enumeration on the same sequence, taking turns:
    the largest relative cost gap of a step (goal <= 1e-9) and the speed ratio."""
    methods = ("daqp_rate_limited", "daqp_rate_limited_enumerate")
    rows, runs = measure_runs(vessel, weights, {m: len(taus) for m in methods}, taus, [0.0] * len(taus))
    bounded, enumerated = (np.array(runs[m].costs) for m in methods)
    gap = float(np.max(np.abs(bounded - enumerated) / np.maximum(np.abs(enumerated), 1e-9)))
    speedup = rows[methods[1]]["median_us"] / rows[methods[0]]["median_us"]
    print_rows(title, rows)
    print(
        f"bounded against enumeration, with rates: max relative cost gap {gap:.1e} (goal <= 1e-9), "
        f"{speedup:.2f}x faster"
    )
    return {"rows": rows, "max_rel_cost_gap": gap, "bounded_speedup": speedup}


def print_rows(title: str, rows: dict) -> None:
    print(f"\n{title}")
    print(
        f"{'method':22} {'median us':>10} {'p99 us':>10} {'QPs':>5} {'max cost gap':>13} "
        f"{'max viol. N':>12} {'x SLSQP':>8}"
    )
    for method, row in rows.items():
        gap = "n/a" if row["max_rel_cost_gap"] is None else f"{row['max_rel_cost_gap']:.1e}"
        speed = row.get("speedup_vs_slsqp")
        print(
            f"{method:22} {row['median_us']:10.1f} {row['p99_us']:10.1f} {row['qps_per_step']:5.2f} {gap:>13} "
            f"{row['max_region_violation_n']:12.2e} " + (f"{speed:8.1f}" if speed is not None else f"{'':8}")
        )


def attainable_taus(vessel, count: int, tau_seed: int = 7) -> np.ndarray:
    """tau = B U for U drawn inside the regions (a random piece per thruster)."""
    rng = np.random.default_rng(tau_seed)
    unions = [t.regions for t in vessel.thrusters]
    return np.array([vessel.configuration_matrix @ attainable_forces(unions, rng).reshape(-1) for _ in range(count)])


def measure_resolve(vessel, count: int) -> dict:
    """Each OSQP failure on attainable tau (Q = 1e6 I), taken again by each candidate path."""
    from thrust_allocator.qp.problem import AllocationWeights

    weights = AllocationWeights(np.ones(6), np.full(3, 1e6), 1.0)
    forms = [QpForm(vessel.configuration_matrix, c, weights) for c in combinations(vessel)]
    primary = [OsqpQp(f) for f in forms]
    longer = OsqpSettings(max_iter=10 * OsqpSettings().max_iter)
    candidates = {
        "osqp cold, 10x iterations": lambda k: OsqpQp(forms[k], longer),
        "osqp warm, 10x iterations": None,  # the failed solver itself, its limit raised
        "daqp cold (RobustQp)": lambda k: RobustQp(forms[k]),
    }
    rows = {name: {"solved": 0, "gaps": [], "times": []} for name in candidates}
    failures = 0
    # Clarabel stops short (NumericalError) on Q = 1e6 I: each failure's reference is the cheapest
    # point any path found, and a path's gap is its cost above that one.
    for tau in attainable_taus(vessel, count):
        for k, solver in enumerate(primary):
            if solver.solve(tau).ok:
                continue
            failures += 1
            costs = {}
            for name, make in candidates.items():
                if make is None:
                    solver._solver.update_settings(max_iter=longer.max_iter)
                    candidate = solver
                else:
                    candidate = make(k)
                t0 = time.perf_counter()
                sol = candidate.solve(tau)
                rows[name]["times"].append(time.perf_counter() - t0)
                if make is None:
                    solver._solver.update_settings(max_iter=OsqpSettings().max_iter)
                if sol.ok:
                    rows[name]["solved"] += 1
                    u = sol.z[: forms[k].n_u]
                    costs[name] = forms[k].cost(u, vessel.configuration_matrix @ u - tau)
            best = min(costs.values(), default=np.nan)
            for name, cost in costs.items():
                rows[name]["gaps"].append((cost - best) / max(abs(best), 1e-9))
    print(f"\nre-solving OSQP's failures: {failures} failed QPs of {4 * count} (Q = 1e6 I, attainable tau)")
    print(f"{'path':28} {'solved':>8} {'max gap to best':>15} {'median us':>10}")
    out = {"failures": failures, "qps": 4 * count, "paths": {}}
    for name, row in rows.items():
        gap = max(row["gaps"]) if row["gaps"] else float("nan")
        median = float(np.median(row["times"]) * 1e6) if row["times"] else float("nan")
        out["paths"][name] = {"solved": row["solved"], "max_rel_cost_gap": gap, "median_us": median}
        print(f"{name:28} {row['solved']:>8} {gap:15.1e} {median:10.1f}")
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--slsqp-steps", type=int, default=150, help="SLSQP is slow: fewer steps (same sequence)")
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--resolve", action="store_true", help="measure the re-solve paths of failed QPs only")
    args = parser.parse_args()
    vessel = load_vessel(default_vessel_path())
    if args.resolve:
        report = measure_resolve(vessel, min(args.steps, 300))
        if args.json:
            args.json.write_text(json.dumps(report, indent=2))
        return 0
    weights = paper_weights(3)
    a = np.ones(6)
    calibration = min(timeit.repeat(lambda: a @ a, number=20000, repeat=5)) / 20000 * 1e9
    print(f"machine: a numpy dot of two 6-vectors takes {calibration:.0f} ns here (for comparing runs)")
    report: dict = {"steps": args.steps, "slsqp_steps": args.slsqp_steps, "numpy_dot6_ns": calibration, "sequences": {}}
    for name, taus in sequences(args.steps).items():
        refs = [solve_reference(vessel, tau, weights.p_diag, weights.q_diag, weights.beta)[0] for tau in taus]
        steps = {m: args.steps for m in METHODS} | {"slsqp": args.slsqp_steps}
        rows = measure_all(vessel, weights, steps, taus, refs)
        for row in rows.values():
            row["speedup_vs_slsqp"] = rows["slsqp"]["median_us"] / row["median_us"]
        report["sequences"][name] = rows
        print_rows(f"{name} tau sequence ({args.steps} steps; SLSQP {args.slsqp_steps}), Cybership II", rows)
    taus = sequences(args.steps)["smooth"]
    refs = [solve_reference(vessel, tau, weights.p_diag, weights.q_diag, weights.beta)[0] for tau in taus]
    rate_methods = ("daqp", "daqp_rate_limited", "osqp_rate_limited")
    rows = measure_all(vessel, weights, {m: args.steps for m in rate_methods}, taus, refs)
    for row in rows.values():
        row["ratio_to_daqp"] = row["median_us"] / rows["daqp"]["median_us"]
    report["sequences"]["rate_limited"] = rows
    print_rows(f"rate_limited: the smooth sequence with thruster dynamics ({args.steps} steps), Cybership II", rows)
    print("ratio to daqp without rates: " + ", ".join(f"{m} {r['ratio_to_daqp']:.2f}x" for m, r in rows.items()))
    report["rate_aware_searches"] = {
        "cybership2": rate_aware_searches(
            vessel, weights, taus, f"rate-aware searches, the smooth sequence ({args.steps} steps), Cybership II"
        )
    }
    six = load_vessel(vessel_path("six_thrusters"))
    six_weights = paper_weights(len(six.thrusters))
    report["rate_aware_searches"]["six_thrusters"] = rate_aware_searches(
        six,
        six_weights,
        taus[: args.steps // 2],
        f"rate-aware searches, the smooth sequence ({args.steps // 2} steps), six-thruster vessel (16 combinations)",
    )
    report["vessels"] = {"six_thrusters": {"combinations": len(combinations(six)), "sequences": {}}}
    for name, taus in sequences(args.steps).items():
        taus = taus[: args.steps // 2]
        refs = [solve_reference(six, tau, six_weights.p_diag, six_weights.q_diag, six_weights.beta)[0] for tau in taus]
        rows = measure_all(six, six_weights, {m: len(taus) for m in METHODS if m != "pinv"}, taus, refs)
        report["vessels"]["six_thrusters"]["sequences"][name] = rows
        print_rows(f"{name} tau sequence ({len(taus)} steps), six-thruster vessel (16 combinations)", rows)
    if args.json:
        args.json.write_text(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
