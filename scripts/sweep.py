#!/usr/bin/env python3
"""Parameter sweeps: many runs of a scenario in parallel, one table and one figure.

    scripts/sweep.py SWEEP.yaml [--workers N] [--out DIR] [--scheduler ADDRESS]

The sweep file (``marine_bringup/scenarios/sweep.py``; examples in ``config/sweeps/``)
names a base scenario and a grid and/or seeded random samples of node
parameters. Each run is ``scripts/run_scenario.py`` in a process of its own,
on a ROS domain of its own, composed (the fastest runtime), without figures.
Locally the runs go to a process pool of N workers (default 2); with
``--scheduler ADDRESS`` to a Dask distributed cluster (``tcp://host:8786``),
each run a task on a worker that has this workspace at the same path.

A failed run is recorded with its reason and the sweep goes on. Running the
same command again skips the runs that completed (resume) and retries the
others. Output in DIR (default ``runs/sweep-<name>/``): ``runs/<id>/`` (each
run folder) and ``runs/<id>.json`` (its parameters and outcome),
``summary.csv`` (one row per run: parameters, every scalar of its
metrics.json, status, wall time) and ``summary.png`` (the sweep's metric
against each swept parameter). Exit 0 when every run completed, 1 if some
failed, 2 for a bad sweep file.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


class Progress:
    """One line of progress: done / total, failures, ETA (redrawn in place on a terminal)."""

    def __init__(self, total: int, skipped: int) -> None:
        self.total, self.done, self.failed, self.skipped = total, skipped, 0, skipped
        self.started = time.monotonic()
        self.tty = sys.stdout.isatty()

    def update(self, run_id: str, ok: bool) -> None:
        self.done += 1
        self.failed += 0 if ok else 1
        ran = self.done - self.skipped
        left = self.total - self.done
        eta = (time.monotonic() - self.started) / ran * left if ran else math.nan
        text = f"[sweep] {self.done}/{self.total} done, {self.failed} failed, ETA {eta:4.0f} s ({run_id})"
        print(("\r" + text) if self.tty else text, end="" if self.tty else "\n", flush=True)

    def close(self) -> None:
        if self.tty:
            print(flush=True)


def plot_summary(path: Path, sweep, rows: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from marine_bringup.scenarios.sweep import metric_value

    params = sweep.swept or ["run"]
    fig, axes = plt.subplots(1, len(params), figsize=(4.2 * len(params), 3.6), squeeze=False)
    for ax, name in zip(axes[0], params, strict=True):
        key = f"param.{name}" if name != "run" else "run"
        labels = [json.dumps(r.get(key)) if isinstance(r.get(key), list) else r.get(key) for r in rows]
        ys = [metric_value(r, sweep.metric) for r in rows]
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in labels)
        if numeric:
            ax.scatter(labels, ys)
        else:
            cats = sorted({str(v) for v in labels})
            ax.scatter([cats.index(str(v)) for v in labels], ys)
            ax.set_xticks(range(len(cats)), cats, rotation=20, fontsize=8)
        ax.set_xlabel(name)
        ax.set_ylabel(sweep.metric, fontsize=8)
        if all(y > 0 for y in ys if math.isfinite(y)) and any(math.isfinite(y) for y in ys):
            ax.set_yscale("log")
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(f"sweep {sweep.name}: {len(rows)} runs")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", type=Path)
    parser.add_argument("--workers", type=int, default=2, help="local process pool size")
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--scheduler", default=None, help="Dask scheduler address: run on that cluster")
    args = parser.parse_args()
    try:
        from marine_bringup.scenarios.scenario import ScenarioError
        from marine_bringup.scenarios.sweep import execute_run, finished, load_sweep, summary_row, write_summary
    except ImportError as exc:
        print(f"sweep: {exc}; run scripts/bootstrap.sh, then source scripts/env.sh", file=sys.stderr)
        return 2
    try:
        sweep = load_sweep(args.sweep)
    except ScenarioError as exc:
        print(f"sweep: {exc}", file=sys.stderr)
        return 2
    if args.workers < 1:
        print("sweep: --workers must be >= 1", file=sys.stderr)
        return 2
    out = (args.out or ROOT / "runs" / f"sweep-{sweep.name}").resolve()
    runs_dir = out / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    outcomes = {s.run_id: finished(runs_dir, s) for s in sweep.runs}
    todo = [s for s in sweep.runs if outcomes[s.run_id] is None]
    where = f"Dask scheduler {args.scheduler}" if args.scheduler else f"{args.workers} local workers"
    print(f"[sweep] {sweep.name}: {len(sweep.runs)} runs ({len(sweep.runs) - len(todo)} already done) on {where}")
    progress = Progress(len(sweep.runs), len(sweep.runs) - len(todo))
    job = (str(ROOT), str(sweep.scenario), sweep.duration, str(runs_dir))
    if args.scheduler:
        from distributed import Client
        from distributed import as_completed as completed

        engine = Client(args.scheduler)

        def submit(spec):
            return engine.submit(execute_run, *job, spec, key=f"{sweep.name}-{spec.run_id}", pure=False)
    else:
        completed = as_completed
        engine = ProcessPoolExecutor(max_workers=args.workers)

        def submit(spec):
            return engine.submit(execute_run, *job, spec)

    with engine:
        futures = {submit(s): s for s in todo}
        for future in completed(futures):
            spec = futures[future]
            outcomes[spec.run_id] = _outcome(future.result, spec)
            progress.update(spec.run_id, outcomes[spec.run_id]["exit_code"] == 0)
    progress.close()
    rows = []
    for spec in sweep.runs:
        metrics_file = runs_dir / spec.run_id / "metrics.json"
        metrics = json.loads(metrics_file.read_text()) if metrics_file.is_file() else None
        rows.append(summary_row(spec, outcomes[spec.run_id], metrics))
    write_summary(out / "summary.csv", sweep, rows)
    plot_summary(out / "summary.png", sweep, rows)
    failed = [r for r in rows if r["status"] != "completed"]
    for r in failed:
        print(f"[sweep] {r['run']} failed (exit {r['exit_code']}): {r['reason']}")
    print(f"[sweep] {len(rows) - len(failed)}/{len(rows)} completed; {out / 'summary.csv'}, {out / 'summary.png'}")
    return 1 if failed else 0


def _outcome(result, spec) -> dict:
    """The run's outcome; a task that raised (worker lost, no workspace) is a failed run, not a stop."""
    try:
        return result()
    except Exception as exc:  # the pool's and Dask's errors differ; any of them fails this run only
        return {"exit_code": None, "wall_s": math.nan, "reason": f"{type(exc).__name__}: {exc}"}


if __name__ == "__main__":
    sys.exit(main())
