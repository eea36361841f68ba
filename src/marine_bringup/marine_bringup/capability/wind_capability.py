"""Capability in wind speed: the largest full-scale mean wind the vessel holds at rest, with the waves
and the current of that wind (DNV-ST-0111's relations), all three co-linear.

DNV-ST-0111 (December 2021), Table 2-1, ties to each Beaufort number (the DP
capability number) the upper mean wind speed at 10 m, Hs, Tp and the current.
Between two rows the sea is interpolated linearly in the wind speed (the
standard gives rows only; a capability in m/s needs the values between). At
a full-scale wind U from beta off the bow (positive to starboard), heading
north, the thrust that holds the model at rest is

    tau = -(wind load) - (mean wave drift) + (the current's load)

at model scale: the wind by Blendermann's coefficients over the vessel
file's areas (``marine_common/wind_load.py``), the drift by Faltinsen's
short-wave formula over its waterline with the mean D Hs^2 / 8
(``marine_common/wave_drift.py``), the current through the plant's own hull
model (``current_capability.current_load``); each environment Froude-scaled
from full scale (``marine_common/froude.py``). The capability is the first U
at which tau leaves what the thrusters produce exactly (the capability LP),
bracketed by a scan and bisected, as the current capability is.

Differences from DNV-ST-0111 Level 1, stated: the standard's own load
formulas are replaced by the models above (which the plant uses); the
thrusters are the allocator's exact regions, not the standard's nominal
thrust with its loss factors; the load is multiplied by ``dynamic_factor``
(the standard's Level 1 uses 1.25; the default here is 1, the static limit
the graph confirms); wave drift is the short-wave limit, conservative in
long waves; the figures are Froude-scaled back to full scale.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_bringup.capability.current_capability import current_load
from marine_common.force_capability import ForceCapability
from marine_common.froude import FroudeScale
from marine_common.vessel import Vessel
from marine_sim.dynamics import HullModel

# DNV-ST-0111 (December 2021) Table 2-1: Beaufort number, mean wind speed at 10 m (m/s, the row's
# upper limit), Hs (m), Tp (s), current (m/s). Beaufort 0 has no waves (Tp not given).
TABLE_2_1 = (
    (0, 0.0, 0.0, math.nan, 0.0),
    (1, 1.5, 0.1, 3.5, 0.25),
    (2, 3.4, 0.4, 4.5, 0.50),
    (3, 5.4, 0.8, 5.5, 0.75),
    (4, 7.9, 1.3, 6.5, 0.75),
    (5, 10.7, 2.1, 7.5, 0.75),
    (6, 13.8, 3.1, 8.5, 0.75),
    (7, 17.1, 4.2, 9.0, 0.75),
    (8, 20.7, 5.7, 10.0, 0.75),
    (9, 24.4, 7.4, 10.5, 0.75),
    (10, 28.4, 9.5, 11.5, 0.75),
    (11, 32.6, 12.1, 12.0, 0.75),
)
MAX_WIND_M_S = TABLE_2_1[-1][1]
SPEED_TOL_M_S = 0.01  # full scale
SCAN_STEP_M_S = 0.5  # full scale


@dataclass(frozen=True)
class SeaOfWind:
    wind_m_s: float
    hs_m: float
    tp_s: float
    current_m_s: float


def sea_of_wind(wind_m_s: float, beyond_m_s: float = MAX_WIND_M_S) -> SeaOfWind:
    """Table 2-1's sea at a full-scale mean wind (linear between rows). Up to ``beyond_m_s`` past
    Beaufort 11 the last two rows' slopes carry on (a confirmation run above the table); ValueError
    past that."""
    if not (math.isfinite(wind_m_s) and 0.0 <= wind_m_s <= max(beyond_m_s, MAX_WIND_M_S)):
        raise ValueError(f"wind: 0-{MAX_WIND_M_S:g} m/s (DNV-ST-0111 Table 2-1), got {wind_m_s}")
    winds = [row[1] for row in TABLE_2_1]

    def along(column: int, first: int = 0) -> float:
        rows = TABLE_2_1[first:]
        if wind_m_s <= MAX_WIND_M_S:
            return float(np.interp(wind_m_s, winds[first:], [row[column] for row in rows]))
        (_, w0, *a), (_, w1, *b) = TABLE_2_1[-2], TABLE_2_1[-1]
        slope = (b[column - 2] - a[column - 2]) / (w1 - w0)
        return float(b[column - 2] + slope * (wind_m_s - w1))

    return SeaOfWind(wind_m_s, along(2), along(3, first=1), along(4))


def beaufort_of(wind_m_s: float) -> int:
    """The Beaufort number (DP capability number) a wind speed holds: the last row at or below it."""
    return max(row[0] for row in TABLE_2_1 if row[1] <= wind_m_s + 1e-9)


def environment_thrust(vessel: Vessel, hull: HullModel, wind_m_s: float, beta_from_rad: float) -> np.ndarray:
    """The thrust [X, Y, N] (N, N, Nm) that holds the model at rest, heading north, in the full-scale
    wind ``wind_m_s`` and its sea (Table 2-1), all from ``beta_from_rad`` off the bow; shape (3,)."""
    if vessel.wind is None or vessel.waterline is None:
        raise ValueError(f"{vessel.name}: the vessel file needs 'wind' and 'waterline' for a wind capability")
    froude = FroudeScale(vessel.scale)
    sea = sea_of_wind(wind_m_s)
    wind = vessel.wind.load(0.0, np.zeros(3), froude.speed_m_s(wind_m_s), beta_from_rad)
    drift = vessel.waterline.drift_coefficients(beta_from_rad + math.pi) * froude.length_m(sea.hs_m) ** 2 / 8.0
    current = current_load(hull, froude.speed_m_s(sea.current_m_s), beta_from_rad)
    return current - wind - drift


@dataclass(frozen=True)
class WindCapability:
    wind_m_s: float  # full scale: the first mean wind not held (inf: holds Beaufort 11's)
    beaufort: int  # the DP capability number: the last Table 2-1 row held
    thrust_n: tuple[float, float, float]  # model scale, at that wind


def wind_capability(
    force: ForceCapability, vessel: Vessel, hull: HullModel, beta_from_rad: float, dynamic_factor: float = 1.0
) -> WindCapability:
    """The first full-scale wind (to ``SPEED_TOL_M_S``) from ``beta_from_rad`` that ``force``'s
    vessel cannot hold at rest, its load times ``dynamic_factor``."""
    if not (math.isfinite(dynamic_factor) and dynamic_factor >= 1.0):
        raise ValueError(f"dynamic factor: at least 1, got {dynamic_factor}")

    def holds(wind: float) -> bool:
        tau = dynamic_factor * environment_thrust(vessel, hull, wind, beta_from_rad)
        size = float(np.linalg.norm(tau))
        return size == 0.0 or force.capability(tau / size).lam >= size

    held, wind = 0.0, SCAN_STEP_M_S
    while holds(min(wind, MAX_WIND_M_S)):
        held = min(wind, MAX_WIND_M_S)
        if held >= MAX_WIND_M_S:
            tau = environment_thrust(vessel, hull, MAX_WIND_M_S, beta_from_rad)
            return WindCapability(math.inf, TABLE_2_1[-1][0], tuple(float(x) for x in tau))
        wind += SCAN_STEP_M_S
    lost = min(wind, MAX_WIND_M_S)
    while lost - held > SPEED_TOL_M_S:
        middle = 0.5 * (held + lost)
        if holds(middle):
            held = middle
        else:
            lost = middle
    tau = environment_thrust(vessel, hull, lost, beta_from_rad)
    return WindCapability(lost, beaufort_of(held), tuple(float(x) for x in tau))


@dataclass(frozen=True)
class WindPoint:
    case: str
    beta_deg: float  # where the environment comes from, off the bow (positive to starboard)
    wind_m_s: float  # full scale: the first wind not held, or MAX_WIND_M_S when all of Table 2-1 is held
    beaufort: int  # the DP capability number
    beyond: bool  # held the whole table (Beaufort 11)


def wind_rose(vessel: Vessel, directions: int, names: list[str], dynamic_factor: float = 1.0) -> list[WindPoint]:
    """The capability in wind speed of each case of ``names`` (``rose.cases``) at ``directions``
    directions evenly around the vessel."""
    from marine_bringup.capability.rose import cases

    hull = HullModel(vessel.rigid_body)
    points = []
    by_case = cases(vessel)
    for name in names:
        force = ForceCapability(by_case[name])
        for k in range(directions):
            beta = 360.0 * k / directions
            found = wind_capability(force, vessel, hull, math.radians(beta), dynamic_factor)
            beyond = not math.isfinite(found.wind_m_s)
            points.append(WindPoint(name, beta, MAX_WIND_M_S if beyond else found.wind_m_s, found.beaufort, beyond))
    return points


def wind_summary(points: list[WindPoint]) -> dict[str, dict[str, float]]:
    """Per case: the least wind held within +/-30 deg of the bow and over 360 deg, with its direction,
    and the DP capability numbers of both (DNV-ST-0111's A and B, or C and D after a failure)."""
    out: dict[str, dict[str, float]] = {}
    for case in dict.fromkeys(p.case for p in points):
        mine = [p for p in points if p.case == case]
        bow = [p for p in mine if min(p.beta_deg, 360.0 - p.beta_deg) <= 30.0]
        least, least_bow = min(mine, key=lambda p: p.wind_m_s), min(bow, key=lambda p: p.wind_m_s)
        out[case] = {
            "wind_min_bow_m_s": least_bow.wind_m_s,
            "beaufort_bow": least_bow.beaufort,
            "wind_min_m_s": least.wind_m_s,
            "wind_min_from_deg": least.beta_deg,
            "beaufort_min": least.beaufort,
        }
    return out
