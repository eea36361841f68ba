"""What the allocator node does with its inputs, without ROS: commands, time, capacity and faults.

It owns the allocator, the thruster capacity in force (announced events and
service calls, ``capacity.py``), fault detection (``fault_detection.py``)
with the forces sent for each step, and the pairing of each /tau with its
/clock tick (``command_stamps.py``). The node translates messages into the
calls below and publishes what they return:

* ``take_tau`` / ``take_clock`` / ``clock_wait_over``: the command to answer
  now and the sim time it answers, or nothing while it waits for its tick;
* ``answer``: the capacity events due first (a reconfiguration), then the
  allocation (a non-finite tau repeats the previous setpoints);
* ``take_applied``: the plant's applied wrench against the forces sent for
  that step; a thruster that did not deliver is taken out;
* ``set_state``: a service's failed, derated or ok;
* ``apply``: a new parameter set as one change, or refused with nothing changed.

A reconfiguration rebuilds the allocator for the capacity in force and
carries its state (previous solution, actual forces) across.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from marine_common.configs import from_mapping
from marine_common.finite import all_finite
from marine_common.notices import Notices, RejectedInputError
from marine_common.thruster_health import attainable_box, in_use
from marine_common.vessel import Vessel, load_vessel_file
from thrust_allocator.allocator import (
    STATUS_FALLBACK_PREVIOUS,
    STATUS_FALLBACK_PROJECTED,
    STATUS_SUBOPTIMAL,
    AllocationResult,
    ThrustAllocator,
    build_allocator,
)
from thrust_allocator.capacity import CapacitySchedule
from thrust_allocator.command_stamps import CommandStamps
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.fault_detection import FaultDetector

Command = tuple[np.ndarray, bool]  # (tau (3,) [N, N, Nm], finite)


@dataclass(frozen=True)
class Capacity:
    """What the allocator may use from sim time ``t_ns`` on (/allocation_capacity)."""

    t_ns: int
    in_use: tuple[str, ...]  # thrusters in use, vessel order
    degraded: bool  # some thruster failed or derated
    lower: np.ndarray  # (3,) attainable box [X, Y, N] (N, N, Nm)
    upper: np.ndarray
    why: str = ""  # what changed it ("" at start)
    combinations: int = 0  # region combinations of the allocator for it


def status_notices(result: AllocationResult) -> Notices:
    """The /diagnostics events of a step that was not plainly optimal."""
    events: list[tuple[str, str | None]] = []
    if result.status in (STATUS_FALLBACK_PREVIOUS, STATUS_FALLBACK_PROJECTED):
        events.append(("solver_fallbacks", f"allocation fallback: {result.status_text}"))
    elif result.status == STATUS_SUBOPTIMAL:
        events.append(("suboptimal_allocations", f"allocation not proven optimal: {result.status_text}"))
    if result.robust_solves:
        events.append(("robust_resolves", None))
    return Notices(events=events)


class AllocationLoop:
    def __init__(self, p: dict[str, Any]) -> None:
        """From the node's parameter values (raises VesselError or ValueError with a reason)."""
        self.params = dict(p)
        self.vessel = load_vessel_file(p["vessel_file"])
        self.capacity = CapacitySchedule(self.vessel, p["thruster_events"])
        self.allocator = self._build(self.vessel, p)
        self.detector = (
            FaultDetector(self.vessel, p["fault_detection_threshold"], p["fault_detection_steps"])
            if p["fault_detection"]
            else None
        )
        self._sent: dict[int, np.ndarray] = {}  # stamp (ns) -> pairs U (h, 2) sent, awaiting the applied wrench
        self._stamps: CommandStamps[Command] = CommandStamps()
        # Sim time as the last /clock says: its first message (t = 0) changes no time, and a command
        # that overtakes a tick waits for that tick, the first included (command_stamps.py).
        self.clock_ns: int | None = None
        self.capacity_in_force = self._capacity(self.capacity.vessel(), 0, "")

    @staticmethod
    def _build(vessel: Vessel, p: dict[str, Any]) -> ThrustAllocator:
        return build_allocator(from_mapping(AllocatorConfig, p), vessel)

    @property
    def sim_time_ns(self) -> int:
        """Sim time (ns) of the last /clock; zero before any (where sim time starts)."""
        return self.clock_ns if self.clock_ns is not None else 0

    def apply(self, p: dict[str, Any]) -> None:
        """The new parameter values ``p`` as one change (ValueError with the reason: nothing changed)."""
        allocator = self._build(self.capacity.vessel(), p)
        if p["thruster_events"] != self.params["thruster_events"]:
            self.capacity.replace(p["thruster_events"])
        allocator.take_state(self.allocator)
        self.allocator, self.params = allocator, dict(p)

    def take_tau(self, tau: np.ndarray) -> tuple[Command, int | None]:
        """(the command, the sim time it answers now, or None: it waits for its tick)."""
        command = (tau, all_finite(tau))
        return command, self._stamps.on_command(command, self.sim_time_ns)

    def take_clock(self, t_ns: int) -> tuple[Command, int] | None:
        """A /clock tick; the held command it releases, with the time it answers."""
        self.clock_ns = t_ns
        return self._stamps.on_tick(t_ns)

    def clock_wait_over(self) -> tuple[Command, int] | None:
        """The wait for a tick ran out: the held command, answered at the current sim time."""
        return self._stamps.release(self.sim_time_ns)

    def answer(self, command: Command, now_ns: int) -> tuple[AllocationResult, Capacity | None]:
        """The allocation answering ``command`` at ``now_ns``, after the capacity events due then
        (the new capacity when some came due)."""
        due = self.capacity.apply_due(now_ns / 1e9)
        changed = self._reconfigure(now_ns, "; ".join(str(e) for e in due)) if due else None
        tau, finite = command
        result = self.allocator.allocate(tau) if finite else self.allocator.hold(np.zeros(3))
        if self.detector is not None:  # what the thrusters give over the step, as the allocator predicts it
            self._sent[now_ns] = (result.u if result.delivered is None else result.delivered).copy()
        return result, changed

    def take_applied(self, stamp_ns: int, applied: np.ndarray) -> Capacity | None:
        """The wrench the plant applied over the step at ``stamp_ns`` against the forces sent for it;
        the new capacity when a thruster is taken out. Raises RejectedInputError for a non-finite one."""
        u = self._sent.pop(stamp_ns, None)
        for old in [s for s in self._sent if s < stamp_ns]:  # steps whose wrench will not come
            del self._sent[old]
        if u is None or self.detector is None:
            return None
        if not all_finite(applied):
            raise RejectedInputError("non-finite wrench")
        name = self.detector.observe(u, applied)
        if name is None or name in self.capacity.factors:
            return None
        self.capacity.set_state(name, "failed")
        why = f"thruster {name} did not deliver its command on {self.detector.steps} steps in a row: taken out"
        return self._reconfigure(stamp_ns, why)

    def set_state(self, thruster: str, state: str, factor: float) -> Capacity:
        """A thruster failed, derated (``factor``) or ok from now on (ValueError: refused)."""
        self.capacity.set_state(thruster, state, factor)
        detail = f" {factor:g}" if state == "derated" else ""
        return self._reconfigure(self.sim_time_ns, f"{thruster} {state}{detail}")

    def _reconfigure(self, t_ns: int, why: str) -> Capacity:
        vessel = self.capacity.vessel()
        allocator = self._build(vessel, self.params)
        allocator.take_state(self.allocator)
        self.allocator = allocator
        self.capacity_in_force = self._capacity(vessel, t_ns, why)
        return self.capacity_in_force

    def _capacity(self, vessel: Vessel, t_ns: int, why: str) -> Capacity:
        """The capacity of ``vessel`` (the one in force) from ``t_ns`` on."""
        lower, upper = attainable_box(vessel)
        return Capacity(
            t_ns, tuple(in_use(vessel)), self.capacity.degraded, lower, upper, why, len(self.allocator.combinations)
        )
