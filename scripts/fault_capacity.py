#!/usr/bin/env python3
"""Which single thruster failures leave a run's forces attainable: from the thrust regions, not a guess.

    scripts/fault_capacity.py RUN_DIR [--from T] [--json FILE]

Takes the commanded tau of every step of a run (its bag's /controller_state,
t >= T, default 30 s: after the initial transient) and, for the whole vessel
and each thruster failed alone, reports the attainable force box (per axis,
from the regions' corners) and on how many steps that tau lies outside what
the remaining thrusters can give (the allocation QP weighted to meet tau at
any thrust; a slack above 1 mN counts). A failure under which this force
history stays attainable can fly the run as it was; one under which it does
not needs another force history (a larger error, or none that holds), which
only a run with the failure tells.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

# A slack below this (N) is solver precision: tau is attainable.
ATTAINABLE_TOL_N = 1e-3


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--from", dest="t_from", type=float, default=30.0, help="first sim second used")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    try:
        import numpy as np

        from marine_bringup.analysis.bag import read_bag_or_recover
        from marine_bringup.analysis.report import effective_config
        from marine_common.ros.topics import CONTROLLER_STATE
        from marine_common.thruster_health import attainable_box, with_capacity
        from marine_common.vessel import load_vessel_file
        from thrust_allocator.supervision.capacity import unattainable_part
    except ImportError as exc:
        print(f"fault_capacity: {exc}; run scripts/bootstrap.sh, then source scripts/env.sh", file=sys.stderr)
        return 2
    messages, _, _ = read_bag_or_recover(args.run_dir / "bag", (CONTROLLER_STATE.name,))
    states = [m for _, m in messages.get(CONTROLLER_STATE.name, []) if m.header.stamp.sec >= args.t_from]
    if not states:
        print(f"fault_capacity: no /controller_state at t >= {args.t_from} s in {args.run_dir}", file=sys.stderr)
        return 2
    taus = np.array([[m.tau_commanded.force.x, m.tau_commanded.force.y, m.tau_commanded.torque.z] for m in states])
    vessel = load_vessel_file(effective_config(args.run_dir, "thrust_allocator").vessel_file)
    rows = []
    for failed in (None, *vessel.thruster_names):
        degraded = with_capacity(vessel, {failed: 0.0} if failed else {})
        lower, upper = attainable_box(degraded)
        gap = unattainable_part(degraded, taus)
        outside = gap > ATTAINABLE_TOL_N
        rows.append(
            {
                "failed": failed or "none",
                "attainable_min": lower.tolist(),
                "attainable_max": upper.tolist(),
                "steps": int(gap.size),
                "unattainable_steps": int(outside.sum()),
                "max_unattainable_n": float(gap.max()),
            }
        )
    need_lo, need_hi = taus.min(axis=0), taus.max(axis=0)
    print(
        f"{len(taus)} steps from t = {args.t_from:g} s; commanded tau range X [{need_lo[0]:.2f}, {need_hi[0]:.2f}] N, "
        f"Y [{need_lo[1]:.2f}, {need_hi[1]:.2f}] N, N [{need_lo[2]:.2f}, {need_hi[2]:.2f}] Nm"
    )
    print(f"{'failed':>15}  {'attainable X [N]':>17}  {'Y [N]':>15}  {'N [Nm]':>15}  unattainable steps  max gap")
    for r in rows:
        bounds = zip(r["attainable_min"], r["attainable_max"], strict=True)
        box = "  ".join(f"[{lo:6.2f}, {hi:6.2f}]" for lo, hi in bounds)
        share = r["unattainable_steps"] / r["steps"]
        print(f"{r['failed']:>15}  {box}  {r['unattainable_steps']:7d} ({share:6.1%})  {r['max_unattainable_n']:.3f}")
    if args.json:
        args.json.write_text(json.dumps({"run": str(args.run_dir), "t_from_s": args.t_from, "rows": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
