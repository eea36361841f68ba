#!/usr/bin/env python3
"""Station keeping in a Beaufort sea, on both hulls and several seeds, through the graph (lockstep).

    scripts/sea_station_keeping.py [--beaufort 4] [--seeds 1 2 3] [--duration 600] [--after 100]
                                   [--out DIR]

Runs config/scenarios/station_keeping_beaufort<N>.yaml (the paper's hull)
and its _skjetne twin (the physical hull), each with the wind and wave seeds
given, and prints per run, from ``--after`` s of sim time on: the RMS and
largest position and heading deviation from the station, and each thruster's
load (|f| over its region's largest force in that direction, from /guidance):
mean and largest. The goal at Beaufort 4: inside IMCA M 220's warning limits
scaled to 1:70 (42.9 mm, 3 deg) on the paper's hull. Writes sea_station_keeping.json.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
HULLS = {"paper": "", "skjetne": "_skjetne"}


def run_one(scenario: Path, seed: int, duration: float, after: float, out: Path) -> dict:
    from marine_bringup.analysis.bag import read_bag
    from marine_bringup.run.orchestrator import RunOptions, run_scenario
    from marine_common.frames import wrap_angles
    from marine_common.ros.conversions import stamp_to_ns

    data = yaml.safe_load(scenario.read_text())
    data["sea"]["wind"]["seed"] = data["sea"]["waves"]["seed"] = seed
    if "vessel_file" in data:
        data["vessel_file"] = str((scenario.parent / data["vessel_file"]).resolve())
    data["duration"] = duration
    path = out / f"{scenario.stem}_seed{seed}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    result = run_scenario(RunOptions(path, out_dir=out / path.stem, quiet=True, plots=False))
    if result.exit_code != 0:
        return {"scenario": scenario.stem, "seed": seed, "failed": result.reason}
    messages = read_bag(out / path.stem / "bag", ("/controller_state", "/guidance"))
    states = [(stamp_to_ns(m.header.stamp) * 1e-9, m) for _, m in messages["/controller_state"]]
    kept = [m for t, m in states if t >= after]
    eta = np.array([m.eta for m in kept])
    target = np.array(data["reference"]["station_target"])
    position_mm = 1e3 * np.hypot(eta[:, 0] - target[0], eta[:, 1] - target[1])
    heading_deg = np.degrees(wrap_angles(eta[:, 2] - target[2]))
    guidance = [m for _, m in messages["/guidance"] if stamp_to_ns(m.header.stamp) * 1e-9 >= after]
    loads = np.array([m.thruster_load for m in guidance])
    names = list(guidance[0].thruster_names)
    return {
        "scenario": scenario.stem,
        "seed": seed,
        "position_rms_mm": float(np.sqrt(np.mean(position_mm**2))),
        "position_max_mm": float(position_mm.max()),
        "heading_rms_deg": float(np.sqrt(np.mean(heading_deg**2))),
        "heading_max_deg": float(np.abs(heading_deg).max()),
        "load_mean": dict(zip(names, loads.mean(axis=0).round(4).tolist(), strict=True)),
        "load_max": dict(zip(names, loads.max(axis=0).round(4).tolist(), strict=True)),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--beaufort", type=int, default=4, choices=(4, 6))
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--duration", type=float, default=600.0)
    parser.add_argument("--after", type=float, default=100.0, help="sim s: the figures are taken from here on")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    if not 0.0 <= args.after < args.duration:
        parser.error("--after must be in [0, duration)")
    out = args.out or Path(tempfile.mkdtemp(prefix="sea_station_keeping_"))
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for suffix in HULLS.values():
        scenario = ROOT / "config" / "scenarios" / f"station_keeping_beaufort{args.beaufort}{suffix}.yaml"
        for seed in args.seeds:
            row = run_one(scenario, seed, args.duration, args.after, out)
            rows.append(row)
            if "failed" in row:
                print(f"{row['scenario']:>36} seed {seed}: FAILED ({row['failed']})")
                continue
            loads = ", ".join(f"{n} {row['load_mean'][n]:.3f}/{row['load_max'][n]:.3f}" for n in row["load_mean"])
            print(
                f"{row['scenario']:>36} seed {seed}: position RMS {row['position_rms_mm']:6.2f} mm, "
                f"max {row['position_max_mm']:6.2f} mm; heading RMS {row['heading_rms_deg']:.3f} deg, "
                f"max {row['heading_max_deg']:.3f} deg; load mean/max {loads}",
                flush=True,
            )
    (out / "sea_station_keeping.json").write_text(json.dumps(rows, indent=2))
    print(f"figures from t >= {args.after:g} s; runs and sea_station_keeping.json in {out}")
    return 0 if all("failed" not in r for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
