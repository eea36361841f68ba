"""What the allocator node does with its inputs, without ROS: commands, time, capacity and faults.

It owns the allocator, the thruster capacity in force (announced events and
service calls, ``capacity.py``), fault detection (``fault_detection.py``)
with the forces sent for each step, and the pairing of each /tau with its
/clock tick (``command_stamps.py``). The node translates messages into the
calls below and publishes what they return:

* ``take_tau`` / ``take_clock`` / ``clock_wait_over``: the command to answer
  now and the sim time it answers, or nothing while it waits for its tick;
* ``take_states``: the thrusters' actual forces the plant measured at the
  start of a step (/thruster_states, stamped t_k);
* ``answer``: the capacity events due first (a reconfiguration), then the
  allocation (a non-finite tau repeats the previous setpoints), planned from
  the measured thruster state of the step it answers where one came;
* ``take_applied``: the plant's applied wrench against the plan for that
  step: a gap that lasts is an alarm (``delivery.py``); a thruster that did
  not deliver is taken out (``fault_detection.py``);
* ``set_state``: a service's failed, derated or ok;
* ``apply``: a new parameter set as one change, or refused with nothing changed.

A reconfiguration rebuilds the allocator for the capacity in force and
carries its state (previous solution, actual forces) across.

Pairing the feedback with /tau, which carries no stamp: each /tau is
answered at a sim time t_k (``command_stamps.py``, by /clock); the
/thruster_states stamped t_k is the state that answer plans from. The plant
publishes it before the /odom of t_k, to which the controller's /tau
answers, so it has come in every step but a lost one. A /tau answered with
no state of its stamp plans from the model's prediction, counted
(``thruster_states_missing``); a state that differs from the prediction is
counted too (``thruster_states_corrected``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from marine_common.finite import all_finite
from marine_common.force_capability import ForceCapability, axis_limits
from marine_common.notices import Notices, RejectedInputError
from marine_common.snapshot import (
    LoopSnapshot,
    SnapshotError,
    check_snapshot,
    leaf_value,
    restored,
    take_snapshot,
    with_leaves,
)
from marine_common.thruster_health import attainable_box, in_use
from marine_common.thruster_pairs import Pair, pairs_in_vessel_order
from marine_common.vessel import Vessel, load_vessel_file
from thrust_allocator.allocator import AllocationResult, build_allocator
from thrust_allocator.command_stamps import CommandStamps
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.status import STATUS_FALLBACK_PREVIOUS, STATUS_FALLBACK_PROJECTED, STATUS_SUBOPTIMAL
from thrust_allocator.supervision.capacity import CapacitySchedule
from thrust_allocator.supervision.delivery import DeliveryMonitor, DeliverySettings, allowed_gap_s
from thrust_allocator.supervision.fault_detection import FaultDetector


class Command(NamedTuple):
    """A /tau as it arrived."""

    tau: np.ndarray  # (3,) [N, N, Nm]
    finite: bool  # every entry finite (else rejected, the previous setpoints held)


@dataclass(frozen=True)
class Capacity:
    """What the allocator may use from sim time ``t_ns`` on (/allocation_capacity)."""

    t_ns: int
    in_use: tuple[str, ...]  # thrusters in use, vessel order
    degraded: bool  # some thruster failed or derated
    lower: np.ndarray  # (3,) attainable box [X, Y, N] (N, N, Nm)
    upper: np.ndarray
    axis_min: np.ndarray  # (3,) the most negative pure force of each axis, the others zero (N, N, Nm)
    axis_max: np.ndarray  # (3,) the largest pure force of each axis (force_capability.axis_limits)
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
    # the parameters travel beside the state; the vessel is the file's (docs/consequence.md)
    SNAPSHOT_SKIP = ("config", "vessel")
    FINITE = (".allocator.actual.actual", ".allocator._previous")  # the forces: never non-finite

    def __init__(self, config: AllocatorConfig) -> None:
        """From the node's config (raises VesselError or ValueError with a reason)."""
        self.config = config
        self.vessel = load_vessel_file(config.vessel_file)
        self.capacity = CapacitySchedule(self.vessel, config.thruster_events)
        self.allocator = build_allocator(config, self.vessel)
        self.detector: FaultDetector | None = None
        if config.fault_detection:
            self.start_fault_detection()
        # stamp (ns) -> (the forces (h, 2) N the thrusters give over the step, B of them [X, Y, N]) as
        # planned, awaiting the applied wrench
        self._sent: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._index = {n: i for i, n in enumerate(self.vessel.thruster_names)}
        self._measured: tuple[int, np.ndarray] | None = None  # the latest /thruster_states: (stamp ns, (h, 2) N)
        self.delivery = self._delivery(config)
        self._stamps: CommandStamps[Command] = CommandStamps()
        # Sim time as the last /clock says: its first message (t = 0) changes no time, and a command
        # that overtakes a tick waits for that tick, the first included (command_stamps.py).
        self.clock_ns: int | None = None
        self.capacity_in_force = self._capacity(self.capacity.vessel(), 0, "")

    def _delivery(self, config: AllocatorConfig) -> DeliveryMonitor:
        """The delivery check of ``config`` (``delivery.py``): gaps may last as the vessel's thrusters lag."""
        settings = DeliverySettings(
            config.delivery_gap_threshold, config.delivery_gap_time_constants, config.delivery_gap_min_steps
        )
        lags = [t.dynamics.time_constant_s for t in self.vessel.thrusters] if config.actuator_dynamics else []
        return DeliveryMonitor(settings.threshold, allowed_gap_s(settings, lags, config.dt))

    @property
    def sim_time_ns(self) -> int:
        """Sim time (ns) of the last /clock; zero before any (where sim time starts)."""
        return self.clock_ns if self.clock_ns is not None else 0

    def apply(self, config: AllocatorConfig) -> None:
        """The new config as one change (ValueError with the reason: nothing changed)."""
        allocator = build_allocator(config, self.capacity.vessel())
        delivery = self._delivery(config)
        if config.thruster_events != self.config.thruster_events:
            self.capacity.replace(config.thruster_events)
        allocator.take_state(self.allocator)
        self.allocator, self.config = allocator, config
        if (delivery.threshold, delivery.allowed_s) != (self.delivery.threshold, self.delivery.allowed_s):
            self.delivery = delivery

    def take_tau(self, tau: np.ndarray) -> tuple[Command, int | None]:
        """(the command, the sim time it answers now, or None: it waits for its tick)."""
        command = Command(tau, all_finite(tau))
        return command, self._stamps.on_command(command, self.sim_time_ns)

    def take_clock(self, t_ns: int) -> tuple[Command, int] | None:
        """A /clock tick; the held command it releases, with the time it answers."""
        self.clock_ns = t_ns
        return self._stamps.on_tick(t_ns)

    def clock_wait_over(self) -> tuple[Command, int] | None:
        """The wait for a tick ran out: the held command, answered at the current sim time."""
        return self._stamps.release(self.sim_time_ns)

    def take_states(self, stamp_ns: int, states: list[Pair]) -> None:
        """The thrusters' actual forces measured at ``stamp_ns`` (RejectedInputError: malformed)."""
        self._measured = (stamp_ns, pairs_in_vessel_order(self._index, states)[0])

    def answer(self, command: Command, now_ns: int) -> tuple[AllocationResult, Capacity | None, Notices]:
        """The allocation answering ``command`` at ``now_ns``, after the capacity events due then
        (the new capacity when some came due), planned from the thrusters' state measured then."""
        due = self.capacity.apply_due(now_ns / 1e9)
        changed = self._reconfigure(now_ns, "; ".join(str(e) for e in due)) if due else None
        notices = self._feedback(now_ns)
        tau, finite = command
        cpu_started = time.thread_time_ns()
        result = self.allocator.allocate(tau) if finite else self.allocator.hold(np.zeros(3))
        result.solve_cpu_us = (time.thread_time_ns() - cpu_started) / 1e3  # real time: compute, not preemption
        # What the thrusters give over the step, as planned: against the applied wrench.
        self._sent[now_ns] = ((result.u if result.delivered is None else result.delivered).copy(), result.tau_achieved)
        return result, changed, notices

    def _feedback(self, now_ns: int) -> Notices:
        """The measured state of the step at ``now_ns`` in place of the model's prediction."""
        notices = Notices()
        if not self.allocator.actual.predicts:  # ideal thrusters: no state to measure
            return notices
        measured = self._measured
        if measured is None or measured[0] != now_ns:
            notices.events.append(("thruster_states_missing", None))
        elif self.allocator.observe(measured[1]):
            notices.events.append(("thruster_states_corrected", None))
        return notices

    def take_applied(self, stamp_ns: int, applied: np.ndarray) -> tuple[Capacity | None, Notices]:
        """The wrench the plant applied over the step at ``stamp_ns`` against the plan for it: the
        delivery check's notices, and the new capacity when a thruster is taken out. Raises
        RejectedInputError for a non-finite one."""
        if not all_finite(applied):
            raise RejectedInputError("non-finite wrench")
        sent = self._sent.pop(stamp_ns, None)
        for old in [s for s in self._sent if s < stamp_ns]:  # steps whose wrench will not come
            del self._sent[old]
        if sent is None:
            return None, Notices()
        delivered, planned = sent
        notices = self.delivery.observe(stamp_ns / 1e9, planned, applied)
        if self.detector is None:
            return None, notices
        name = self.detector.observe(delivered, applied)
        if name is None or name in self.capacity.factors:
            return None, notices
        self.capacity.set_state(name, "failed")
        why = f"thruster {name} did not deliver its command on {self.detector.steps} steps in a row: taken out"
        return self._reconfigure(stamp_ns, why), notices

    def set_state(self, thruster: str, state: str, factor: float) -> Capacity:
        """A thruster failed, derated (``factor``) or ok from now on (ValueError: refused)."""
        self.capacity.set_state(thruster, state, factor)
        detail = f" {factor:g}" if state == "derated" else ""
        return self._reconfigure(self.sim_time_ns, f"{thruster} {state}{detail}")

    def _reconfigure(self, t_ns: int, why: str) -> Capacity:
        vessel = self.capacity.vessel()
        allocator = build_allocator(self.config, vessel)
        allocator.take_state(self.allocator)
        self.allocator = allocator
        self.capacity_in_force = self._capacity(vessel, t_ns, why)
        return self.capacity_in_force

    def _capacity(self, vessel: Vessel, t_ns: int, why: str) -> Capacity:
        """The capacity of ``vessel`` (the one in force) from ``t_ns`` on."""
        lower, upper = attainable_box(vessel)
        axis_max, axis_min = axis_limits(ForceCapability(vessel))
        return Capacity(
            t_ns,
            tuple(in_use(vessel)),
            self.capacity.degraded,
            lower,
            upper,
            axis_min,
            axis_max,
            why,
            len(self.allocator.combinations),
        )

    def start_fault_detection(self) -> None:
        """Fault detection from now on with the config's threshold and steps, if it is off."""
        if self.detector is None:
            self.detector = FaultDetector(
                self.vessel, self.config.fault_detection_threshold, self.config.fault_detection_steps
            )

    def snapshot(self, step_ns: int) -> LoopSnapshot:
        """The loop at the cut after step ``step_ns`` (docs/consequence.md): the next step's command
        not answered; the wrench applied over that step taken, or still awaited (``awaits_applied``)."""
        if self.answered_ns is not None and self.answered_ns > step_ns:
            raise SnapshotError(
                f"past the cut after t = {step_ns / 1e9:.3f} s (answered {self.answered_ns / 1e9:.3f} s)"
            )
        snap = take_snapshot(self, "thrust_allocator", step_ns, solver_workspaces())
        if (self._stamps.answered_ns is not None and self._stamps.answered_ns > step_ns) or self._stamps.pending:
            # The next step's /tau came (its answer is what the snapshot is taken before): not in the cut.
            answered = min(self._stamps.answered_ns, step_ns)
            snap = with_leaves(snap, {"._stamps.pending": None, "._stamps.answered_ns": answered})
        return snap

    def awaits_applied(self, step_ns: int) -> bool:
        """The plan of step ``step_ns`` still waits for the wrench applied over it."""
        return step_ns in self._sent

    @property
    def answered_ns(self) -> int | None:
        """The latest step answered (its plan awaits the applied wrench), or None."""
        return max(self._sent) if self._sent else None

    @classmethod
    def from_snapshot(cls, snapshot: LoopSnapshot) -> AllocationLoop:
        """A new loop in the snapshot's state (SnapshotError with the reason: refused): the capacity
        in force first (a failed thruster changes the allocator's structure), then the state."""
        check_snapshot(snapshot, "thrust_allocator", cls.FINITE)

        def reconfigure(loop: AllocationLoop, snap: LoopSnapshot) -> None:
            factors = leaf_value(snap, ".capacity.factors")
            if factors:
                loop.capacity.factors.update(factors)
                loop._reconfigure(snap.t_ns, "restored")

        return restored(cls, AllocatorConfig, snapshot, solver_workspaces(), reconfigure)


def solver_workspaces() -> tuple[type, ...]:
    """The solvers' C workspaces: left out of a snapshot, their owners state what matters (``qp/solvers.py``)."""
    import daqp
    import highspy
    import osqp

    return (osqp.OSQP, daqp.Model, highspy.Highs)
