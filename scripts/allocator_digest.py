#!/usr/bin/env python3
"""Every allocator mode on fixed tau sequences, as digests: a refactoring's check that outputs stay bit for bit.

    scripts/allocator_digest.py --write FILE     # before the change
    scripts/allocator_digest.py --compare FILE   # after it: exit 1 naming what differs

The configurations: each vessel file, and Cybership II with its port
thruster failed; solvers osqp, daqp and pinv; the three searches; ideal,
rate-aware and rate-unaware thrusters (the vessel's dynamics); switching
penalty 0 and 0.3. Each allocates 700 tau (a smooth sequence, random ones,
the smooth one reversed and tripled), with a rejected input at step 150 and
a measured state at step 200. Per configuration and step, a SHA-256 of every
output of the result (setpoints, pieces, combination, achieved, slack,
shortfall, cost, status and its text, iterations, violation, QP counts,
delivered forces), timings aside; a configuration the allocator refuses
keeps its reason.
"""

from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import sys
from pathlib import Path

import numpy as np

from marine_common.thruster_health import with_capacity
from marine_common.vessel import default_vessel_path, load_vessel
from thrust_allocator.allocator import ThrustAllocator

SOLVERS = ("osqp", "daqp", "pinv")
SEARCHES = ("enumerate", "bounded", "branch_and_bound")
THRUSTERS = ("ideal", "rate", "unaware")
PENALTIES = (0.0, 0.3)
HOLD_STEP, OBSERVE_STEP = 150, 200


def vessels() -> dict:
    folder = Path(default_vessel_path()).parent
    out = {path.stem: load_vessel(path) for path in sorted(folder.glob("*.yaml"))}
    cybership = load_vessel(default_vessel_path())
    out["cybership2_port_failed"] = with_capacity(cybership, {cybership.thrusters[1].name: 0.0})
    return out


def taus() -> np.ndarray:
    t = 50.0 + 0.01 * np.arange(300)
    smooth = np.column_stack([3.0 * np.sin(0.1 * t) + 1.0, 2.0 * np.cos(0.13 * t), 0.5 * np.sin(0.2 * t)])
    wild = np.random.default_rng(7).normal(0.0, 6.0, (100, 3))
    return np.vstack([smooth, wild, smooth[::-1] * 3.0])


TAUS = taus()  # every configuration allocates the same sequence


def step_digest(r) -> str:
    parts = [r.u, r.tau_achieved, r.slack, r.limit_shortfall, r.delivered if r.delivered is not None else np.zeros(0)]
    text = repr((r.pieces, r.combination, r.cost, r.status, r.status_text, r.iterations, r.max_violation_n))
    counts = repr((r.qp_solves, r.robust_solves, r.delivered is None))
    digest = hashlib.sha256(text.encode() + counts.encode())
    for array in parts:
        digest.update(np.ascontiguousarray(array, dtype=float).tobytes())
    return digest.hexdigest()[:16]


def run(vessel, solver: str, search: str, thrusters: str, penalty: float) -> list[str] | str:
    kwargs = {} if thrusters == "ideal" else {"dynamics": [t.dynamics for t in vessel.thrusters]}
    if thrusters != "ideal":
        kwargs["rate_limits"] = thrusters == "rate"
    try:
        allocator = ThrustAllocator(vessel, solver=solver, search=search, switching_penalty=penalty, **kwargs)
    except ValueError as exc:
        return f"refused: {exc}"
    out = []
    for step, tau in enumerate(TAUS):
        out.append(step_digest(allocator.hold(tau) if step == HOLD_STEP else allocator.allocate(tau)))
        actual = allocator.actual  # None without dynamics in older trees, which this may check too
        if step == OBSERVE_STEP and getattr(actual, "predicts", actual is not None):
            allocator.observe(actual.actual * 0.5)
    return out


def digests() -> dict[str, list[str] | str]:
    out = {}
    for (name, vessel), solver, search, thrusters, penalty in itertools.product(
        vessels().items(), SOLVERS, SEARCHES, THRUSTERS, PENALTIES
    ):
        if solver == "pinv" and (search != "bounded" or penalty):
            continue  # the baseline has no search and no penalty
        out[f"{name} {solver} {search} {thrusters} {penalty}"] = run(vessel, solver, search, thrusters, penalty)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", type=Path, help="write the digests to this JSON file")
    group.add_argument("--compare", type=Path, help="compare with the digests in this JSON file")
    args = parser.parse_args()
    now = digests()
    if args.write:
        args.write.write_text(json.dumps(now, indent=0) + "\n", encoding="utf-8")
        print(f"{len(now)} configurations written to {args.write}")
        return 0
    before = json.loads(args.compare.read_text(encoding="utf-8"))
    differ = 0
    for key in sorted(set(now) | set(before)):
        a, b = before.get(key), now.get(key)
        if a == b:
            continue
        differ += 1
        if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
            steps = [k for k, (x, y) in enumerate(zip(a, b, strict=True)) if x != y]
            print(f"differs: {key}: {len(steps)} steps, the first {steps[0]}")
        else:
            print(f"differs: {key}: {a if isinstance(a, str) else 'steps'} -> {b if isinstance(b, str) else 'steps'}")
    print(f"{len(now)} configurations, {differ} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
