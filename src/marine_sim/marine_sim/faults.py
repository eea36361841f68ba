"""Thruster faults the plant applies whatever the setpoints say.

* ``stuck_zero``: no force.
* ``stuck_at FORCE_N ANGLE_DEG``: a fixed force of FORCE_N along ANGLE_DEG (the
  paper's angle convention, as the setpoints' ``angle_deg``).
* ``reduced FACTOR``: the region scaled by FACTOR in (0, 1]; commands are
  clipped to it like any command outside a region.
* ``recover``: the thruster is whole again.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from marine_common.thrust_regions import Region
from marine_common.thruster_geometry import paper_angle_to_direction
from marine_common.thruster_health import scaled_region
from marine_common.timed_events import EventSchedule, TimedEvent, parse_events
from marine_common.vessel import Vessel

# Action -> number of arguments, for marine_common.timed_events.parse_event.
FAULT_ACTIONS = {"stuck_zero": 0, "stuck_at": 2, "reduced": 1, "recover": 0}


@dataclass(frozen=True)
class ThrusterFault:
    """A fault of one thruster: ``fixed_n`` (2,) N is forced when set, else ``regions`` clip the command."""

    kind: str
    fixed_n: np.ndarray | None = None
    regions: tuple[Region, ...] | None = None


def fault_from_event(event: TimedEvent, regions: tuple[Region, ...]) -> ThrusterFault | None:
    """The fault an event sets on a thruster with ``regions`` (None: ``recover``). Raises ValueError."""
    if event.action == "stuck_zero":
        return ThrusterFault("stuck_zero", fixed_n=np.zeros(2))
    if event.action == "stuck_at":
        force_n, angle_deg = event.args
        return ThrusterFault("stuck_at", fixed_n=force_n * paper_angle_to_direction(angle_deg))
    if event.action == "reduced":
        (factor,) = event.args
        if not 0.0 < factor <= 1.0:
            raise ValueError(f"event '{event}': reduced needs a factor in (0, 1], got {factor:g}")
        return ThrusterFault("reduced", regions=tuple(scaled_region(r, factor) for r in regions))
    if event.action == "recover":
        return None
    raise ValueError(f"event '{event}': unknown fault {event.action!r} ({', '.join(FAULT_ACTIONS)})")


class FaultSchedule:
    """The plant's fault events (``"T THRUSTER FAULT [ARGS]; ..."``), applied to the thrusters as time comes."""

    def __init__(self, vessel: Vessel, text: str = "") -> None:
        self._vessel = vessel
        self._index = {n: i for i, n in enumerate(vessel.thruster_names)}
        self._schedule = EventSchedule()
        self.replace(text)

    def replace(self, text: str) -> None:
        """New pending events (those not yet applied are dropped). Raises ValueError with the reason."""
        events = parse_events(text, FAULT_ACTIONS, self._vessel.thruster_names)
        for event in events:  # every fault checked before any is scheduled
            fault_from_event(event, self._vessel.thrusters[self._index[event.thruster]].regions)
        self._schedule = EventSchedule(events)

    def apply_due(self, set_fault: Callable[[int, ThrusterFault | None], None], t_s: float) -> list[TimedEvent]:
        """Apply the events due at ``t_s`` (s) with ``set_fault(thruster index, fault or None)`` (the
        plant's ``ThrusterBank.set_fault``); returns them."""
        due = self._schedule.due(t_s)
        for event in due:
            i = self._index[event.thruster]
            set_fault(i, fault_from_event(event, self._vessel.thrusters[i].regions))
        return due

    def inject(self, t_s: float, thruster: str) -> None:
        """A ``stuck_zero`` of ``thruster`` at ``t_s`` beside the events set (a consequence analysis's
        failure); ValueError for an unknown thruster."""
        if thruster not in self._index:
            raise ValueError(f"unknown thruster {thruster!r} ({', '.join(self._index)})")
        self._schedule.add(TimedEvent(t_s, thruster, "stuck_zero"))
