#!/usr/bin/env python3
"""Compare run folders side by side: tracking windows, settling, limits, what the plant applied
against what the allocator planned, shaft reversals, combination usage, and one figure.

    scripts/compare_runs.py RUN_DIR[=LABEL] RUN_DIR[=LABEL] ... [--out FIG.png] [--json FILE]

Each RUN_DIR is a run folder of scripts/run_scenario.py (its metrics.json and
bag/). Prints one table row per run and window; --out draws the position
error of every run over time in one figure; --json writes the rows.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def parse_run(text: str) -> tuple[Path, str]:
    path, _, label = text.partition("=")
    return Path(path), label or Path(path).name


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=parse_run, metavar="RUN_DIR[=LABEL]")
    parser.add_argument("--out", type=Path, default=None, help="figure of the position errors (PNG)")
    parser.add_argument("--json", type=Path, default=None, help="write the table as JSON")
    parser.add_argument("--title", default="position error")
    args = parser.parse_args()
    try:
        from marine_bringup.analysis.bag import read_bag, run_arrays
        from marine_bringup.analysis.metrics import tracking_errors
        from marine_bringup.analysis.plots import fig_compare_position_error
        from marine_common.ros.topics import CONTROLLER_STATE
    except ImportError as exc:
        print(f"compare_runs: {exc}; run scripts/bootstrap.sh, then source scripts/env.sh", file=sys.stderr)
        return 2
    rows, series = [], []
    for run_dir, label in args.runs:
        metrics_file = run_dir / "metrics.json"
        if not metrics_file.is_file():
            print(f"compare_runs: {run_dir} is not a run folder (no metrics.json)", file=sys.stderr)
            return 2
        rows.append(table_row(run_dir, label, json.loads(metrics_file.read_text(encoding="utf-8"))))
        if args.out is not None:
            t, position, _ = tracking_errors(run_arrays(read_bag(run_dir / "bag", (CONTROLLER_STATE.name,))))
            series.append((label, t, position))
    print(f"{'run':<28} {'window':>9} {'RMS pos [mm]':>13} {'max pos [mm]':>13} {'RMS heading [deg]':>18}")
    for row in rows:
        print_row(row)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        fig_compare_position_error(series, args.out, args.title)
        print(f"figure: {args.out}")
    if args.json is not None:
        args.json.write_text(json.dumps({"runs": rows}, indent=2) + "\n", encoding="utf-8")
    return 0


def table_row(run_dir: Path, label: str, metrics: dict) -> dict:
    """What the table shows of one run, from its metrics.json."""
    return {
        "label": label,
        "run": str(run_dir),
        "windows": metrics.get("windows", []),
        "settling_time_s": metrics.get("settling_time_s", {}),
        "limit_binding_fraction": metrics.get("limit_binding_fraction"),
        "applied_minus_planned": metrics.get("applied_minus_planned"),
        "combination_usage": metrics.get("combination_usage"),
        "mode_changes": {
            t["name"]: (t.get("mode_changes_after_20s"), t.get("shortest_between_mode_changes_after_20s_s"))
            for t in metrics.get("thrusters", [])
            if len(t.get("mode_counts", {})) > 1 or t.get("mode_changes")
        },
    }


def print_row(row: dict) -> None:
    """The table's lines of one run."""
    for w in row["windows"]:
        print(
            f"{row['label']:<28} {w['t0']:4.0f}-{w['t1']:<4.0f} {w['rms_position_error_m'] * 1e3:13.3f} "
            f"{w['max_position_error_m'] * 1e3:13.3f} {w['rms_heading_error_deg']:18.4f}"
        )
    settle = ", ".join(
        f"{band}: {t:.1f} s" if t is not None else f"{band}: never" for band, t in row["settling_time_s"].items()
    )
    binding = row["limit_binding_fraction"]
    print(
        f"{row['label']:<28} settled inside {settle or 'n/a'}; limits bound on "
        + (f"{binding:.1%}" if binding is not None else "n/a")
        + " of the steps"
    )
    gap = row["applied_minus_planned"]
    if gap:
        print(
            f"{row['label']:<28} |applied - planned|: RMS {gap['rms']:.3e}, max {gap['max']:.3e} "
            f"(N, Nm; {gap['steps']} steps after the first)"
        )
    for name, (count, shortest) in row["mode_changes"].items():
        between = f"shortest {shortest:.2f} s apart" if shortest is not None else "none twice"
        print(f"{row['label']:<28} {name}: {count} mode changes after t = 20 s, {between}")
    if row["combination_usage"]:
        usage = ", ".join(f"{k}: {v}" for k, v in row["combination_usage"].items())
        print(f"{row['label']:<28} combination usage (steps): {usage}")


if __name__ == "__main__":
    sys.exit(main())
