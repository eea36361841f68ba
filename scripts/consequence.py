#!/usr/bin/env python3
"""Redo every consequence analysis of a recorded run from its snapshots and print the table.

    scripts/consequence.py RUN_FOLDER_OR_BAG [--workers N] [--scheduler tcp://HOST:PORT]

The run must have been made with ``--consequence`` (its bag then holds the
loop nodes' snapshots). The analysis's parameters are the run's
(``params/consequence_analysis*.yaml`` of the run folder, else the defaults).
Each complete cut is run again in fast time, every single failure announced
and detected; where the node analysed that cut, the redone verdict is
compared with its own ("node" column: = the same to the digit, else what
the node said). Exit status: 0, 1 a redone verdict differs from the node's,
2 bad input. docs/consequence.md.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path


def _runner(pool):
    """The prediction tasks run on ``pool``, results in order."""
    from marine_bringup.consequence.dynamic_check import predict

    def run(tasks):
        futures = [pool.submit(predict, *t) for t in tasks]
        return [f.result() for f in futures]

    return run


def _same(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b)) or (math.isinf(a) and a == b)


def _print_table(redone) -> int:
    """One line per cut, case and detection; returns how many redone verdicts differ from the node's."""
    from marine_bringup.consequence.analysis import worst_by_case

    print(
        f"{'cut s':>7} {'load [N, N, Nm]':>24} {'case':>15} {'static':>7} {'detection':>9} {'peak mm':>8} {'at s':>6} "
        f"{'head deg':>8} {'recov s':>7} {'verdict':>7}  node"
    )
    differ = 0
    for cut in redone:
        margins = {m.case.name: m for m in cut.static.cases}
        worst = worst_by_case(cut.predictions)
        for p in cut.predictions:
            m = margins[p.case]
            static = "no load" if math.isnan(m.margin) else f"{m.margin:.2f}"
            node = cut.recorded.get(p.case)
            mark = ""
            if node is not None and worst[p.case] is p:
                same = node.verdict == p.verdict and all(
                    _same(a, b)
                    for a, b in (
                        (node.peak_position_m, p.peak_position_m),
                        (node.peak_heading_deg, p.peak_heading_deg),
                        (node.recovery_s, p.recovery_s),
                    )
                )
                mark = "=" if same else f"node: {node.verdict} {node.peak_position_m * 1e3:.2f} mm"
                differ += not same
            load = "[" + ", ".join(f"{x:.4f}" for x in cut.load.now) + "]"
            print(
                f"{cut.t_s:7.2f} {load:>24} {p.case:>15} {static:>7} {p.detection:>9} {p.peak_position_m * 1e3:8.2f} "
                f"{p.peak_position_after_s:6.1f} {p.peak_heading_deg:8.3f} {p.recovery_s:7.1f} {p.verdict:>7}  {mark}"
            )
    return differ


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", type=Path, help="the run folder (or its bag/)")
    parser.add_argument("--workers", type=int, default=0, help="local processes for the runs (0: here, in turn)")
    parser.add_argument("--scheduler", default="", help="a Dask scheduler for the runs (tcp://HOST:PORT)")
    args = parser.parse_args()
    bag = args.run / "bag" if (args.run / "bag").is_dir() else args.run
    folder = bag.parent
    if not any(bag.glob("*.mcap")):
        parser.error(f"{bag}: no MCAP bag there")
    from marine_bringup.analysis.bag import read_bag
    from marine_bringup.analysis.report import effective_config
    from marine_bringup.consequence.dynamic_check import Limits
    from marine_bringup.consequence.pool import AnalysisPool
    from marine_bringup.consequence.replay import TOPICS, redo
    from marine_common.vessel import VesselError, load_vessel_file
    from marine_operator.guidance.limits import limits_with

    config = effective_config(folder, "consequence_analysis")  # the run's own parameters, else the defaults
    try:
        vessel = load_vessel_file(config.vessel_file)
        given = limits_with(vessel.scale, config.limits_given())
    except (VesselError, ValueError) as exc:
        print(f"consequence: {exc}", file=sys.stderr)
        return 2
    limits = Limits.of(given)
    pool = AnalysisPool(max(args.workers, 1), args.scheduler) if args.workers > 0 or args.scheduler else None
    messages = read_bag(bag, TOPICS)
    try:
        redone = redo(messages, vessel, config, limits, None if pool is None else _runner(pool))
    finally:
        if pool is not None:
            pool.close()
    if not redone:
        print("consequence: no complete cut in the bag (was the run made with --consequence?)", file=sys.stderr)
        return 2
    differ = _print_table(redone)
    print(f"{len(redone)} cuts redone ({sum(c.load_source == 'recorded' for c in redone)} analysed by the node)")
    if differ:
        print(f"{differ} verdicts differ from the node's", file=sys.stderr)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
