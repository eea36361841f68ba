"""Time-domain confirmation of a capability (DNV-ST-0111's Level 3 in spirit): station-keeping
scenarios in a constant current at a fraction of the predicted capability, and their verdict.

A run holds station when, from ``SETTLED_S`` on, the position error stays
within 0.05 m and the heading error within 2 deg, and the allocator's
limit-caused shortfall (``limit_shortfall``, not the slack, which the paper's
weights always leave) stays under 1 mN on at least 95 % of the steps. It is
lost when the position error passes 0.5 m or the shortfall is above 1 mN on
more than half of the steps; between the two the verdict is "unclear".
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from marine_bringup.analysis.metrics import tracking_errors
from marine_bringup.capability.current_capability import flows_to_direction
from marine_bringup.capability.rose import DERATE_FACTOR, INTACT

SETTLED_S = 60.0  # s: the verdict looks from here on
HOLD_POSITION_M, HOLD_HEADING_DEG, HOLD_SHARE = 0.05, 2.0, 0.95
LOST_POSITION_M, LOST_SHARE = 0.5, 0.5
SHORTFALL_N = 1e-3  # N (and Nm): a step's limit_shortfall below this counts as none


def case_events(case: str) -> list[dict[str, Any]]:
    """The scenario ``events`` of a rose case, announced at t = 0: "X failed" (stuck at zero),
    "X at 0.5" (reduced), intact (none)."""
    if case == INTACT:
        return []
    if case.endswith(" failed"):
        return [{"t": 0.0, "thruster": case[: -len(" failed")], "fault": "stuck_zero"}]
    suffix = f" at {DERATE_FACTOR:g}"
    if case.endswith(suffix):
        return [{"t": 0.0, "thruster": case[: -len(suffix)], "fault": "reduced", "factor": DERATE_FACTOR}]
    raise ValueError(f"unknown case {case!r} (intact, 'THRUSTER failed' or 'THRUSTER at {DERATE_FACTOR:g}')")


def station_scenario(
    vessel_file: Path,
    case: str,
    beta_from_deg: float,
    speed_m_s: float,
    duration_s: float,
    environment: str = "current",
) -> dict[str, Any]:
    """A scenario mapping: station keeping at the origin, heading north, at rest at t = 0, in a
    constant current of ``speed_m_s`` (model scale) from ``beta_from_deg`` off the bow, or
    (``environment`` wind) in a full-scale mean wind of ``speed_m_s`` with its waves and current
    (DNV-ST-0111 Table 2-1), co-linear, as mean loads (no gusts, the mean drift); the case's fault at 0."""
    heading = 0.0
    what = "m/s full-scale wind" if environment == "wind" else "m/s current"
    data: dict[str, Any] = {
        "name": f"capability_{environment}_{case.replace(' ', '_')}_{beta_from_deg:g}deg_{speed_m_s:.4f}",
        "description": f"{case}: station keeping in {speed_m_s:.4f} {what} from {beta_from_deg:g} deg off the bow",
        "duration": float(duration_s),
        "mode": "lockstep",
        "initial_pose": [0.0, 0.0, heading],
        "initial_velocity": [0.0, 0.0, 0.0],
        "disturbance": "none",
        "reference": {"type": "station_keeping", "station_target": [0.0, 0.0, heading]},
        "vessel_file": str(Path(vessel_file).resolve()),
    }
    if environment == "wind":
        data["sea"] = wind_sea(speed_m_s, math.degrees(heading) + beta_from_deg)
    else:
        data["current"] = {
            "type": "constant",
            "speed": float(speed_m_s),
            "direction": flows_to_direction(math.radians(beta_from_deg), heading),
        }
    if events := case_events(case):
        data["events"] = events
    return data


def wind_sea(wind_m_s: float, from_deg: float) -> dict[str, Any]:
    """A scenario's ``sea``: the full-scale mean wind and Table 2-1's waves and current, as mean loads."""
    from marine_bringup.capability.wind_capability import sea_of_wind
    from marine_sim.wind import NPD_MAX_MEAN_M_S

    sea = sea_of_wind(wind_m_s, beyond_m_s=NPD_MAX_MEAN_M_S)  # 1.1 x a capability near Beaufort 11
    out: dict[str, Any] = {
        "wind": {"speed": float(wind_m_s), "direction": from_deg, "gust": "none"},
        "current": {"speed": sea.current_m_s, "direction": from_deg},
    }
    if sea.hs_m > 0.0:
        out["waves"] = {"hs": sea.hs_m, "tp": sea.tp_s, "gamma": 3.3, "direction": from_deg, "drift": "mean"}
    return out


def verdict(arrays: dict[str, Any]) -> dict[str, Any]:
    """The run's figures from ``SETTLED_S`` on and whether it held station (module docstring)."""
    t, position, heading = tracking_errors(arrays)
    settled = t >= SETTLED_S
    shortfall = np.max(np.abs(arrays["limit_shortfall"]), axis=1)[arrays["alloc_t"] >= SETTLED_S]
    figures = {
        "max_position_error_m": float(position[settled].max()),
        "max_heading_error_deg": float(np.degrees(np.abs(heading[settled]).max())),
        "share_without_shortfall": float(np.mean(shortfall < SHORTFALL_N)),
    }
    holds = (
        figures["max_position_error_m"] <= HOLD_POSITION_M
        and figures["max_heading_error_deg"] <= HOLD_HEADING_DEG
        and figures["share_without_shortfall"] >= HOLD_SHARE
    )
    lost = figures["max_position_error_m"] > LOST_POSITION_M or 1.0 - figures["share_without_shortfall"] > LOST_SHARE
    figures["verdict"] = "holds" if holds else "lost" if lost else "unclear"
    return figures


def run_confirmation(
    vessel_file: Path,
    case: str,
    beta_from_deg: float,
    fraction: float,
    duration_s: float,
    out: Path,
    environment: str = "current",
) -> dict[str, Any]:
    """Predict the case's current (or wind) capability from ``beta_from_deg``, write the
    station-keeping scenario at ``fraction`` of it to ``out/scenarios/``, run it through the graph
    (lockstep, composed, the controller's defaults) into ``out/runs/`` and give its verdict."""
    import time

    import yaml

    from marine_bringup.analysis.bag import read_bag, run_arrays
    from marine_bringup.capability.current_capability import current_capability
    from marine_bringup.capability.rose import case_name, cases
    from marine_bringup.run.orchestrator import RunOptions, run_scenario
    from marine_common.force_capability import ForceCapability
    from marine_common.vessel import load_vessel
    from marine_sim.dynamics import HullModel

    vessel = load_vessel(vessel_file)
    case = case_name(vessel, case)
    force = ForceCapability(cases(vessel)[case])
    hull = HullModel(vessel.rigid_body)
    if environment == "wind":
        from marine_bringup.capability.wind_capability import wind_capability

        predicted = wind_capability(force, vessel, hull, math.radians(beta_from_deg)).wind_m_s
    else:
        predicted = current_capability(force, hull, math.radians(beta_from_deg)).speed_m_s
    if not math.isfinite(predicted):
        raise ValueError(
            f"{case} from {beta_from_deg:g} deg holds every {environment} the model has: nothing to confirm"
        )
    data = station_scenario(vessel_file, case, beta_from_deg, fraction * predicted, duration_s, environment)
    (out / "scenarios").mkdir(parents=True, exist_ok=True)
    path = out / "scenarios" / f"{data['name']}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    started = time.monotonic()
    result = run_scenario(RunOptions(path, out_dir=out / "runs" / data["name"], quiet=True, plots=False))
    row: dict[str, Any] = {
        "case": case,
        "beta_deg": beta_from_deg,
        "fraction": fraction,
        "predicted_m_s": predicted,
        "speed_m_s": fraction * predicted,
        "exit_code": result.exit_code,
        "wall_s": time.monotonic() - started,
        "run": str(result.out_dir),
    }
    if result.exit_code == 0:
        row.update(verdict(run_arrays(read_bag(result.out_dir / "bag"), vessel.thruster_names)))
    return row
