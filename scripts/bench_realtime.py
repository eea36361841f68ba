#!/usr/bin/env python3
"""Real time as a vessel runs it: is the ship kept, is every plan delivered, is any step late?

    scripts/bench_realtime.py kept [--repeat N] [--duration S] [--json FILE]
    scripts/bench_realtime.py late [--repeat N] [--duration S] [--json FILE]

``kept``: ``paper_ellipse_actuators.yaml`` (thruster lag and rates,
rate-aware allocation), composed, in real time, DAQP and OSQP alternated,
N runs of S s each, and one lockstep run per solver as the reference. Per
run, read back from its bag (metrics.json): the RMS position error over
30 s to the end against the lockstep run's (goal: within 1.5x), the steps
whose command arrived in time and how many of them the thrusters delivered
to 1e-6 N (Nm) (goal: all), the steps answered late, and the plant's late
steps.

``late``: ``paper_ellipse.yaml`` and ``paper_ellipse_actuators.yaml``
(their own solver, OSQP, unless ``--solver``), alternated, N runs of S s
each in real time. Per run: plant steps taken more than one period late
(goal: none) and more than two; over all runs, the allocator's per-step
wall time (p50, p99, p99.9, max; goal p99.9 <= 2 ms) and its thread CPU
time (goal: max <= 5 ms), for the first 2 s and the rest.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "config" / "scenarios"
ACTUATORS = SCENARIOS / "paper_ellipse_actuators.yaml"
PAPER = SCENARIOS / "paper_ellipse.yaml"
SOLVERS = ("daqp", "osqp")
FROM_S = 30.0  # s: the tracking window starts here (the transient is over)


def run(out: Path, scenario: Path, mode: str, solver: str | None, duration: float) -> tuple[dict, Path]:
    """(metrics, bag folder) of one composed run (``solver`` None: the scenario's)."""
    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    result = run_scenario(
        RunOptions(
            scenario,
            out_dir=out,
            mode=mode,
            duration=duration,
            runtime="composed",
            overrides={"thrust_allocator": {"solver": solver}} if solver else {},
            plots=False,
            quiet=True,
        )
    )
    if result.exit_code != 0:
        raise RuntimeError(f"{scenario.name} {mode} {solver}: exit {result.exit_code} ({result.reason})")
    return result.metrics, out / "bag"


def rms_from(bag: Path, from_s: float) -> float:
    """RMS position error (m) from ``from_s`` to the end, from the bag's /controller_state."""
    from marine_bringup.analysis.bag import read_bag, run_arrays
    from marine_bringup.analysis.metrics import tracking_errors

    t, position, _ = tracking_errors(run_arrays(read_bag(bag, ("/clock", "/odom", "/controller_state"))))
    return float(np.sqrt(np.mean(position[t >= from_s] ** 2)))


def kept(args) -> dict:
    rows, reference = [], {}
    with tempfile.TemporaryDirectory(prefix="bench_realtime_") as tmp:
        for solver in SOLVERS:
            _, bag = run(Path(tmp) / f"lockstep-{solver}", ACTUATORS, "lockstep", solver, args.duration)
            reference[solver] = rms_from(bag, FROM_S)
            print(f"lockstep {solver}: RMS {reference[solver] * 1e3:.3f} mm over {FROM_S:.0f}-{args.duration:.0f} s")
        for i in range(args.repeat):
            solver = SOLVERS[i % len(SOLVERS)]
            metrics, bag = run(Path(tmp) / f"realtime-{solver}-{i}", ACTUATORS, "realtime", solver, args.duration)
            gap = metrics["applied_minus_planned"]
            sim = metrics["node_events"].get("marine_sim", {})
            row = {
                "solver": solver,
                "rms_m": rms_from(bag, FROM_S),
                "answered_in_time": gap["answered_in_time"],
                "in_time_delivered": gap["in_time_delivered"],
                "in_time_max": gap["in_time_max"],
                "answered_late": gap["answered_late"],
                "steps_late_one_period": sim.get("steps_late_one_period", 0),
                "plan_not_delivered": metrics["plan_not_delivered"]["stretches"],
            }
            row["ratio"] = row["rms_m"] / reference[solver]
            rows.append(row)
            print(
                f"realtime {solver} #{i}: RMS {row['rms_m'] * 1e3:7.3f} mm ({row['ratio']:.2f}x lockstep), "
                f"delivered {row['in_time_delivered']}/{row['answered_in_time']} in time (max gap "
                f"{row['in_time_max']:.1e}), {row['answered_late']} answered late, "
                f"{row['steps_late_one_period']} steps > 1 period late",
                flush=True,
            )
    ok = all(r["ratio"] <= 1.5 and r["in_time_delivered"] == r["answered_in_time"] for r in rows)
    print(f"goal (every run within 1.5x of lockstep, every in-time step delivered): {'met' if ok else 'MISSED'}")
    return {"reference_rms_m": reference, "runs": rows, "met": ok}


def late(args) -> dict:
    rows, wall, cpu = [], {"first_2_s": [], "rest": []}, {"first_2_s": [], "rest": []}
    from marine_bringup.analysis.bag import read_bag, run_arrays

    with tempfile.TemporaryDirectory(prefix="bench_realtime_") as tmp:
        for i in range(args.repeat):
            for scenario in (PAPER, ACTUATORS):
                metrics, bag = run(Path(tmp) / f"{scenario.stem}-{i}", scenario, "realtime", args.solver, args.duration)
                sim = metrics["node_events"].get("marine_sim", {})
                arrays = run_arrays(read_bag(bag, ("/clock", "/allocation_status")))
                start = arrays["alloc_t"] < 2.0
                for part, mask in (("first_2_s", start), ("rest", ~start)):
                    wall[part].append(arrays["solve_time_us"][mask])
                    cpu[part].append(arrays["solve_cpu_time_us"][mask])
                row = {
                    "scenario": scenario.stem,
                    "steps_late_one_period": sim.get("steps_late_one_period", 0),
                    "steps_late": sim.get("steps_late", 0),
                    "solve_max_us": float(arrays["solve_time_us"].max()),
                    "cpu_max_us": float(arrays["solve_cpu_time_us"].max()),
                }
                rows.append(row)
                print(
                    f"{scenario.stem:24} #{i}: {row['steps_late_one_period']} steps > 1 period late, "
                    f"{row['steps_late']} > 2; solve max {row['solve_max_us']:.0f} us wall, "
                    f"{row['cpu_max_us']:.0f} us CPU",
                    flush=True,
                )
    figures = {}
    print(f"{'allocator per step':18} {'steps':>6} {'p50':>7} {'p99':>7} {'p99.9':>7} {'max':>7}  (us)")
    for part in ("first_2_s", "rest"):
        for name, series in (("wall", wall), ("cpu", cpu)):
            x = np.concatenate(series[part])
            p = np.percentile(x, [50, 99, 99.9])
            figures[f"{part}_{name}"] = {"p50": p[0], "p99": p[1], "p99.9": p[2], "max": float(x.max())}
            print(f"{part + ' ' + name:18} {x.size:6d} {p[0]:7.0f} {p[1]:7.0f} {p[2]:7.0f} {x.max():7.0f}")
    all_wall = np.concatenate(wall["first_2_s"] + wall["rest"])
    all_cpu = np.concatenate(cpu["first_2_s"] + cpu["rest"])
    late_runs = sum(1 for r in rows if r["steps_late_one_period"])
    ok = late_runs == 0 and np.percentile(all_wall, 99.9) <= 2000.0 and all_cpu.max() <= 5000.0
    print(
        f"runs with a step > 1 period late: {late_runs} of {len(rows)} (goal 0); solve p99.9 "
        f"{np.percentile(all_wall, 99.9):.0f} us (goal <= 2000); CPU max {all_cpu.max():.0f} us (goal <= 5000): "
        f"{'met' if ok else 'MISSED'}"
    )
    return {"runs": rows, "figures": figures, "met": bool(ok)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("what", choices=("kept", "late"))
    parser.add_argument("--repeat", type=int, default=10, help="real-time runs (kept: alternating solvers)")
    parser.add_argument("--duration", type=float, default=60.0, help="sim s per run")
    parser.add_argument("--solver", default=None, help="late: the allocator's solver (default: the scenario's)")
    parser.add_argument("--json", type=Path, help="write the figures to this file")
    args = parser.parse_args()
    try:
        out = kept(args) if args.what == "kept" else late(args)
    except RuntimeError as exc:
        print(exc, file=sys.stderr)
        return 1
    if args.json:
        args.json.write_text(json.dumps(out, indent=2, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
