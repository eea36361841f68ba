"""Alarms raised and cleared against operational limits, with sim times.

Each watched quantity has a warning and an alarm level. A level is raised
when the value reaches it and cleared when the value falls below
``CLEAR_RATIO`` of it, so that a value hovering at a limit does not raise it
over and over.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

WARNING, ALARM = 1, 2
CLEAR_RATIO = 0.95


@dataclass
class Alarm:
    name: str  # "position", "heading", "thrust_load <thruster>"
    level: int  # WARNING or ALARM
    raised_s: float
    value: float  # the value when raised
    limit: float
    cleared_s: float = math.nan  # NaN while active

    @property
    def active(self) -> bool:
        return math.isnan(self.cleared_s)

    def describe(self) -> str:
        what = "alarm" if self.level == ALARM else "warning"
        end = "active" if self.active else f"cleared at {self.cleared_s:.2f} s"
        return f"{self.name} {what} at {self.raised_s:.2f} s ({self.value:.4g} >= {self.limit:.4g}), {end}"


class AlarmBoard:
    def __init__(self) -> None:
        self._active: dict[tuple[str, int], Alarm] = {}
        self.history: list[Alarm] = []  # every alarm raised, in order

    def check(self, t_s: float, name: str, value: float, warning: float, alarm: float) -> list[Alarm]:
        """The alarms of ``name`` raised or cleared at ``t_s`` (s) for ``value``."""
        changed = []
        for level, limit in ((WARNING, warning), (ALARM, alarm)):
            key = (name, level)
            current = self._active.get(key)
            if current is None and value >= limit:
                current = self._active[key] = Alarm(name, level, t_s, value, limit)
                self.history.append(current)
                changed.append(current)
            elif current is not None and value < CLEAR_RATIO * limit:
                current.cleared_s = t_s
                del self._active[key]
                changed.append(current)
        return changed

    @property
    def active(self) -> list[Alarm]:
        return list(self._active.values())

    def state(self) -> int:
        """0 green (nothing active), 1 amber (a warning), 2 red (an alarm)."""
        return max((a.level for a in self._active.values()), default=0)
