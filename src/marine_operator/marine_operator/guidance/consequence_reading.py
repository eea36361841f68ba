"""What the guidance takes of the online consequence analysis (marine_msgs/ConsequenceAnalysis,
docs/consequence.md): the worst single failure now, in the static and the dynamic check."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

VERDICT = "verdict"  # the analysis's dynamic_state when its dynamic verdicts are in force


@dataclass(frozen=True)
class ConsequenceReading:
    t_s: float  # the analysis's stamp (sim s)
    static_worst: str  # the case of the smallest static margin ("" none)
    static_margin: float  # its margin: multiples of the load the thrusters hold after it (nan: no load direction)
    static_alarm_margin: float  # the margin below which the analysis alarms
    static_alarm: bool
    dynamic_worst: str  # the case of the largest predicted position peak ("" no verdict)
    dynamic_peak_position_m: float  # that peak (m); nan: no verdict
    dynamic_alarm: bool


def reading_of(msg: Any, t_s: float) -> ConsequenceReading:
    """The reading of a decoded ConsequenceAnalysis stamped ``t_s`` (s)."""
    worst = {c.name: c for c in msg.cases}
    static = worst.get(msg.static_worst)
    dynamic = worst.get(msg.dynamic_worst) if msg.dynamic_state == VERDICT else None
    return ConsequenceReading(
        t_s,
        msg.static_worst,
        float(static.static_margin) if static is not None else math.nan,
        float(msg.static_alarm_margin),
        bool(msg.static_alarm),
        msg.dynamic_worst if dynamic is not None else "",
        float(dynamic.peak_position_m) if dynamic is not None and dynamic.dynamic_known else math.nan,
        bool(msg.dynamic_alarm),
    )
