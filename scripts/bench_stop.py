#!/usr/bin/env python3
"""Wall time of a user's stop (SIGINT to the orchestrator) per runtime, the two side by side.

    scripts/bench_stop.py [--repeat N] [--after S] [--json FILE]

Starts the paper scenario (100 s of sim time) with the orchestrator's own
command, sends SIGINT S wall seconds after time started, and measures the
wall time until the orchestrator has exited (every child reaped, bag closed,
partial metrics written). The runtimes alternate, N stops each, so that the
machine's drift hits both alike. Prints median and max per runtime; the
design's goal is 2 s. ``--json FILE`` writes
``{"runs": [{"runtime", "stop_s", "exit_code"}, ...], "median_s": {...}, "max_s": {...}}``.
"""

from __future__ import annotations

import argparse
import json
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "config" / "scenarios" / "paper_ellipse.yaml"
RUNTIMES = ("composed", "processes")


def one_stop(out: Path, runtime: str, after_s: float) -> tuple[float, int]:
    """(wall s from SIGINT to the orchestrator's exit, its exit code)."""
    argv = [sys.executable, str(ROOT / "scripts" / "run_scenario.py"), str(SCENARIO), "--duration", "100"]
    proc = subprocess.Popen(
        [*argv, "--out", str(out), "--runtime", runtime],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    assert proc.stdout is not None
    for line in proc.stdout:
        if "time started" in line:
            break
    time.sleep(after_s)
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    proc.communicate(timeout=60)
    return time.monotonic() - sent, proc.returncode


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="stops per runtime")
    parser.add_argument("--after", type=float, default=2.0, help="wall s of running before the SIGINT")
    parser.add_argument("--json", type=Path, help="write the figures to this file")
    args = parser.parse_args()
    runs = []
    with tempfile.TemporaryDirectory(prefix="bench_stop_") as tmp:
        for i in range(args.repeat):
            for runtime in RUNTIMES:
                stop_s, code = one_stop(Path(tmp) / f"{runtime}_{i}", runtime, args.after)
                runs.append({"runtime": runtime, "stop_s": round(stop_s, 3), "exit_code": code})
                print(f"{runtime:9s} stop {stop_s:5.2f} s  exit {code}", flush=True)
    times = {r: [x["stop_s"] for x in runs if x["runtime"] == r] for r in RUNTIMES}
    result = {
        "runs": runs,
        "median_s": {r: statistics.median(t) for r, t in times.items()},
        "max_s": {r: max(t) for r, t in times.items()},
    }
    for r in RUNTIMES:
        print(f"{r:9s} median {result['median_s'][r]:.2f} s, max {result['max_s'][r]:.2f} s (goal 2 s)")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2))
    return 0 if all(x["exit_code"] == 128 + signal.SIGINT for x in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
