"""Capability roses of a vessel: force and current capability per direction, intact, after each
single thruster failure and with each thruster derated, and the summary numbers per case.

In the spirit of DNV-ST-0111's capability plots (Levels 1-2: a quasi-static
balance), with these differences: model scale (Cybership II, 1:70); the only
environment is a constant current through the plant's own hull model (no wind
or wave drift load models); no dynamic allowance is kept back for the
controller (the whole region is available to the balance).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

import numpy as np

from marine_bringup.capability.current_capability import current_capability
from marine_common.force_capability import ForceCapability, direction
from marine_common.thrust_regions import convex_hull
from marine_common.thruster_health import with_capacity
from marine_common.vessel import Vessel
from marine_sim.dynamics import HullModel

INTACT = "intact"
DERATE_FACTOR = 0.5  # the derated cases: each thruster alone at half its limits
BOW_SECTOR_DEG = 30.0  # the summary's "near the bow": within +/- this of head-on
WORST = "worst single failure"


def cases(vessel: Vessel) -> dict[str, Vessel]:
    """{case name: the vessel of that case}: intact, each thruster failed, each derated."""
    out = {INTACT: vessel}
    out.update({f"{t} failed": with_capacity(vessel, {t: 0.0}) for t in vessel.thruster_names})
    out.update({f"{t} at {DERATE_FACTOR:g}": with_capacity(vessel, {t: DERATE_FACTOR}) for t in vessel.thruster_names})
    return out


def case_name(vessel: Vessel, typed: str) -> str:
    """The case a user means: "intact", "tunnel", "tunnel failed", "tunnel_failed", "tunnel at 0.5"
    or "tunnel_at_0.5" (a thruster's name alone: it failed). ValueError naming the valid cases."""
    words = typed.strip().replace("_at_", " at ").split()
    if len(words) == 1 and words[0].endswith("_failed"):
        words = [words[0][: -len("_failed")], "failed"]
    if len(words) == 1 and words[0] in vessel.thruster_names:
        words.append("failed")
    name = " ".join(words)
    if name not in cases(vessel):
        valid = ", ".join(repr(c) for c in cases(vessel))
        raise ValueError(f"unknown case {typed!r} for {vessel.name}: give one of {valid} (or a thruster's name)")
    return name


def hulls_of(vessel: Vessel) -> Vessel:
    """The vessel with each thruster's region replaced by its convex hull (one piece)."""
    return replace(vessel, thrusters=tuple(replace(t, regions=(convex_hull(t.regions),)) for t in vessel.thrusters))


def failure_cases(vessel: Vessel) -> list[str]:
    return [f"{t} failed" for t in vessel.thruster_names]


@dataclass(frozen=True)
class RosePoint:
    case: str
    beta_deg: float  # force: the thrust's direction off the bow; current: where it comes from
    force_n: float  # lambda*: the largest thrust in that direction, exactly attainable (N)
    combination: tuple[int, ...]  # the pieces (per thruster) that reach it
    current_m_s: float | None  # the first current speed not held (m/s); None if not computed
    # The same with each region replaced by its convex hull: what setpoints that switch pieces from
    # one step to the next reach on average (an allocator may; a real propeller should not).
    current_switching_m_s: float | None = None


def moment_per_n(beta_rad: float, lever_m: float) -> float:
    """The yaw moment per unit force of a force at ``beta_rad`` off the bow applied ``lever_m``
    ahead of the origin (Nm per N): N = lever Y."""
    return lever_m * math.sin(beta_rad)


def rose(
    vessel: Vessel,
    directions: int = 36,
    lever_m: float = 0.0,
    currents: bool = True,
    names: list[str] | None = None,
) -> list[RosePoint]:
    """Every case's (or ``names``') capability at ``directions`` directions from the bow."""
    hull = HullModel(vessel.rigid_body)
    points = []
    for name, case in cases(vessel).items():
        if names is not None and name not in names:
            continue
        force, relaxed = ForceCapability(case), ForceCapability(hulls_of(case))
        hint = None
        for beta in np.radians(np.arange(directions) * 360.0 / directions):
            found = force.capability(direction(beta, moment_per_n(beta, lever_m)), hint)
            hint = found.combination
            current = switching = None
            if currents:
                current = current_capability(force, hull, float(beta)).speed_m_s
                switching = current_capability(relaxed, hull, float(beta)).speed_m_s
            points.append(RosePoint(name, float(np.degrees(beta)), found.lam, found.combination, current, switching))
    return points


def worst_failure(points: list[RosePoint], failures: list[str]) -> list[RosePoint]:
    """Per direction the single failure that leaves the least (force; current where computed)."""
    out = []
    for beta in sorted({p.beta_deg for p in points}):
        here = [p for p in points if p.beta_deg == beta and p.case in failures]
        if not here:
            continue
        weakest = min(here, key=lambda p: p.force_n)
        speeds = [p.current_m_s for p in here if p.current_m_s is not None]
        switching = [p.current_switching_m_s for p in here if p.current_switching_m_s is not None]
        out.append(
            RosePoint(
                WORST,
                beta,
                weakest.force_n,
                weakest.combination,
                min(speeds) if speeds else None,
                min(switching) if switching else None,
            )
        )
    return out


def _off_bow_deg(beta_deg: float) -> float:
    return abs((beta_deg + 180.0) % 360.0 - 180.0)


def summary(points: list[RosePoint]) -> dict[str, dict[str, float | None]]:
    """Per case: the least force and current within +/- BOW_SECTOR_DEG of the bow and over 360 deg,
    and where the least current is."""
    out: dict[str, dict[str, float | None]] = {}
    for name in dict.fromkeys(p.case for p in points):
        mine = [p for p in points if p.case == name]
        bow = [p for p in mine if _off_bow_deg(p.beta_deg) <= BOW_SECTOR_DEG + 1e-9]
        row: dict[str, float | None] = {
            "force_min_bow_n": min(p.force_n for p in bow),
            "force_min_n": min(p.force_n for p in mine),
        }
        speeds = [p for p in mine if p.current_m_s is not None]
        if speeds:
            weakest = min(speeds, key=lambda p: p.current_m_s)
            row["current_min_bow_m_s"] = min(p.current_m_s for p in bow if p.current_m_s is not None)
            row["current_min_m_s"] = weakest.current_m_s
            row["current_min_from_deg"] = weakest.beta_deg
            row["current_switching_min_m_s"] = min(p.current_switching_m_s for p in speeds)
        out[name] = row
    return out


def as_rows(points: list[RosePoint]) -> list[dict]:
    """Plain rows for CSV and JSON (the combination as 1-based piece numbers, "1-2-1")."""
    rows = []
    for p in points:
        row = asdict(p)
        row["combination"] = "-".join(str(k + 1) for k in p.combination)
        rows.append(row)
    return rows
