#!/usr/bin/env python3
"""Real-time factor of the lockstep graph (three node processes + the recorder) per configuration.

    scripts/bench_loop.py [--duration S] [--json FILE]

Runs the paper scenario for S sim seconds through scripts/run_scenario.py's
API, once per configuration (allocation solver x executor), and prints the
real-time factor (sim seconds per wall second, measured by the recorder from
the /clock it received) with the time per step, side by side in one run.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "config" / "scenarios" / "paper_ellipse.yaml"
CONFIGS = [
    ("osqp", "lean"),
    ("daqp", "lean"),
    ("osqp", "single_threaded"),
]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=30.0)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    from marine_bringup.orchestrator import RunOptions, run_scenario

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for solver, executor in CONFIGS:
            overrides = {n: {"executor": executor} for n in ("marine_sim", "ship_controller", "thrust_allocator")}
            overrides["thrust_allocator"]["solver"] = solver
            result = run_scenario(
                RunOptions(
                    SCENARIO,
                    out_dir=Path(tmp) / f"{solver}-{executor}",
                    duration=args.duration,
                    overrides=overrides,
                    plots=False,
                    quiet=True,
                )
            )
            if result.exit_code != 0:
                print(f"{solver}/{executor}: run failed ({result.reason})", file=sys.stderr)
                return 1
            m = result.metrics
            rows.append(
                {
                    "solver": solver,
                    "executor": executor,
                    "real_time_factor": m["real_time_factor"],
                    "ms_per_step": 10.0 / m["real_time_factor"],
                    "allocation_median_us": m["allocation_solve_time_us"]["median"],
                }
            )
    print(f"lockstep, paper scenario, {args.duration:.0f} s of sim time, dt = 0.01 s, recorder on")
    print(f"{'solver':8} {'executor':16} {'RTF':>6} {'ms/step':>8} {'alloc median us':>16}")
    for r in rows:
        print(
            f"{r['solver']:8} {r['executor']:16} {r['real_time_factor']:6.2f} {r['ms_per_step']:8.2f} "
            f"{r['allocation_median_us']:16.0f}"
        )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
