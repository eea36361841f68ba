#!/usr/bin/env python3
"""How right the dynamic consequence check is: each single failure injected in the graph at three
moments of station keeping in a current, against what the check predicted from the cut just before.

    scripts/consequence_accuracy.py [--speed M_S] [--direction RAD] [--wandering] [--at 60 120 180]
                                    [--actuators] [--out DIR]

Each failure run is a lockstep graph run (three nodes, DDS, a bag) of
``station_keeping_current.yaml`` with its current constant at ``--speed``
toward ``--direction`` (default 0.15 m/s toward east: on the beam; with
``--wandering`` the scenario's own Gauss-Markov wander about them) and the
failure announced at time T. The prediction starts from the
cut before T (the fast-time loop, which is the lockstep graph to the bit:
test/test_closed_loop_graph.py) with the load estimated from the bag's
motion up to T (what the node knows, not the plant's environment), 60 s
ahead. The table gives the peak position deviation (from the controller's
reference, /controller_state) and its time after T, graph against
prediction, with the static margin of the same load beside (below 1:
the static check alarms) and the prediction's verdict. Goal
(docs/consequence.md): within 20 % or 5 mm, peak time within 5 s. Exit
status 1 when a row misses it.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from pathlib import Path

import yaml

from marine_bringup.consequence.config import ConsequenceConfig

ROOT = Path(__file__).resolve().parent.parent
BASE = ROOT / "config" / "scenarios" / "station_keeping_current.yaml"


def scenario_file(folder: Path, args: argparse.Namespace, event: dict | None, duration: float) -> Path:
    data = yaml.safe_load(BASE.read_text())
    data["current"].update(speed=args.speed, direction=args.direction)
    if not args.wandering:
        data["current"] = {"type": "constant", "speed": args.speed, "direction": args.direction}
    actuators = args.actuators
    data["duration"] = duration
    data["events"] = [event] if event else []
    if actuators:
        data["actuators"] = "vessel"
    for entry in data["nodes"].values():
        entry["params_file"] = str((BASE.parent / entry["params_file"]).resolve())
    name = "plain" if event is None else f"{event['thruster']}_{event['t']:g}"
    data["name"] = f"accuracy_{name}"
    path = folder / f"{data['name']}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def graph_peak(bag: Path, t0: float) -> tuple[float, float]:
    """(peak |position error| m over [t0, t0 + horizon), its time after t0 s) from /controller_state."""
    from marine_bringup.analysis.bag import read_bag
    from marine_common.ros.conversions import stamp_to_ns

    rows = [
        (stamp_to_ns(m.header.stamp) / 1e9, math.hypot(m.eta_error[0], m.eta_error[1]))
        for _, m in read_bag(bag, ("/controller_state",))["/controller_state"]
    ]
    window = [(t, e) for t, e in rows if t0 <= t < t0 + ConsequenceConfig.horizon_s - 1e-9]
    t, e = max(window, key=lambda r: r[1])
    return e, t - t0


def failure_row(case, t0: float, args, folder: Path, limits, static) -> tuple[str, bool]:
    """One failure run through the graph and its prediction: the table's line, whether it meets the goal."""
    from marine_bringup.analysis.bag import read_bag
    from marine_bringup.consequence.dynamic_check import predict
    from marine_bringup.consequence.replay import TOPICS, motion_loads
    from marine_bringup.run.closed_loop import ClosedLoop
    from marine_bringup.run.orchestrator import RunOptions, run_scenario
    from marine_bringup.run.preflight import build_loops
    from marine_bringup.scenarios.scenario import load_scenario

    event = {"t": t0, "thruster": case.thrusters[0], "fault": "stuck_zero", "announce": True}
    path = scenario_file(folder, args, event, t0 + ConsequenceConfig.horizon_s)
    result = run_scenario(RunOptions(path, out_dir=folder / path.stem, quiet=True, plots=False))
    if result.exit_code != 0:
        raise SystemExit(f"{case.name} at {t0}: the graph run failed: {result.reason}")
    bag = result.out_dir / "bag"
    loop = ClosedLoop(build_loops(load_scenario(path)))
    while loop.t_ns < round(t0 * 1e9):
        loop.step()
    at_ns = loop.t_ns - loop.sim.plant.dt_ns  # the last step before the cut, as the node takes it
    c = ConsequenceConfig
    estimate = motion_loads(read_bag(bag, TOPICS), static.vessel, c.load_window_s, c.load_lead_s, [at_ns])[at_ns]
    p = predict(loop.snapshots(), case, "announced", ConsequenceConfig.horizon_s, limits, estimate)
    margin = {m.case.name: m.margin for m in static.check(estimate).cases}[case.name]
    peak, at = graph_peak(bag, t0)
    error = abs(p.peak_position_m - peak)
    ok = (error <= 0.2 * peak or error <= 0.005) and abs(p.peak_position_after_s - at) <= 5.0
    line = (
        f"{case.name:>15} {t0:6.0f} {margin:7.2f} {peak * 1e3:9.2f} {p.peak_position_m * 1e3:8.2f} "
        f"{100 * error / peak if peak > 0 else 0.0:6.1f} {at:8.2f} {p.peak_position_after_s:7.2f} "
        f"{p.verdict:>7} {'yes' if ok else 'NO':>3}"
    )
    return line, ok


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--speed", type=float, default=0.15, help="the current's speed (m/s)")
    parser.add_argument("--direction", type=float, default=math.pi / 2, help="where it flows to (rad from north)")
    parser.add_argument("--wandering", action="store_true", help="the scenario's Gauss-Markov wander about it")
    parser.add_argument("--at", type=float, nargs="+", default=[60.0, 120.0, 180.0], help="failure times (s)")
    parser.add_argument("--actuators", action="store_true", help="thruster dynamics (rate-aware allocation)")
    parser.add_argument("--out", type=Path, default=None, help="keep the runs here")
    args = parser.parse_args()
    from marine_bringup.consequence.dynamic_check import Limits
    from marine_bringup.consequence.failure_cases import failure_cases
    from marine_bringup.consequence.static_check import StaticCheck
    from marine_common.vessel import load_vessel_file
    from marine_operator.guidance.limits import imca_defaults

    vessel = load_vessel_file("")
    given = imca_defaults(vessel.scale)
    limits = Limits.of(given)
    folder = args.out or Path(tempfile.mkdtemp(prefix="consequence_accuracy_"))
    folder.mkdir(parents=True, exist_ok=True)
    kind = "wandering" if args.wandering else "constant"
    print(
        f"current {args.speed} m/s toward {args.direction:.2f} rad ({kind}), thrusters "
        f"{'with dynamics' if args.actuators else 'ideal'}; runs in {folder}"
    )
    print(
        f"{'case':>15} {'at s':>6} {'static':>7} {'graph mm':>9} {'pred mm':>8} {'err %':>6} {'graph s':>8} "
        f"{'pred s':>7} {'verdict':>7} {'ok':>3}"
    )
    static = StaticCheck(vessel, ConsequenceConfig.static_margin, ConsequenceConfig.min_load_fraction)
    missed = 0
    for case in failure_cases(vessel):
        for t0 in args.at:
            line, ok = failure_row(case, t0, args, folder, limits, static)
            print(line, flush=True)
            missed += not ok
    print(f"{missed} of {len(failure_cases(vessel)) * len(args.at)} rows miss the goal")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
