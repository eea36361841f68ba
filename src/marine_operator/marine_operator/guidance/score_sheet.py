"""An exercise's score sheet: how long the ship was in green, amber and red, its largest deviations,
how long a thruster was above each load limit, and every alarm with its times."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import asdict, dataclass

from marine_operator.guidance.alarms import Alarm
from marine_operator.guidance.guidance import GuidanceFrame
from marine_operator.guidance.limits import OperationalLimits

SHOWN_ALARMS = 12  # a summary lists this many alarms; metrics.json has them all


@dataclass
class ScoreSheet:
    duration_s: float
    green_s: float
    amber_s: float
    red_s: float
    max_position_deviation_m: float
    max_heading_deviation_deg: float
    thrust_load_above_warning_s: float
    thrust_load_above_alarm_s: float
    alarms: list[str]
    limits: dict[str, float]

    def as_dict(self) -> dict:
        return asdict(self)

    def lines(self) -> list[str]:
        d = self.duration_s or 1.0
        out = [
            f"time in green {self.green_s:.2f} s ({100 * self.green_s / d:.1f} %), amber {self.amber_s:.2f} s, "
            f"red {self.red_s:.2f} s",
            f"largest position deviation {1e3 * self.max_position_deviation_m:.2f} mm, "
            f"heading {self.max_heading_deviation_deg:.3f} deg",
            f"thrust load above warning {self.thrust_load_above_warning_s:.2f} s, "
            f"above alarm {self.thrust_load_above_alarm_s:.2f} s",
        ]
        if not self.alarms:
            return [*out, "no alarm"]
        shown = [f"  {a}" for a in self.alarms[:SHOWN_ALARMS]]
        more = len(self.alarms) - SHOWN_ALARMS
        return (
            out
            + [f"{len(self.alarms)} alarm(s):"]
            + shown
            + ([f"  ... and {more} more (metrics.json)"] if more > 0 else [])
        )


def score(frames: Iterable[GuidanceFrame], dt_s: float, limits: OperationalLimits, history: list[Alarm]) -> ScoreSheet:
    """The sheet of ``frames`` taken every ``dt_s`` seconds (each counts for dt_s)."""
    counts = [0, 0, 0]
    n = warn = alarm = 0
    max_pos = max_heading = 0.0
    for f in frames:
        n += 1
        counts[f.state] += 1
        max_pos = max(max_pos, f.position_deviation_m)
        max_heading = max(max_heading, abs(f.heading_deviation_deg))
        top = float(f.loads.max()) if f.loads.size else 0.0
        warn += top >= limits.thrust_load_warning
        alarm += top >= limits.thrust_load_alarm
    return ScoreSheet(
        n * dt_s,
        counts[0] * dt_s,
        counts[1] * dt_s,
        counts[2] * dt_s,
        max_pos,
        max_heading,
        warn * dt_s,
        alarm * dt_s,
        [a.describe() for a in history],
        asdict(limits),
    )
