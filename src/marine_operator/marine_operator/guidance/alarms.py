"""Alarms raised and cleared against operational limits, with sim times.

Each watched quantity has a warning and an alarm level. A level is raised
when the value reaches it and cleared when the value falls below
``CLEAR_RATIO`` of it, so that a value hovering at a limit does not raise it
over and over. An alarm another part has already decided (the consequence
analysis's) is held as it says (``AlarmBoard.hold``).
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
    below: bool = False  # raised for a value below its limit (a margin), not above

    @property
    def active(self) -> bool:
        return math.isnan(self.cleared_s)

    def describe(self) -> str:
        what = "alarm" if self.level == ALARM else "warning"
        end = "active" if self.active else f"cleared at {self.cleared_s:.2f} s"
        relation = "<" if self.below else ">="
        return f"{self.name} {what} at {self.raised_s:.2f} s ({self.value:.4g} {relation} {self.limit:.4g}), {end}"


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

    def hold(
        self, t_s: float, name: str, level: int, on: bool, value: float, limit: float, below: bool = False
    ) -> list[Alarm]:
        """The alarm ``name`` at ``level`` raised or cleared at ``t_s`` (s) as ``on`` says."""
        key = (name, level)
        current = self._active.get(key)
        if on and current is None:
            current = self._active[key] = Alarm(name, level, t_s, value, limit, below=below)
            self.history.append(current)
            return [current]
        if not on and current is not None:
            current.cleared_s = t_s
            del self._active[key]
            return [current]
        return []

    @property
    def active(self) -> list[Alarm]:
        return list(self._active.values())

    def state(self) -> int:
        """0 green (nothing active), 1 amber (a warning), 2 red (an alarm)."""
        return max((a.level for a in self._active.values()), default=0)
