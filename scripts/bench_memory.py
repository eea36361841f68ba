#!/usr/bin/env python3
"""Memory of a long run: the graph's resident set size over the run, and what it kept.

    scripts/bench_memory.py [--duration S] [--solver daqp|osqp] [--runtime composed|processes]
                            [--period S] [--keep DIR] [--json FILE]

Runs the paper scenario with the orchestrator's own command (lockstep, plots
off) and samples, every ``--period`` wall seconds, the RSS of each process of
the graph (/proc/PID/status VmRSS; the orchestrator's children). Prints the
RSS after the first tenth of the run (the start-up allocations done) and at
the end for each process, their growth, the bag's size (per sim second) and
the messages lost from metrics.json. A long run must keep its memory flat.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "config" / "scenarios" / "paper_ellipse.yaml"


def children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(p) for p in text.split()]


def rss_mb(pid: int) -> float | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def command_name(pid: int) -> str:
    try:
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except OSError:
        return str(pid)
    # the console script's name: graph_container, sim_node, ..., recorder
    names = [Path(a.decode()).name for a in argv if a and not a.startswith(b"-")]
    return next((n for n in names if not n.startswith("python")), str(pid))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--duration", type=float, default=2400.0, help="sim s")
    parser.add_argument("--solver", default="daqp", choices=("daqp", "osqp"))
    parser.add_argument("--runtime", default="composed", choices=("composed", "processes"))
    parser.add_argument("--period", type=float, default=2.0, help="wall s between samples")
    parser.add_argument("--keep", type=Path, help="run folder to keep (default: a temporary one)")
    parser.add_argument("--json", type=Path, help="write the figures to this file")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench_memory_") as tmp:
        out = args.keep or Path(tmp) / "run"
        argv = [
            sys.executable,
            str(ROOT / "scripts" / "run_scenario.py"),
            str(SCENARIO),
            "--duration",
            str(args.duration),
            "--runtime",
            args.runtime,
            "--no-plots",
            "--set",
            f"thrust_allocator.solver={args.solver}",
            "--out",
            str(out),
        ]
        proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        samples: list[tuple[float, dict[str, float]]] = []
        started = time.monotonic()
        while proc.poll() is None:
            sample = {command_name(c): rss_mb(c) for c in children(proc.pid)}
            samples.append((time.monotonic() - started, {k: v for k, v in sample.items() if v is not None}))
            time.sleep(args.period)
        wall = time.monotonic() - started
        metrics = json.loads((out / "metrics.json").read_text())
        bag_bytes = sum(f.stat().st_size for f in (out / "bag").iterdir())
    samples = [(t, s) for t, s in samples if s]
    first = next(s for t, s in samples if t >= samples[-1][0] * 0.1)
    last = samples[-1][1]
    print(
        f"{args.duration:.0f} s paper run, {args.runtime}, {args.solver}: exit {proc.returncode}, {wall:.0f} wall s, "
        f"{len(samples)} samples"
    )
    rows = {}
    for name in sorted(last):
        if name in first:
            rows[name] = {"rss_first_tenth_mb": first[name], "rss_end_mb": last[name]}
            print(
                f"  {name:>16}: RSS {first[name]:.1f} MB after a tenth -> {last[name]:.1f} MB at the end "
                f"({last[name] - first[name]:+.1f} MB)"
            )
    lost = metrics.get("messages_lost")
    print(f"  bag {bag_bytes / 1e6:.1f} MB ({bag_bytes / args.duration / 1e3:.0f} kB per sim s); messages lost {lost}")
    if args.json:
        result = {
            "exit_code": proc.returncode,
            "wall_s": wall,
            "rss": rows,
            "bag_bytes": bag_bytes,
            "lost": lost,
            "samples": samples,
        }
        args.json.write_text(json.dumps(result, indent=2))
    return 0 if proc.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
