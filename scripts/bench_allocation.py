#!/usr/bin/env python3
"""Thrust-allocation speed and accuracy: OSQP, DAQP, SciPy SLSQP (the paper's SQP method), pinv.

The same tau sequences go through every method: ``smooth`` (a slowly varying
command, as in closed loop, where warm starts help) and ``random`` (seeded,
uniform in [-8, 8] N x [-8, 8] N x [-3, 3] Nm: every step a new problem).
Per method and sequence: per-step time over all four region combinations
(median, p99), the largest cost gap to an exact reference (Clarabel, interior
point, tight tolerances) and the largest region violation of the setpoints;
and the speed ratio to SLSQP measured in the same run.

    scripts/bench_allocation.py [--steps N] [--slsqp-steps N] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
for pkg in ("marine_common", "thrust_allocator"):
    sys.path.insert(0, str(ROOT / "src" / pkg))

from marine_common.vessel import default_vessel_path, load_vessel  # noqa: E402
from thrust_allocator.allocator import ThrustAllocator  # noqa: E402
from thrust_allocator.qp_problem import QpForm, combinations, paper_weights  # noqa: E402
from thrust_allocator.reference_qp import solve_reference  # noqa: E402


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


def violation(vessel, u, pieces) -> float:
    return max(t.regions[p].violation(u[i]) for i, (t, p) in enumerate(zip(vessel.thrusters, pieces, strict=True)))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--slsqp-steps", type=int, default=150, help="SLSQP is slow: fewer steps (same sequence)")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    vessel = load_vessel(default_vessel_path())
    weights = paper_weights(3)
    a = np.ones(6)
    calibration = min(timeit.repeat(lambda: a @ a, number=20000, repeat=5)) / 20000 * 1e9
    print(f"machine: a numpy dot of two 6-vectors takes {calibration:.0f} ns here (for comparing runs)")
    report: dict = {"steps": args.steps, "slsqp_steps": args.slsqp_steps, "numpy_dot6_ns": calibration, "sequences": {}}
    for name, taus in sequences(args.steps).items():
        refs = [solve_reference(vessel, tau, weights.p_diag, weights.q_diag, weights.beta)[0] for tau in taus]
        rows = {}
        for method in ("osqp", "daqp", "pinv", "slsqp"):
            n = args.slsqp_steps if method == "slsqp" else args.steps
            alloc = SlsqpAllocator(vessel) if method == "slsqp" else ThrustAllocator(vessel, weights, method)
            times, gaps, worst = [], [], 0.0
            for tau, ref in zip(taus[:n], refs[:n], strict=True):
                t0 = time.perf_counter()
                out = alloc.allocate(tau)
                times.append(time.perf_counter() - t0)
                if method == "slsqp":
                    u, pieces, cost = out
                else:
                    u, pieces, cost = out.u, out.pieces, out.cost
                worst = max(worst, violation(vessel, u, pieces))
                if method != "pinv":
                    gaps.append(abs(cost - ref) / max(abs(ref), 1e-9))
            times_us = np.array(times) * 1e6
            rows[method] = {
                "steps": n,
                "median_us": float(np.median(times_us)),
                "p99_us": float(np.percentile(times_us, 99)),
                "max_rel_cost_gap": float(max(gaps)) if gaps else None,
                "max_region_violation_n": worst,
            }
        for row in rows.values():
            row["speedup_vs_slsqp"] = rows["slsqp"]["median_us"] / row["median_us"]
        report["sequences"][name] = rows
        print(f"\n{name} tau sequence ({args.steps} steps; SLSQP {args.slsqp_steps}); per step = 4 combinations")
        print(
            f"{'method':8} {'median us':>10} {'p99 us':>10} {'max cost gap':>13} {'max violation N':>16} {'x SLSQP':>8}"
        )
        for method, row in rows.items():
            gap = "n/a (no QP)" if row["max_rel_cost_gap"] is None else f"{row['max_rel_cost_gap']:.1e}"
            print(
                f"{method:8} {row['median_us']:10.1f} {row['p99_us']:10.1f} {gap:>13} "
                f"{row['max_region_violation_n']:16.2e} {row['speedup_vs_slsqp']:8.1f}"
            )
    if args.json:
        args.json.write_text(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
