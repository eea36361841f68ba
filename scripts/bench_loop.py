#!/usr/bin/env python3
"""Real-time factor of the lockstep graph per runtime, solver and executor, and the compute-only ceiling.

    scripts/bench_loop.py [--duration S] [--repeat N] [--json FILE]

Runs the paper scenario for S sim seconds through the orchestrator's API,
with the recorder on, once per configuration (runtime composed | processes
x solver osqp | daqp with the EventsExecutor, and the same with rclpy's
SingleThreadedExecutor for comparison), then the same scenario with the
pure cores and no ROS at all (``marine_bringup.closed_loop``: the
compute-only ceiling), all in this one invocation. With ``--repeat N`` the
configurations are run N times, interleaved, and the median is kept, so
that the machine's drift hits every configuration alike. Prints the table;
``--json FILE`` writes::

    {"runs": [{"runtime", "solver", "executor", "real_time_factor", "ms_per_step"}, ...],
     "compute_only_real_time_factor": ..., "compute_only": {solver: RTF}, ...}
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "config" / "scenarios" / "paper_ellipse.yaml"
CONFIGS = [
    ("composed", "daqp", "events"),
    ("composed", "osqp", "events"),
    ("processes", "daqp", "events"),
    ("processes", "osqp", "events"),
    ("composed", "daqp", "single_threaded"),
    ("processes", "daqp", "single_threaded"),
]


def graph_rtf(tmp: Path, runtime: str, solver: str, executor: str, duration: float, index: int) -> float:
    from marine_bringup.orchestrator import RunOptions, run_scenario

    result = run_scenario(
        RunOptions(
            SCENARIO,
            out_dir=tmp / f"{runtime}-{solver}-{executor}-{index}",
            duration=duration,
            runtime=runtime,
            executor=executor,
            overrides={"thrust_allocator": {"solver": solver}},
            plots=False,
            quiet=True,
        )
    )
    if result.exit_code != 0:
        raise RuntimeError(f"{runtime}/{solver}/{executor}: run failed ({result.reason})")
    return result.metrics["real_time_factor"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="sim seconds per run")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    from marine_bringup.closed_loop import run_closed_loop
    from marine_bringup.scenario import load_scenario

    samples: dict[tuple, list[float]] = {c: [] for c in CONFIGS}
    ceiling: dict[str, list[float]] = {"daqp": [], "osqp": []}
    scenario = load_scenario(SCENARIO)
    with tempfile.TemporaryDirectory() as tmp:
        for index in range(args.repeat):
            for config in CONFIGS:
                try:
                    samples[config].append(graph_rtf(Path(tmp), *config, args.duration, index))
                except RuntimeError as exc:
                    print(exc, file=sys.stderr)
                    return 1
            for solver in ceiling:
                ceiling[solver].append(run_closed_loop(scenario, args.duration, solver).real_time_factor)
    runs = []
    for (runtime, solver, executor), values in samples.items():
        rtf = statistics.median(values)
        runs.append(
            {
                "runtime": runtime,
                "solver": solver,
                "executor": executor,
                "real_time_factor": rtf,
                "ms_per_step": 10.0 / rtf,
            }
        )
    compute = {solver: statistics.median(v) for solver, v in ceiling.items()}
    print(
        f"lockstep, paper scenario, {args.duration:.0f} s of sim time, dt = 0.01 s, recorder on, "
        f"median of {args.repeat}"
    )
    print(f"{'runtime':10} {'solver':6} {'executor':16} {'RTF':>6} {'ms/step':>8} {'of ceiling':>10}")
    for r in runs:
        share = r["real_time_factor"] / compute[r["solver"]]
        print(
            f"{r['runtime']:10} {r['solver']:6} {r['executor']:16} {r['real_time_factor']:6.2f} "
            f"{r['ms_per_step']:8.3f} {share:10.0%}"
        )
    for solver, rtf in compute.items():
        print(f"{'cores only':10} {solver:6} {'(no ROS)':16} {rtf:6.2f} {10.0 / rtf:8.3f}")
    if args.json:
        payload = {
            "runs": runs,
            "compute_only_real_time_factor": compute["daqp"],
            "compute_only": compute,
            "duration_s": args.duration,
            "repeat": args.repeat,
        }
        args.json.write_text(json.dumps(payload, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
