#!/usr/bin/env python3
"""Capability of a thruster configuration: how much it holds, from where, after which failure.

    scripts/capability.py VESSEL.yaml [--directions 36] [--lever M] [--out DIR]
        [--compare VESSEL.yaml ...]
        [--confirm CASE BETA_DEG FRACTION ...] [--duration S] [--bench]
    scripts/capability.py VESSEL.yaml --environment wind [--directions 36] [--dynamic-factor F]
        [--confirm CASE BETA_DEG FRACTION ...] [--duration S] [--out DIR]

For every direction off the bow, intact, after each single thruster failure
and with each thruster derated to 0.5: the largest thrust the thrusters
produce exactly (force capability; a yaw moment of LEVER x sway per N with
``--lever``), and the slowest constant current from that direction that the
vessel at rest can no longer balance (current capability, from the plant's
own hull model). Writes DIR/capability.png (polar plots: intact, each failure,
the worst-failure envelope), capability.csv and capability.json (every point
and the summary per case: least within +/-30 deg of the bow and over 360 deg)
and prints the summary.

``--compare`` adds vessels and writes DIR/comparison.png (intact and worst
single failure of each). ``--confirm CASE BETA FRACTION`` (repeatable; CASE
as in the summary, e.g. intact or "tunnel failed") writes a station-keeping
scenario in a constant current from BETA at FRACTION x the predicted current
capability (the failure announced at t = 0) to DIR/scenarios/, runs it
through the graph for ``--duration`` s and prints its verdict
(``marine_bringup/capability/confirm.py``). ``--bench`` times the rose
(36 directions x intact and every single failure, force and current) against
one 120 s station-keeping run through the graph, in this one invocation.

Differences from DNV-ST-0111: model scale; the environment is a current
through the hull model only (no wind or wave drift load models); no dynamic
allowance is kept back.

``--environment wind`` gives instead, per direction and case (intact and each
single failure), the largest full-scale mean wind the vessel holds at rest,
with the waves and current DNV-ST-0111 Table 2-1 ties to that wind, all three
co-linear (``marine_bringup/capability/wind_capability.py``, which states the
differences from the standard), and writes DIR/wind_capability.png and .json.
Its ``--confirm`` runs the graph in that sea at FRACTION x the predicted wind
(mean loads: no gusts, the waves' mean drift; docs/sea.md).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def compute(vessel_file: Path, directions: int, lever: float, names: list[str] | None = None):
    from marine_bringup.capability import rose as r
    from marine_common.vessel import load_vessel

    vessel = load_vessel(vessel_file)
    points = r.rose(vessel, directions, lever, names=names)
    points += r.worst_failure(points, r.failure_cases(vessel))
    return vessel, points


def write_tables(points, out: Path) -> dict:
    from marine_bringup.capability import rose as r

    rows = r.as_rows(points)
    with open(out / "capability.csv", "w", newline="", encoding="utf-8") as stream:
        writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    summary = r.summary(points)
    (out / "capability.json").write_text(json.dumps({"summary": summary, "points": rows}, indent=1))
    return summary


def print_summary(name: str, summary: dict) -> None:
    print(f"{name}: least force (N) and current (m/s), within +/-30 deg of the bow and over 360 deg")
    for case, row in summary.items():
        current = ""
        if "current_min_m_s" in row:
            current = (
                f"; current {row['current_min_bow_m_s']:.4f} near the bow, {row['current_min_m_s']:.4f} "
                f"from {row['current_min_from_deg']:g} deg (switching pieces: {row['current_switching_min_m_s']:.4f})"
            )
        print(f"  {case:>28}: force {row['force_min_bow_n']:7.3f} near the bow, {row['force_min_n']:7.3f}{current}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("vessel", type=Path)
    parser.add_argument("--directions", type=int, default=36)
    parser.add_argument("--lever", type=float, default=0.0, help="m: yaw moment per N = lever x sin(beta)")
    parser.add_argument("--out", type=Path, default=Path("capability"))
    parser.add_argument("--compare", type=Path, nargs="*", default=[])
    parser.add_argument("--confirm", nargs=3, action="append", default=[], metavar=("CASE", "BETA_DEG", "FRACTION"))
    parser.add_argument("--duration", type=float, default=120.0, help="sim s of each confirmation run")
    parser.add_argument("--bench", action="store_true")
    parser.add_argument("--environment", choices=("current", "wind"), default="current")
    parser.add_argument("--dynamic-factor", type=float, default=1.0, help="wind: the load's factor (DNV L1: 1.25)")
    args = parser.parse_args()
    if args.directions < 4:
        parser.error("--directions must be at least 4")
    from marine_bringup.capability.confirm import run_confirmation
    from marine_bringup.capability.figures import write_comparison, write_rose
    from marine_bringup.capability.rose import case_name, failure_cases
    from marine_common.vessel import VesselError, load_vessel

    try:  # before the rose: a misspelt case is told at once
        named = load_vessel(args.vessel)
        confirms = [(case_name(named, case), float(beta), float(fraction)) for case, beta, fraction in args.confirm]
    except (VesselError, ValueError) as exc:
        parser.error(f"--confirm: {exc}")
    args.out.mkdir(parents=True, exist_ok=True)
    if args.environment == "wind":
        return wind_main(args, named, confirms)
    try:
        started = time.perf_counter()
        vessel, points = compute(args.vessel, args.directions, args.lever)
        elapsed = time.perf_counter() - started
    except (VesselError, ValueError) as exc:
        print(f"capability: {args.vessel}: {exc}", file=sys.stderr)
        return 2
    print_summary(vessel.name, write_tables(points, args.out))
    print(f"({len(points)} points in {elapsed:.2f} s)")
    write_rose(points, failure_cases(vessel), f"{vessel.name}: capability", args.out / "capability.png")
    if args.compare:
        roses = {vessel.name: points}
        for other in args.compare:
            other_vessel, other_points = compute(other, args.directions, args.lever)
            roses[other_vessel.name] = other_points
        write_comparison(roses, args.out / "comparison.png")
        print(f"comparison: {args.out / 'comparison.png'}")
    for case, beta, fraction in confirms:
        row = run_confirmation(args.vessel, case, beta, fraction, args.duration, args.out)
        print(json.dumps(row))
    if args.bench:
        from marine_bringup.capability import rose as r

        started = time.perf_counter()
        r.rose(vessel, 36, args.lever, names=[r.INTACT, *failure_cases(vessel)])
        rose_s = time.perf_counter() - started
        run = run_confirmation(args.vessel, r.INTACT, 0.0, 0.5, 120.0, args.out / "bench")
        runs_s = 36 * (1 + len(failure_cases(vessel))) * run["wall_s"]
        print(
            f"bench: the rose (36 directions x {1 + len(failure_cases(vessel))} cases, force and current) "
            f"{rose_s:.2f} s; one 120 s station-keeping run {run['wall_s']:.1f} s, so the "
            f"{36 * (1 + len(failure_cases(vessel)))} runs it replaces {runs_s:.0f} s: ratio 1/{runs_s / rose_s:.0f}"
        )
    return 0


def wind_main(args, vessel, confirms) -> int:
    """``--environment wind``: the capability in wind speed, its figure and its confirmations."""
    from marine_bringup.capability.confirm import run_confirmation
    from marine_bringup.capability.figures import write_wind_rose
    from marine_bringup.capability.rose import INTACT, failure_cases
    from marine_bringup.capability.wind_capability import wind_rose, wind_summary

    try:
        started = time.perf_counter()
        points = wind_rose(vessel, args.directions, [INTACT, *failure_cases(vessel)], args.dynamic_factor)
        elapsed = time.perf_counter() - started
    except ValueError as exc:
        print(f"capability: {args.vessel}: {exc}", file=sys.stderr)
        return 2
    summary = wind_summary(points)
    rows = [p.__dict__ for p in points]
    (args.out / "wind_capability.json").write_text(json.dumps({"summary": summary, "points": rows}, indent=1))
    print(
        f"{vessel.name}: least mean wind held (m/s full scale, DP capability number), dynamic factor "
        f"{args.dynamic_factor:g}: within +/-30 deg of the bow and over 360 deg"
    )
    for case, row in summary.items():
        print(
            f"  {case:>22}: {row['wind_min_bow_m_s']:6.2f} (BF {row['beaufort_bow']}) near the bow, "
            f"{row['wind_min_m_s']:6.2f} (BF {row['beaufort_min']}) from {row['wind_min_from_deg']:g} deg"
        )
    print(f"({len(points)} points in {elapsed:.2f} s)")
    write_wind_rose(
        points, failure_cases(vessel), f"{vessel.name}: capability in wind", args.out / "wind_capability.png"
    )
    for case, beta, fraction in confirms:
        row = run_confirmation(args.vessel, case, beta, fraction, args.duration, args.out, environment="wind")
        print(json.dumps(row))
    return 0


if __name__ == "__main__":
    sys.exit(main())
