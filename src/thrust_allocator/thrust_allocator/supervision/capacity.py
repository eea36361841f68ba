"""The thrusters the allocator may use: announced failures and deratings, at given sim times.

Events ``"T THRUSTER failed|derated FACTOR|ok; ..."`` (``marine_common.timed_events``)
set each thruster's capacity factor (0 failed, in (0, 1) derated, 1 whole);
the allocator is then rebuilt on the vessel that leaves
(``marine_common.thruster_health.with_capacity``): the QPs of the next step
are formed without a failed thruster and with a derated one's region scaled.
"""

from __future__ import annotations

import numpy as np

from marine_common.thruster_health import with_capacity
from marine_common.timed_events import EventSchedule, TimedEvent, parse_events
from marine_common.vessel import Vessel

# Action -> number of arguments.
CAPACITY_ACTIONS = {"failed": 0, "derated": 1, "ok": 0}


def _factor(event: TimedEvent) -> float:
    if event.action == "failed":
        return 0.0
    if event.action == "ok":
        return 1.0
    (factor,) = event.args
    if not 0.0 < factor < 1.0:
        raise ValueError(f"event '{event}': derated needs a factor in (0, 1), got {factor:g}")
    return factor


class CapacitySchedule:
    """Capacity factors of a vessel's thrusters over time, from announced events."""

    def __init__(self, vessel: Vessel, text: str = "") -> None:
        self.base = vessel
        self.factors: dict[str, float] = {}  # thruster -> factor, whole ones left out
        self._schedule = EventSchedule()
        self.replace(text)

    def replace(self, text: str) -> None:
        """New pending events (those not yet applied are dropped). Raises ValueError with the reason."""
        events = parse_events(text, CAPACITY_ACTIONS, self.base.thruster_names)
        for event in events:
            _factor(event)
        self._schedule = EventSchedule(events)

    def apply_due(self, t_s: float) -> list[TimedEvent]:
        """Take the events due at ``t_s`` (s) into the factors; returns them (empty: nothing changed)."""
        due = self._schedule.due(t_s)
        for event in due:
            self._take(event)
        return due

    def _take(self, event: TimedEvent) -> None:
        factor = _factor(event)
        if factor == 1.0:
            self.factors.pop(event.thruster, None)
        else:
            self.factors[event.thruster] = factor

    def announce(self, t_s: float, thruster: str) -> None:
        """``thruster`` failed from ``t_s`` on, beside the events set (a consequence analysis's
        announced failure); ValueError for an unknown thruster."""
        if thruster not in self.base.thruster_names:
            raise ValueError(f"unknown thruster {thruster!r} ({', '.join(self.base.thruster_names)})")
        self._schedule.add(TimedEvent(t_s, thruster, "failed"))

    def set_state(self, thruster: str, state: str, factor: float = 0.0) -> None:
        """Set ``thruster`` failed, derated by ``factor`` or ok now (a detected fault, a service
        call), whatever the events say. Raises ValueError with the reason."""
        if thruster not in self.base.thruster_names:
            raise ValueError(f"unknown thruster {thruster!r} ({', '.join(self.base.thruster_names)})")
        if state not in CAPACITY_ACTIONS:
            raise ValueError(f"state must be one of {', '.join(CAPACITY_ACTIONS)}, got {state!r}")
        self._take(TimedEvent(0.0, thruster, state, (factor,) if state == "derated" else ()))

    @property
    def degraded(self) -> bool:
        """Some thruster is failed or derated."""
        return bool(self.factors)

    def vessel(self) -> Vessel:
        """The vessel as the allocator may use it now."""
        return with_capacity(self.base, self.factors)


# Weights that make the allocation QP a distance problem: a slack costs 1e6 per N^2, a thrust 1e-6.
_DISTANCE_P, _DISTANCE_Q = 1e-6, 1e6


def unattainable_part(vessel: Vessel, taus: np.ndarray, distance_solver: str = "daqp") -> np.ndarray:
    """For each tau (k, 3) [X, Y, N] (N, N, Nm), the slack norm S left when the allocation QP
    (paper eq. (38)) is weighted to meet tau at almost any thrust: about 0 where the regions can
    give tau, else how far tau lies outside what they give (k,). ``distance_solver`` solves those
    QPs (DAQP: exact)."""
    from thrust_allocator.allocator import ThrustAllocator
    from thrust_allocator.qp.problem import AllocationWeights

    h = len(vessel.thrusters)
    weights = AllocationWeights(np.full(2 * h, _DISTANCE_P), np.full(3, _DISTANCE_Q), 0.0)
    allocator = ThrustAllocator(vessel, weights, distance_solver)
    return np.array([float(np.linalg.norm(allocator.allocate(np.asarray(tau, dtype=float)).slack)) for tau in taus])
