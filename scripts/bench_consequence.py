#!/usr/bin/env python3
"""Speed of the consequence analysis, measured side by side in one invocation (docs/consequence.md).

    scripts/bench_consequence.py [--part static dynamic dask realtime lockstep] [--duration S]

- static: one static update (every case's exact capability at both ends of
  the load's path), median of 200 load paths near one another (goal <= 10 ms);
- dynamic: one dynamic update of Cybership II with thruster dynamics
  (rate-aware allocation), every single failure, 60 s ahead, announced
  only and announced and detected, in this process and on the local pool of
  1 and 2 processes (goal <= 5 s with the local pool);
- dask: the same update on an externally started Dask scheduler with 1,
  then 2 workers (``dask scheduler``, ``dask worker``), the speed-up;
- realtime: the graph at 1x with and without the analysis: the fraction of
  dynamic updates done before the next cut came (goal >= 95 %) and the
  plant's steps taken late (goal: no more than without);
- lockstep: the graph's real-time factor with and without the analysis
  (goal >= 0.9x) and the fraction of cuts analysed, ``--repeats`` pairs
  taken in turn (the machine's speed drifts), the median ratio.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from marine_bringup.consequence.config import ConsequenceConfig

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "config" / "scenarios" / "station_keeping_current.yaml"


def limits():
    from marine_bringup.consequence.dynamic_check import Limits
    from marine_common.vessel import load_vessel_file
    from marine_operator.guidance.limits import imca_defaults

    given = imca_defaults(load_vessel_file("").scale)
    return Limits.of(given)


def bench_static() -> None:
    from marine_bringup.consequence.load_estimate import LoadPath
    from marine_bringup.consequence.static_check import StaticCheck
    from marine_common.vessel import load_vessel_file

    check = StaticCheck(load_vessel_file(""), 1.0, 0.001)
    rng = np.random.default_rng(1)
    base, rate = np.array([0.3, 0.2, 0.02]), np.array([0.002, -0.001, 0.0001])  # N, N/s
    loads = [LoadPath(base + rng.normal(scale=0.01, size=3), rate, ConsequenceConfig.load_lead_s) for _ in range(200)]
    check.check(loads[0])
    gc.freeze()  # as the node does after its start (nodes/consequence_node.py)
    times = []
    for load in loads:
        t = time.perf_counter()
        check.check(load)
        times.append(time.perf_counter() - t)
    print(
        f"static update, {len(check.cases)} cases: median {statistics.median(times) * 1e3:.2f} ms, "
        f"99th percentile {np.percentile(times, 99) * 1e3:.2f} ms, max {max(times) * 1e3:.2f} ms (goal <= 10 ms)"
    )


def cut_with_dynamics():
    """(a cut of station keeping in the current with thruster dynamics (rate-aware allocation) at 30 s,
    the load the analysis estimates then)."""
    import yaml

    from marine_bringup.consequence.load_estimate import LoadEstimate
    from marine_bringup.run.closed_loop import ClosedLoop
    from marine_bringup.run.preflight import build_loops
    from marine_bringup.scenarios.scenario import parse_scenario

    data = yaml.safe_load(SCENARIO.read_text())
    data["actuators"] = "vessel"
    loop = ClosedLoop(build_loops(parse_scenario(data, SCENARIO)))
    estimate = LoadEstimate(loop.sim.vessel, ConsequenceConfig.load_window_s)
    for _ in range(3000):
        record = loop.step()
        estimate.update(record.t_s, record.applied, record.nu)
    return loop, estimate.path(ConsequenceConfig.load_lead_s)


def tasks(cut_and_load, detections: tuple[str, ...]) -> list[tuple]:
    from marine_bringup.consequence.dynamic_check import update_tasks
    from marine_bringup.consequence.failure_cases import failure_cases

    loop, load = cut_and_load
    cases = failure_cases(loop.sim.vessel)
    return update_tasks(loop.snapshots(), cases, detections, ConsequenceConfig.horizon_s, limits(), load)


def timed_update(submit, work: list[tuple]) -> float:
    from marine_bringup.consequence.dynamic_check import predict

    started = time.perf_counter()
    futures = [submit(predict, *t) for t in work]
    for f in futures:
        f.result()
    return time.perf_counter() - started


def bench_dynamic() -> None:
    from concurrent.futures import Future

    from marine_bringup.consequence.pool import AnalysisPool

    loop = cut_with_dynamics()

    def here(function, *args):
        f: Future = Future()
        f.set_result(function(*args))
        return f

    for detections in (("announced",), ("announced", "detected")):
        work = tasks(loop, detections)
        serial = timed_update(here, work)
        row = [f"in this process {serial:.2f} s"]
        for workers in (1, 2):
            pool = AnalysisPool(workers)
            try:
                timed_update(pool.submit, work[:workers])  # the workers' imports, before the clock
                wall = timed_update(pool.submit, work)
            finally:
                pool.close()
            row.append(f"pool of {workers}: {wall:.2f} s ({serial / wall:.2f}x)")
        print(
            f"dynamic update, {len(work)} runs of {ConsequenceConfig.horizon_s:g} s, rate-aware: "
            + "; ".join(row)
            + " (goal <= 5 s)"
        )


def dask_submit(client):
    def submit(function, *args):
        return client.submit(function, *args, pure=False)

    return submit


def bench_dask() -> None:
    from distributed import Client

    from marine_bringup.harness.dask_cluster import LocalDaskCluster

    loop = cut_with_dynamics()
    work = tasks(loop, ("announced", "detected"))
    with LocalDaskCluster() as cluster:
        results = {}
        for count in (1, 2):
            cluster.add_worker()
            client = Client(cluster.address, timeout="30s")
            client.wait_for_workers(count, timeout=60)
            submit = dask_submit(client)
            timed_update(submit, work[:count])  # the workers' imports first
            results[count] = timed_update(submit, work)
            client.close()
    print(
        f"dynamic update on Dask ({len(work)} runs): 1 worker {results[1]:.2f} s, 2 workers "
        f"{results[2]:.2f} s: speed-up {results[1] / results[2]:.2f}x"
    )


def graph_run(mode: str, duration: float, consequence: bool, out: Path):
    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    result = run_scenario(
        RunOptions(
            SCENARIO, out_dir=out, mode=mode, duration=duration, quiet=True, plots=False, consequence=consequence
        )
    )
    if result.exit_code != 0:
        raise SystemExit(f"the {mode} run failed: {result.reason}")
    return result


def dynamic_updates(bag: Path) -> tuple[int, int, int]:
    """(updates done, of them done before the next cut came, cuts) from the bag's /consequence."""
    from marine_bringup.analysis.bag import read_bag

    analyses = [m for _, m in read_bag(bag, ("/consequence",))["/consequence"]]
    cuts = {round(m.dynamic_cut_s, 3) for m in analyses if m.dynamic_state == "verdict"}
    on_time = {round(m.dynamic_cut_s, 3) for m in analyses if m.dynamic_state == "verdict" and not m.dynamic_late}
    last = analyses[-1] if analyses else None
    total = (last.cuts_analysed + last.cuts_skipped) if last else 0
    return len(cuts), len(on_time), total


def bench_realtime(duration: float) -> None:
    with tempfile.TemporaryDirectory() as folder:
        without = graph_run("realtime", duration, False, Path(folder) / "without").metrics
        with_it = graph_run("realtime", duration, True, Path(folder) / "with")
        sim_without = without["node_events"].get("marine_sim", {})
        sim_with = with_it.metrics["node_events"].get("marine_sim", {})
        done, on_time, _ = dynamic_updates(with_it.out_dir / "bag")
        print(
            f"real time 1x, {duration:g} s: updates on time {on_time}/{done} "
            f"({100 * on_time / max(done, 1):.0f} %, goal >= 95 %); steps late > 1 period: without "
            f"{sim_without.get('steps_late_one_period', 0)}, with {sim_with.get('steps_late_one_period', 0)}; "
            f"answered late: without {sim_without.get('steps_answered_late', 0)}, with "
            f"{sim_with.get('steps_answered_late', 0)}"
        )


def bench_lockstep(duration: float, repeats: int) -> None:
    ratios, analysed, total = [], 0, 0
    with tempfile.TemporaryDirectory() as folder:
        for k in range(repeats):
            a = graph_run("lockstep", duration, False, Path(folder) / f"without{k}").metrics["real_time_factor"]
            with_it = graph_run("lockstep", duration, True, Path(folder) / f"with{k}")
            b = with_it.metrics["real_time_factor"]
            done, _, cuts = dynamic_updates(with_it.out_dir / "bag")
            analysed, total = analysed + done, total + cuts
            ratios.append(b / a)
            print(f"lockstep, {duration:g} s, pair {k + 1}: RTF without {a:.1f}x, with {b:.1f}x ({b / a:.2f})")
    print(
        f"lockstep: median ratio {statistics.median(ratios):.2f} of {repeats} pairs (goal >= 0.9); cuts analysed "
        f"{analysed} of {total} ({100 * analysed / max(total, 1):.0f} %)"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parts = ("static", "dynamic", "dask", "realtime", "lockstep")
    parser.add_argument("--part", nargs="+", choices=parts, default=list(parts))
    parser.add_argument("--duration", type=float, default=120.0, help="sim s of each graph run")
    parser.add_argument("--repeats", type=int, default=3, help="lockstep pairs, taken in turn")
    args = parser.parse_args()
    if "static" in args.part:
        bench_static()
    if "dynamic" in args.part:
        bench_dynamic()
    if "dask" in args.part:
        bench_dask()
    if "realtime" in args.part:
        bench_realtime(args.duration)
    if "lockstep" in args.part:
        bench_lockstep(args.duration, args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
