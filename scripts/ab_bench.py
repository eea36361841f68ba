#!/usr/bin/env python3
"""One benchmark script from two checkouts, runs alternated: the ratio of each figure, with its spread.

    scripts/ab_bench.py CHECKOUT_A CHECKOUT_B [--rounds N] [--keys SUFFIX ...] -- BENCH [ARGS ...]

Runs ``CHECKOUT/scripts/BENCH ARGS --json FILE`` in each checkout's own
environment (its ``scripts/env.sh``: its venv and its built ``install/``),
A, B, A, B, ... for N rounds, so that the machine's drift hits both alike.
Every numeric figure of the JSON whose key ends with one of ``--keys``
(default ``median_us``, ``ms_per_step``) and that both report is printed:
A's and B's median over the rounds, and B / A (the median of the
per-round ratios, with their smallest and largest). Above 1: B is slower.
Build each checkout first (``colcon build`` in it).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path


def flatten(data, prefix: str = "") -> dict[str, float]:
    """Every numeric leaf of a JSON document by its dotted path."""
    out: dict[str, float] = {}
    if isinstance(data, dict):
        for key, value in data.items():
            out |= flatten(value, f"{prefix}.{key}" if prefix else str(key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            out |= flatten(value, f"{prefix}[{i}]")
    elif isinstance(data, int | float) and not isinstance(data, bool):
        out[prefix] = float(data)
    return out


def run_once(checkout: Path, bench: list[str], json_file: Path) -> dict[str, float]:
    """The figures of one run of the bench script in ``checkout``'s environment."""
    script = " ".join(["set +u;", ". scripts/env.sh;", "python", *bench, "--json", str(json_file)])
    done = subprocess.run(["bash", "-c", script], cwd=checkout, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if done.returncode != 0:
        sys.stderr.write(done.stderr.decode(errors="replace")[-2000:])
        raise SystemExit(f"ab_bench: {bench[0]} failed in {checkout} (exit {done.returncode})")
    return flatten(json.loads(json_file.read_text()))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path, help="checkout A (the reference)")
    parser.add_argument("b", type=Path, help="checkout B")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--keys", nargs="+", default=["median_us", "ms_per_step"])
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    args, bench = parser.parse_args(argv[:split]), argv[split + 1 :]  # the bench's own arguments after --
    if not bench or args.rounds < 1:
        parser.error("give -- BENCH [ARGS ...] and --rounds >= 1")
    bench = [f"scripts/{bench[0]}", *bench[1:]]
    runs: dict[str, list[dict[str, float]]] = {"a": [], "b": []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            for side, checkout in (("a", args.a), ("b", args.b)):
                runs[side].append(run_once(checkout.resolve(), bench, Path(tmp) / f"{side}{r}.json"))
                print(f"round {r + 1}/{args.rounds}: {side.upper()} done", flush=True)
    keys = [k for k in runs["a"][0] if k.endswith(tuple(args.keys)) and all(k in run for run in runs["a"] + runs["b"])]
    print(f"\n{'figure':70} {'A':>10} {'B':>10} {'B/A':>6} {'min':>6} {'max':>6}")
    for key in keys:
        a = [run[key] for run in runs["a"]]
        b = [run[key] for run in runs["b"]]
        ratios = [y / x for x, y in zip(a, b, strict=True) if x > 0.0]
        if not ratios:
            continue
        print(
            f"{key[-70:]:70} {statistics.median(a):10.2f} {statistics.median(b):10.2f} "
            f"{statistics.median(ratios):6.3f} {min(ratios):6.3f} {max(ratios):6.3f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
