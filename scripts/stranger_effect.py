#!/usr/bin/env python3
"""What a stranger publishing on /tau does to the paper run, in real time and in lockstep.

    scripts/stranger_effect.py [--wrench X Y N] [--rate HZ] [--join S] [--for S] [--json FILE]

Runs the paper scenario (composed, policy ``warn``: the run goes on) once per
mode. At sim time ``--join`` a stranger node (``intruder``) joins the run's
domain and publishes the geometry_msgs/Wrench ``--wrench`` (N, N, Nm) on /tau
at ``--rate`` Hz for ``--for`` wall seconds, as the intruder of issue 26 did.
Its messages are told apart in the bag by their value. Prints per mode: the
sim window they span, how many reached the bag, the position error (RMS and
max) in the 10 s before, during and in the 20 s after, and the wall time from the
stranger's joining to its detection by the allocator.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "config" / "scenarios" / "paper_ellipse.yaml"
DURATION_S = {"realtime": 100.0, "lockstep": 300.0}  # sim s: the window fits, with 20 s after it
AFTER_S = 20.0  # sim s after the stranger's last message in the "after" window
BEFORE_S = 10.0  # sim s before its first message in the "before" window


def errors_in(t: np.ndarray, error: np.ndarray, t0: float, t1: float) -> dict[str, float | None]:
    inside = (t >= t0) & (t < t1)
    if not inside.any():
        return {"rms_mm": None, "max_mm": None}
    e = error[inside]
    return {"rms_mm": float(np.sqrt(np.mean(e**2)) * 1e3), "max_mm": float(e.max() * 1e3)}


def one_run(mode: str, args: argparse.Namespace, tmp: Path) -> dict:
    from geometry_msgs.msg import Wrench

    from marine_bringup.analysis.bag import read_bag, run_arrays
    from marine_bringup.analysis.metrics import tracking_errors
    from marine_bringup.harness.stranger import Stranger
    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    data = yaml.safe_load(SCENARIO.read_text())
    data["foreign_publishers"] = {"policy": "warn"}
    for entry in data["nodes"].values():
        if "params_file" in entry:
            entry["params_file"] = str((SCENARIO.parent / entry["params_file"]).resolve())
    scenario = tmp / f"{mode}.yaml"
    scenario.write_text(yaml.safe_dump(data))
    wrench = Wrench()
    wrench.force.x, wrench.force.y, wrench.torque.z = args.wrench
    state: dict = {}

    def follow(orch, progress) -> None:
        t = progress.get("t") or 0.0
        if "stranger" not in state and t >= args.join:
            state["stranger"] = Stranger(orch.domain_id, "intruder", "/tau", wrench, args.rate)
        elif "stranger" in state and "left" not in state:
            if state["stranger"].created_wall + args.duration <= time.time():
                state["stranger"].close()
                state["left"] = True

    out = tmp / mode
    result = run_scenario(
        RunOptions(
            scenario, out_dir=out, mode=mode, duration=DURATION_S[mode], quiet=True, plots=False, on_progress=follow
        )
    )
    stranger = state["stranger"]
    if "left" not in state:
        stranger.close()
    messages = read_bag(out / "bag")
    theirs = [t_ns / 1e9 for t_ns, m in messages["/tau"] if (m.force.x, m.force.y, m.torque.z) == tuple(args.wrench)]
    t, position, _ = tracking_errors(run_arrays(messages))
    report = result.metrics["foreign_publishers"].get("thrust_allocator", {})
    t0, t1 = (min(theirs), max(theirs)) if theirs else (float("nan"), float("nan"))
    return {
        "mode": mode,
        "exit_code": result.exit_code,
        "sent": stranger.sent,
        "in_bag": len(theirs),
        "window_s": [t0, t1],
        "before": errors_in(t, position, t0 - BEFORE_S, t0),
        "during": errors_in(t, position, t0, t1),
        "after": errors_in(t, position, t1, t1 + AFTER_S),
        "detected_after_s": (report.get("detected_wall") or float("nan")) - stranger.created_wall,
        "contaminated_from_s": result.metrics["contaminated_from_s"],
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--wrench", type=float, nargs=3, default=[5.0, -3.0, 1.0], metavar=("X", "Y", "N"))
    parser.add_argument("--rate", type=float, default=200.0, help="Hz")
    parser.add_argument("--join", type=float, default=60.0, help="sim s at which the stranger joins")
    parser.add_argument("--for", dest="duration", type=float, default=8.0, help="wall s it publishes")
    parser.add_argument("--modes", nargs="+", default=["realtime", "lockstep"], choices=sorted(DURATION_S))
    parser.add_argument("--json", type=Path, help="write the figures to this file")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory(prefix="stranger_effect_") as tmp:
        for mode in args.modes:
            rows.append(one_run(mode, args, Path(tmp)))
    print(f"stranger: {args.wrench} on /tau at {args.rate:g} Hz for {args.duration:g} wall s from t = {args.join:g} s")
    for r in rows:
        w = r["window_s"]
        print(
            f"{r['mode']:>9}: exit {r['exit_code']}, {r['in_bag']} of {r['sent']} in the bag over t = "
            f"{w[0]:.2f}-{w[1]:.2f} s; position error RMS/max [mm] before "
            f"{r['before']['rms_mm']:.2f}/{r['before']['max_mm']:.2f}, during "
            f"{r['during']['rms_mm']:.1f}/{r['during']['max_mm']:.1f}, 20 s after "
            f"{r['after']['rms_mm']:.1f}/{r['after']['max_mm']:.1f}; detected {r['detected_after_s']:.2f} wall s "
            "after it joined"
        )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
