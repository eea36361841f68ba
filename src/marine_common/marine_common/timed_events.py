"""Thruster events at given sim times: ``"T THRUSTER ACTION [ARG ...]"``, taken when time reaches T.

The plant's faults and the allocator's announced thruster states are both
ROS string parameters of such events separated by ``;`` (the orchestrator
writes them from a scenario's ``events`` list), so that a lockstep run
applies each at the same step every time. An event whose time has passed
when it is set applies at the next step: that is how a fault is injected
into a running graph (``ros2 param set /marine_sim fault_events "0 tunnel stuck_zero"``).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from marine_common.finite import all_finite

# An event at T is due at the step whose time is T to within this (s): sim times are sums of dt.
DUE_TOLERANCE_S = 1e-9


@dataclass(frozen=True)
class TimedEvent:
    t_s: float
    thruster: str
    action: str
    args: tuple[float, ...] = ()

    def __str__(self) -> str:
        return " ".join([f"{self.t_s:g}", self.thruster, self.action, *(f"{a:g}" for a in self.args)])


def parse_event(text: str, actions: Mapping[str, int]) -> TimedEvent:
    """One ``"T THRUSTER ACTION [ARG ...]"``; ``actions`` maps each allowed action to its argument count.

    Raises ValueError with the reason.
    """
    words = text.split()
    if len(words) < 3:
        raise ValueError(f"event {text!r}: expected 'T THRUSTER ACTION [ARG ...]'")
    try:
        values = [float(w) for w in (words[0], *words[3:])]
    except ValueError:
        raise ValueError(f"event {text!r}: time and arguments must be numbers") from None
    if not all_finite(values) or values[0] < 0.0:
        raise ValueError(f"event {text!r}: time must be finite and >= 0, arguments finite")
    action = words[2]
    if action not in actions:
        raise ValueError(f"event {text!r}: action must be one of {', '.join(actions)}")
    if len(values) - 1 != actions[action]:
        raise ValueError(f"event {text!r}: {action} takes {actions[action]} argument(s), got {len(values) - 1}")
    return TimedEvent(values[0], words[1], action, tuple(values[1:]))


def parse_events(text: str, actions: Mapping[str, int], thrusters: Iterable[str]) -> list[TimedEvent]:
    """The ``;``-separated events of ``text`` (empty: none), each naming one of ``thrusters``.

    Raises ValueError with the reason.
    """
    names = tuple(thrusters)
    events = [parse_event(part, actions) for part in text.split(";") if part.strip()]
    for event in events:
        if event.thruster not in names:
            raise ValueError(f"event '{event}': unknown thruster {event.thruster!r} ({', '.join(names)})")
    return events


class EventSchedule:
    """Events in time order; :meth:`due` hands out those whose time has come, each once."""

    def __init__(self, events: Iterable[TimedEvent] = ()) -> None:
        self._pending = sorted(events, key=lambda e: e.t_s)

    def due(self, t_s: float) -> list[TimedEvent]:
        """The events with time <= ``t_s`` (s) not handed out before, in time order."""
        count = 0
        while count < len(self._pending) and self._pending[count].t_s <= t_s + DUE_TOLERANCE_S:
            count += 1
        due, self._pending = self._pending[:count], self._pending[count:]
        return due

    def add(self, event: TimedEvent) -> None:
        """One more event, in its time order (after those of the same time)."""
        at = sum(1 for e in self._pending if e.t_s <= event.t_s)
        self._pending.insert(at, event)

    @property
    def pending(self) -> tuple[TimedEvent, ...]:
        return tuple(self._pending)
