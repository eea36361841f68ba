"""A scenario's ``sea``: wind, waves and current as they are known, at full scale, to marine_sim's parameters.

    sea:                                    # full scale; Froude-scaled to the vessel's ``scale``
      wind: {speed: 7.9, direction: 90.0, gust: npd, seed: 1}       # m/s 1-hour mean at 10 m; deg from
      waves: {hs: 1.3, tp: 6.5, gamma: 3.3, direction: 90.0, seed: 2}  # m, s; deg from; drift:
                                                                      # newman (default) or mean
      current: {speed: 0.75, direction: 90.0}                       # m/s; deg from; or type: ramp
                                                                      # with ramp_start, ramp_duration (s)
      ramp: 300.0                 # s: wind, waves and a constant current build from nothing over it

Every direction here is where the wind, the waves or the water come from,
in degrees from north, clockwise (as DNV-ST-0111 gives an environment):
co-linear when all three are the same. marine_sim takes the wind and the
waves at full scale and scales them itself (``marine_sim/sea.py``); the
current becomes its model-scale current (speed / sqrt(lambda), times /
sqrt(lambda), direction the one it flows toward, in rad), here. The scaling
rules are ``marine_common/froude.py``'s.
"""

from __future__ import annotations

import math
from typing import Any

from marine_common.frames import wrap_angle
from marine_common.froude import FroudeScale

WIND_KEYS = {"speed": "wind_speed", "direction": "wind_direction", "gust": "wind_gust", "seed": "wind_seed"}
WAVE_KEYS = {
    "hs": "waves_hs",
    "tp": "waves_tp",
    "gamma": "waves_gamma",
    "direction": "waves_direction",
    "seed": "waves_seed",
    "drift": "waves_drift",
}
CURRENT_KEYS = ("type", "speed", "direction", "ramp_start", "ramp_duration")
CURRENT_KINDS = ("constant", "ramp")
PARTS = ("wind", "waves", "current", "ramp")


class SeaError(ValueError):
    """The ``sea`` block is wrong; the message names the key."""


def _mapping(sea: dict, part: str, keys, needed: tuple[str, ...]) -> dict | None:
    given = sea.get(part)
    if given is None:
        return None
    if not isinstance(given, dict) or any(k not in given for k in needed):
        raise SeaError(f"sea.{part}: a mapping with {', '.join(needed)} (keys: {', '.join(keys)})")
    unknown = sorted(set(given) - set(keys))
    if unknown:
        raise SeaError(f"sea.{part}: unknown key(s) {unknown} (keys: {', '.join(keys)})")
    return given


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SeaError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def sea_parameters(sea: Any, scale: float) -> dict[str, Any]:
    """marine_sim's parameters of a scenario's ``sea`` block, for a vessel at Froude ``scale``."""
    if not isinstance(sea, dict):
        raise SeaError(f"sea: a mapping with any of {', '.join(PARTS)}")
    unknown = sorted(set(sea) - set(PARTS))
    if unknown:
        raise SeaError(f"sea: unknown part(s) {unknown} ({', '.join(PARTS)})")
    out: dict[str, Any] = {}
    if (wind := _mapping(sea, "wind", WIND_KEYS, ("speed", "direction"))) is not None:
        out.update({WIND_KEYS[k]: v for k, v in wind.items()})
    if (waves := _mapping(sea, "waves", WAVE_KEYS, ("hs", "tp", "direction"))) is not None:
        out.update({WAVE_KEYS[k]: v for k, v in waves.items()})
    froude = FroudeScale(scale)
    if (current := _mapping(sea, "current", CURRENT_KEYS, ("speed", "direction"))) is not None:
        out.update(_current(current, froude))
    if "ramp" in sea:
        ramp = _number(sea["ramp"], "sea.ramp")
        if ramp < 0.0:
            raise SeaError(f"sea.ramp: expected >= 0 s, got {ramp}")
        out["sea_ramp_duration"] = froude.time_s(ramp)
        if out.get("current") == "constant" and ramp > 0.0:  # the current rises with the rest
            out.update(current="ramp", current_ramp_start=0.0, current_ramp_duration=froude.time_s(ramp))
    return out


def _current(current: dict, froude: FroudeScale) -> dict[str, Any]:
    """marine_sim's model-scale current of a full-scale ``sea.current``."""
    kind = current.get("type", "constant")
    if kind not in CURRENT_KINDS:
        raise SeaError(f"sea.current.type: {', '.join(CURRENT_KINDS)}, got {kind!r}")
    speed = _number(current["speed"], "sea.current.speed")
    if speed < 0.0:
        raise SeaError(f"sea.current.speed: expected >= 0 m/s, got {speed}")
    coming_from = _number(current["direction"], "sea.current.direction")
    out: dict[str, Any] = {
        "current": kind,
        "current_speed": froude.speed_m_s(speed),
        "current_direction": wrap_angle(math.radians(coming_from) + math.pi),  # toward
    }
    for key in ("ramp_start", "ramp_duration"):
        if key in current:
            if kind != "ramp":
                raise SeaError(f"sea.current.{key}: only for type ramp")
            out[f"current_{key}"] = froude.time_s(_number(current[key], f"sea.current.{key}"))
    return out
