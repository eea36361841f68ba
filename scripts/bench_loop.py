#!/usr/bin/env python3
"""Real-time factor of the lockstep graph per runtime, solver and executor, and the compute-only ceiling.

    scripts/bench_loop.py [--duration S] [--repeat N] [--json FILE] [--glue]
    scripts/bench_loop.py --foxglove [--duration S] [--repeat N] [--json FILE]

Runs the paper scenario for S sim seconds through the orchestrator's API,
with the recorder on, once per configuration (runtime composed | processes
x solver osqp | daqp with the EventsExecutor, and the same with rclpy's
SingleThreadedExecutor for comparison), then the same scenario with the
pure cores and no ROS at all (``marine_bringup.run.closed_loop``: the
compute-only ceiling), and the framework's floor (``scripts/loop_floor.py``:
minimal rclpy nodes passing the graph's topics each step, with the recorder,
composed on the EventsExecutor), all in this one invocation. With ``--repeat N`` the
configurations are run N times, interleaved, and the median is kept, so
that the machine's drift hits every configuration alike. Prints the table;
``--json FILE`` writes::

    {"runs": [{"runtime", "solver", "executor", "real_time_factor", "ms_per_step"}, ...],
     "compute_only_real_time_factor": ..., "compute_only": {solver: RTF},
     "floor_ms_per_step": ..., "cores_ms_per_step": ..., "composed_over_floor_plus_cores": ..., ...}

The last is composed DAQP (EventsExecutor) ms/step over floor + cores (DAQP)
ms/step: everything above 1 is the project's own glue (goal: 1.25 at most).

``--foxglove`` measures the live view instead, interleaved in one invocation:
composed DAQP lockstep without it, and with ``--foxglove`` and one client of
its own subscribed to every channel and reading (goal: RTF at least 0.9x of
the run without); then real time at 1x without it, and with the server and a
client (goals: RTF within 1 % of 1.0, no step more than two periods late:
the plant's ``steps_late`` event, its own pacing figure).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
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
    return graph_run(tmp, runtime, solver, executor, duration, index)["real_time_factor"]


def graph_run(tmp: Path, runtime: str, solver: str, executor: str, duration: float, index: int, **options) -> dict:
    """The metrics of one run of the paper scenario (``options``: more RunOptions fields)."""
    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    tag = "-".join(str(v) for v in options.values())
    result = run_scenario(
        RunOptions(
            SCENARIO,
            out_dir=tmp / f"{runtime}-{solver}-{executor}-{tag}-{index}",
            duration=duration,
            runtime=runtime,
            executor=executor,
            overrides={"thrust_allocator": {"solver": solver}},
            plots=False,
            quiet=True,
            **options,
        )
    )
    if result.exit_code != 0:
        raise RuntimeError(f"{runtime}/{solver}/{executor} {options}: run failed ({result.reason})")
    return result.metrics


def with_client(tmp: Path, duration: float, index: int, mode: str) -> tuple[dict, int]:
    """A composed DAQP run with the live view and one client reading every channel; (metrics, messages
    the client received)."""
    import socket

    from marine_bringup.harness.foxglove_client import FoxgloveClient

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    client = FoxgloveClient(f"ws://127.0.0.1:{port}", None).start()
    try:
        metrics = graph_run(tmp, "composed", "daqp", "events", duration, index, mode=mode, foxglove=str(port))
    finally:
        client.close()
    return metrics, sum(len(v) for v in client.messages.values())


def foxglove_bench(args) -> int:
    rows: dict[str, list] = {
        "lockstep": [],
        "lockstep + view + client": [],
        "realtime": [],
        "realtime + view + client": [],
    }
    with tempfile.TemporaryDirectory() as tmp:
        for index in range(args.repeat):
            try:
                rows["lockstep"].append((graph_run(Path(tmp), "composed", "daqp", "events", args.duration, index), 0))
                rows["lockstep + view + client"].append(with_client(Path(tmp), args.duration, index, "lockstep"))
                rows["realtime"].append(
                    (graph_run(Path(tmp), "composed", "daqp", "events", args.duration, index, mode="realtime"), 0)
                )
                rows["realtime + view + client"].append(with_client(Path(tmp), args.duration, index, "realtime"))
            except RuntimeError as exc:
                print(exc, file=sys.stderr)
                return 1
    print(f"paper scenario, composed DAQP, {args.duration:.0f} s of sim time, recorder on, median of {args.repeat}")
    print(f"{'run':26} {'RTF':>7} {'client got':>10}  steps late, per run")
    out = {}
    for name, samples in rows.items():
        rtfs = [m["real_time_factor"] for m, _ in samples]
        late = [m["node_events"].get("marine_sim", {}).get("steps_late", 0) for m, _ in samples]
        got = statistics.median(n for _, n in samples)
        out[name] = {
            "real_time_factor": statistics.median(rtfs),
            "real_time_factors": rtfs,
            "steps_late": late,
            "steps_late_max": max(late),
            "client_messages": got,
        }
        print(f"{name:26} {statistics.median(rtfs):7.3f} {got:10.0f}  {late}")
    ratio = out["lockstep + view + client"]["real_time_factor"] / out["lockstep"]["real_time_factor"]
    realtime = out["realtime + view + client"]
    print(f"lockstep RTF with the view / without = {ratio:.3f} (goal >= 0.9)")
    print(
        f"real time with the view: RTF {realtime['real_time_factor']:.4f} (goal within 1 % of 1.0), "
        f"{realtime['steps_late_max']} steps more than two periods late (goal 0; "
        f"{out['realtime']['steps_late_max']} without the view)"
    )
    if args.json:
        args.json.write_text(json.dumps({"runs": out, "lockstep_ratio": ratio, "duration_s": args.duration}, indent=2))
    return 0


def floor_ms(tmp: Path, duration: float, index: int) -> float:
    """ms/step of ``loop_floor.py`` over ``duration`` sim seconds, on a domain of its own."""
    from marine_bringup.run.domain import DomainLock

    with DomainLock(None) as lock:
        env = {**os.environ, "ROS_DOMAIN_ID": str(lock.domain_id), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
        steps = str(round(duration / 0.01) + 100)
        out = subprocess.run(
            [sys.executable, str(ROOT / "scripts" / "loop_floor.py"), steps, str(tmp / f"floor-{index}")],
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
    if out.returncode != 0:
        raise RuntimeError(f"loop_floor.py failed: {out.stderr[-500:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])["ms_per_step"]


def measure(args, configs) -> tuple[dict[tuple, list[float]], dict[str, list[float]], list[float]]:
    """Per configuration its RTFs, per solver the cores' RTFs, and the floor's ms/step, interleaved
    ``args.repeat`` times (RuntimeError: a run failed)."""
    from marine_bringup.run.closed_loop import run_closed_loop
    from marine_bringup.scenarios.scenario import load_scenario

    samples: dict[tuple, list[float]] = {c: [] for c in configs}
    ceiling: dict[str, list[float]] = {"daqp": [], "osqp": []}
    floors: list[float] = []
    scenario = load_scenario(SCENARIO)
    with tempfile.TemporaryDirectory() as tmp:
        for index in range(args.repeat):
            for config in configs:
                samples[config].append(graph_rtf(Path(tmp), *config, args.duration, index))
            for solver in ceiling:
                ceiling[solver].append(run_closed_loop(scenario, args.duration, solver).real_time_factor)
            floors.append(floor_ms(Path(tmp), args.duration, index))
    return samples, ceiling, floors


def report(args, samples, ceiling, floors) -> dict:
    """Print the table and the glue ratio; the figures as the JSON file has them."""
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
    floor = statistics.median(floors)
    cores = 10.0 / compute["daqp"]
    composed = next(r["ms_per_step"] for r in runs if r["runtime"] == "composed" and r["solver"] == "daqp")
    ratio = composed / (floor + cores)
    print(f"{'floor':10} {'-':6} {'events':16} {10.0 / floor:6.2f} {floor:8.3f}")
    print(
        f"composed DAQP / (floor + cores DAQP) = {composed:.3f} / ({floor:.3f} + {cores:.3f}) = {ratio:.2f} (goal 1.25)"
    )
    return {
        "runs": runs,
        "compute_only_real_time_factor": compute["daqp"],
        "compute_only": compute,
        "floor_ms_per_step": floor,
        "cores_ms_per_step": cores,
        "composed_over_floor_plus_cores": ratio,
        "duration_s": args.duration,
        "repeat": args.repeat,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="sim seconds per run")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument(
        "--glue", action="store_true", help="only what the glue ratio needs: composed DAQP, the cores, the floor"
    )
    parser.add_argument("--foxglove", action="store_true", help="the live view's cost instead (see above)")
    args = parser.parse_args()
    if args.foxglove:
        return foxglove_bench(args)
    try:
        samples, ceiling, floors = measure(args, CONFIGS[:1] if args.glue else CONFIGS)
    except RuntimeError as exc:
        print(exc, file=sys.stderr)
        return 1
    payload = report(args, samples, ceiling, floors)
    if args.json:
        args.json.write_text(json.dumps(payload, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
