#!/usr/bin/env python3
"""Does the consequence analysis warn before the failure would matter? A current that builds slowly
past what the worst single failure can hold, and the times of the analysis's alarms.

    scripts/consequence_early_warning.py [--direction RAD] [--beyond 1.3] [--ramp S] [--factor X]
                                         [--static-margin M] [--out DIR]

The ship keeps station heading north in a current toward ``--direction``
(default south: from dead ahead, the one direction from which Cybership II
with a main propeller out still balances a current exactly) that ramps from nothing (at 30 s) to ``--beyond``
times the slowest current the worst single failure still balances
(``capability/current_capability.py``: at rest, exact) over ``--ramp`` s.
The graph runs in real time at ``--factor`` with the analysis (announced
failures). Printed: when the true load crosses the worst failure's
capability and the intact vessel's, and when the static and the dynamic
alarms were first raised (metrics.json of the run).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "config" / "scenarios" / "station_keeping_current.yaml"
RAMP_START_S = 30.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--direction", type=float, default=math.pi, help="where the current flows to (rad)")
    parser.add_argument("--beyond", type=float, default=1.3, help="the final speed over the worst failure's")
    parser.add_argument("--ramp", type=float, default=400.0, help="seconds the current takes to build")
    parser.add_argument("--factor", type=float, default=3.0, help="real-time factor of the run")
    parser.add_argument("--static-margin", type=float, default=None, help="the static check's alarm margin")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    from marine_bringup.capability.current_capability import current_capability
    from marine_bringup.consequence.failure_cases import after_failure, failure_cases
    from marine_bringup.run.orchestrator import RunOptions, run_scenario
    from marine_common.force_capability import ForceCapability
    from marine_common.frames import wrap_angle
    from marine_common.vessel import load_vessel_file
    from marine_sim.dynamics import HullModel

    vessel = load_vessel_file("")
    hull = HullModel(vessel.rigid_body)
    beta_from = wrap_angle(args.direction - math.pi)  # heading 0: off the bow, where it comes from
    speeds = {
        c.name: current_capability(ForceCapability(after_failure(vessel, c)), hull, beta_from).speed_m_s
        for c in failure_cases(vessel)
    }
    intact = current_capability(ForceCapability(vessel), hull, beta_from).speed_m_s
    worst = min(speeds, key=speeds.get)
    final = args.beyond * speeds[worst]

    def crossing(speed: float) -> float:
        return RAMP_START_S + args.ramp * speed / final

    print(f"current from {math.degrees(beta_from):.0f} deg off the bow, to {final:.3f} m/s over {args.ramp:g} s")
    print("capability (m/s): " + ", ".join(f"{k} failed {v:.3f}" for k, v in speeds.items()) + f"; intact {intact:.3f}")
    folder = args.out or Path(tempfile.mkdtemp(prefix="consequence_warning_"))
    folder.mkdir(parents=True, exist_ok=True)
    data = yaml.safe_load(BASE.read_text())
    duration = RAMP_START_S + args.ramp + 30.0
    data.update(name="early_warning", duration=duration, mode="realtime")
    data["current"] = {
        "type": "ramp",
        "speed": final,
        "direction": args.direction,
        "ramp_start": RAMP_START_S,
        "ramp_duration": args.ramp,
    }
    for entry in data["nodes"].values():
        entry["params_file"] = str((BASE.parent / entry["params_file"]).resolve())
    path = folder / "early_warning.yaml"
    path.write_text(yaml.safe_dump(data))
    analysis = {"detections": "announced"}
    if args.static_margin is not None:
        analysis["static_margin"] = args.static_margin
    result = run_scenario(
        RunOptions(
            path,
            out_dir=folder / "run",
            quiet=True,
            consequence=True,
            overrides={"marine_sim": {"real_time_factor": args.factor}, "consequence_analysis": analysis},
        )
    )
    metrics = json.loads((result.out_dir / "metrics.json").read_text())
    c = metrics.get("consequence", {})
    t_worst, t_intact = crossing(speeds[worst]), crossing(intact) if math.isfinite(intact) else math.inf
    print(
        f"the load crosses the capability with {worst} failed at t = {t_worst:.1f} s, the intact one's at "
        f"{t_intact:.1f} s"
    )
    for name in ("first_static_alarm_s", "first_dynamic_alarm_s"):
        t = c.get(name)
        when = "never" if t is None else f"t = {t:.1f} s ({t - t_worst:+.1f} s from the crossing)"
        print(f"{name.replace('_', ' ')}: {when}")
    print(f"cuts analysed {c.get('cuts_analysed')}, skipped {c.get('cuts_skipped')}; run: {result.out_dir}")
    early = all(c.get(n) is not None and c[n] < t_worst for n in ("first_static_alarm_s", "first_dynamic_alarm_s"))
    return 0 if early else 1


if __name__ == "__main__":
    sys.exit(main())
