#!/usr/bin/env python3
"""Controller step time (RBF-NN backstepping law with reference and anti-windup) versus hidden nodes.

    scripts/bench_controller.py [--sizes 100 1000 10000] [--steps N] [--json FILE]

Prints per size the median, p90 and p99 of one controller step (the core, as
the node calls it per /odom), and the cost per 1000 nodes above the smallest
size (linearity), all measured side by side in this run.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import timeit
from dataclasses import replace
from pathlib import Path

import numpy as np

from ship_controller.config import ControllerConfig
from ship_controller.controller import build_controller


def bench(n: int, steps: int) -> np.ndarray:
    controller = build_controller(replace(ControllerConfig(), hidden_nodes=n))
    rng = np.random.default_rng(0)
    times = np.empty(steps)
    for k in range(steps):
        eta = np.array([0.1, 1.9, 0.2]) + 0.01 * rng.standard_normal(3)
        nu = np.array([0.2, 0.0, -0.05]) + 0.01 * rng.standard_normal(3)
        shortfall = np.array([-0.1, 0.05, 0.0])
        t0 = time.perf_counter()
        controller.step(0.01 * k, eta, nu, shortfall)
        times[k] = time.perf_counter() - t0
    return times[steps // 10 :] * 1e6  # drop the warm-up


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 10000])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    rows = []
    for n in args.sizes:
        t = bench(n, args.steps)
        rows.append(
            {
                "hidden_nodes": n,
                "median_us": float(np.median(t)),
                "p90_us": float(np.percentile(t, 90)),
                "p99_us": float(np.percentile(t, 99)),
            }
        )
    a = np.ones(6)
    calibration = min(timeit.repeat(lambda: a @ a, number=20000, repeat=5)) / 20000 * 1e9
    print(f"machine: a numpy dot of two 6-vectors takes {calibration:.0f} ns here (for comparing runs)")
    base = rows[0]
    print(f"{'hidden nodes':>12} {'median us':>10} {'p90 us':>9} {'p99 us':>9} {'us per 1000 nodes above n0':>27}")
    for row in rows:
        extra = row["hidden_nodes"] - base["hidden_nodes"]
        slope = (row["median_us"] - base["median_us"]) / extra * 1000 if extra else float("nan")
        row["us_per_1000_nodes"] = slope if extra else None
        print(
            f"{row['hidden_nodes']:12d} {row['median_us']:10.1f} {row['p90_us']:9.1f} {row['p99_us']:9.1f} "
            f"{slope:27.1f}"
        )
    if args.json:
        args.json.write_text(json.dumps({"numpy_dot6_ns": calibration, "sizes": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
