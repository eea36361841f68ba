#!/usr/bin/env python3
"""Wall time from a stranger's arrival on /tau to its detection, per runtime, side by side.

    scripts/bench_detection.py [--repeat N] [--json FILE]

Runs the paper scenario in lockstep; at 1 s of sim time a stranger node
(``marine_bringup/harness/stranger.py``) joins the run's domain and
publishes on /tau. The allocator's publisher watch finds it and the
orchestrator stops the run (exit 7). The figure is the wall time from the
stranger's creation to the detection the allocator reports
(``foreign_publishers.detected_wall`` in metrics.json). The runtimes
alternate, N runs each. The design's goal is 1 s (the run's Fast DDS profile
announces every 0.25 s, the watch counts four times a second). The tests
assert only that the stranger is found; this script measures how fast.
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
RUNTIMES = ("composed", "processes")
JOIN_AT_S = 1.0  # sim s
GOAL_S = 1.0


def one_detection(out: Path, runtime: str) -> tuple[float | None, int]:
    """(wall s from the stranger's arrival to its detection, None if never; the run's exit code)."""
    from marine_bringup.harness.stranger import Stranger
    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    state: dict = {}

    def join(orch, progress) -> None:
        if "stranger" not in state and (progress.get("t") or 0.0) >= JOIN_AT_S:
            state["stranger"] = Stranger(orch.domain_id, "intruder", "/tau")

    options = RunOptions(SCENARIO, out_dir=out, duration=60.0, runtime=runtime, quiet=True, plots=False)
    options.on_progress = join
    try:
        result = run_scenario(options)
    finally:
        if "stranger" in state:
            state["stranger"].close()
    report = (result.metrics or {}).get("foreign_publishers", {}).get("thrust_allocator")
    if report is None or "stranger" not in state:
        return None, result.exit_code
    return report["detected_wall"] - state["stranger"].created_wall, result.exit_code


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per runtime")
    parser.add_argument("--json", type=Path, help="write the figures to this file")
    args = parser.parse_args()
    runs = []
    with tempfile.TemporaryDirectory(prefix="bench_detection_") as tmp:
        for i in range(args.repeat):
            for runtime in RUNTIMES:
                seconds, code = one_detection(Path(tmp) / f"{runtime}_{i}", runtime)
                runs.append({"runtime": runtime, "detection_s": seconds, "exit_code": code})
                shown = "never" if seconds is None else f"{seconds:5.3f} s"
                print(f"{runtime:9s} detected after {shown}  exit {code}", flush=True)
    summary = {}
    for runtime in RUNTIMES:
        found = [r["detection_s"] for r in runs if r["runtime"] == runtime and r["detection_s"] is not None]
        missed = sum(1 for r in runs if r["runtime"] == runtime and r["detection_s"] is None)
        summary[runtime] = {
            "median_s": statistics.median(found) if found else None,
            "max_s": max(found) if found else None,
            "missed": missed,
        }
        if found:
            print(
                f"{runtime:9s} median {summary[runtime]['median_s']:.3f} s, max {summary[runtime]['max_s']:.3f} s, "
                f"{missed} missed (goal {GOAL_S:g} s)"
            )
    if args.json:
        args.json.write_text(json.dumps({"runs": runs, "summary": summary}, indent=2))
    return 0 if all(r["detection_s"] is not None for r in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
