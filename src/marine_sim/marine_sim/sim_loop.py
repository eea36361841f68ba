"""What the plant node does with its inputs and its time, without ROS: the order of one step.

It owns the plant, its fault schedule, the lockstep gate, the staleness
watchdog and the real-time pacer (``stepping.py``), and the node's live
parameters. The node translates messages and timers into the calls below and
publishes what they return:

* ``take_setpoints`` checks a command (every thruster named once, finite
  forces, a stamp not ahead of sim time), applies it, and says whether it
  answers the lockstep step being waited for;
* ``advance`` is one step, always in this order: the faults due, the
  staleness check (zero thrust for a stale command), the integration, the
  end of the run;
* ``apply`` takes a new parameter set as one change, or refuses it with the
  reason and changes nothing;
* ``wait_s`` is the bound of the lockstep wait in force; in real time
  ``tick_steps`` says whether a tick steps, ``overdue`` whether an answer
  does (its step due), ``paced`` counts a step's lateness.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from marine_common.configs import changed_fields
from marine_common.notices import Notices, RejectedInputError
from marine_common.snapshot import LoopSnapshot, check_snapshot, restored, take_snapshot
from marine_common.thruster_pairs import Pair, pairs_in_vessel_order
from marine_common.timed_events import TimedEvent
from marine_common.vessel import load_vessel_file
from marine_sim.config import SimConfig
from marine_sim.disturbance import make_disturbance
from marine_sim.faults import FaultSchedule
from marine_sim.plant import build_plant
from marine_sim.stepping import CommandFreshness, LockstepGate, RealTimePacer, Wait

# The parameter that bounds each kind of lockstep wait (wall s).
WAIT_TIMEOUTS = {Wait.NORMAL: "lockstep_timeout", Wait.DEGRADED: "lockstep_degraded_timeout"}

Setpoint = Pair  # one thruster's setpoint as a message carries it


def shortest_wait_s(config: SimConfig) -> float:
    """The shorter of the two lockstep waits (wall s): the deadline's checks are spaced by it."""
    return min(config.lockstep_timeout, config.lockstep_degraded_timeout)


@dataclass(frozen=True)
class CommandOutcome:
    ignored: bool = False  # older than the command in force (reordered delivery), not an error
    clipped: int = 0  # thruster commands outside their region, clipped into it
    restored: bool = False  # it ends a stale stretch: thrust restored
    answers_back: bool = False  # the first lockstep answer after a degraded stretch
    advance: bool = False  # it answers the step being waited for: step now

    @property
    def notices(self) -> Notices:
        notices = Notices()
        if self.ignored:
            notices.events.append(("out_of_order", "setpoints older than the command in force ignored"))
        if self.clipped:
            notices.events.append(
                ("clipped_commands", f"{self.clipped} thruster command(s) outside their region clipped")
            )
        if self.restored:
            notices.infos.append("fresh thruster command: thrust restored")
        if self.answers_back:
            notices.infos.append("lockstep answers are back")
        return notices


@dataclass
class StepReport:
    t_s: float  # sim time at the start of the step
    faults: list[TimedEvent] = field(default_factory=list)  # the fault events applied at this step
    zero_thrust: bool = False  # the command in force was stale (or none came yet): zero thrust
    stale_started: bool = False  # a stale stretch starts with this step
    stale: bool = False  # a command had come, and it is stale
    command_age_s: float = 0.0  # the age of the command in force at the start of the step
    notices: Notices = field(default_factory=Notices)
    finished: bool = False  # the run's duration is reached
    command_ns: int | None = None  # stamp of the command the thrusters followed over the step (None: zero thrust)
    in_time: bool = False  # that command answered this step (its stamp is the step's start)


@dataclass(frozen=True)
class ConfigChange:
    changed: set[str]
    wait_s: float | None = None  # the new shortest lockstep wait (wall s), when it changed
    tick_period_s: float | None = None  # real time: the new step timer period (wall s), when it changed


class SimLoop:
    # the parameters travel beside the state; the vessel is the file's (docs/consequence.md)
    SNAPSHOT_SKIP = ("config", "vessel")
    FINITE = (".plant.state", ".plant.thrusters.actual")  # the physical state: never restored non-finite

    def __init__(self, config: SimConfig) -> None:
        """From the node's config (raises VesselError or ValueError with a reason)."""
        self.config = config
        self.vessel = load_vessel_file(config.vessel_file)
        self.plant = build_plant(config, self.vessel)
        self.faults = FaultSchedule(self.vessel, config.fault_events)
        self.gate = LockstepGate(config.mode == "lockstep", config.duration)
        self.freshness = CommandFreshness(config.command_timeout)
        self.pacer = RealTimePacer(config.dt, config.real_time_factor)
        self._index = {n: i for i, n in enumerate(self.vessel.thruster_names)}
        self._zero = np.zeros((len(self._index), 2))
        self.marker_every = self._steps_between_markers(config)
        self.last_step: StepReport | None = None  # the step that ended at the current state
        self._first_answer_by: float | None = None  # real time: wall s until which the pace waits to start

    @property
    def tick_period_s(self) -> float:
        """Real time: wall s between step timer ticks."""
        return self.config.dt / self.config.real_time_factor

    @property
    def wait_s(self) -> float:
        """Lockstep: the bound of the wait for the answer in force (wall s), normal or degraded."""
        return getattr(self.config, WAIT_TIMEOUTS[self.gate.wait])

    def describe(self) -> str:
        """One line for the start-up log."""
        c = self.config
        return (
            f"vessel '{self.vessel.name}' with thrusters {', '.join(self.vessel.thruster_names)}; mode {c.mode}, "
            f"dt {c.dt} s, disturbance {c.disturbance}, current {c.current}, "
            + (
                f"wind {c.wind_speed} m/s full scale from {c.wind_direction} deg (gusts {c.wind_gust}), "
                if c.wind_speed > 0.0
                else "no wind, "
            )
            + (
                f"waves Hs {c.waves_hs} m Tp {c.waves_tp} s gamma {c.waves_gamma} full scale from "
                f"{c.waves_direction} deg, "
                if c.waves_hs > 0.0
                else "no waves, "
            )
            + f"eta0 {list(c.initial_pose)}"
        )

    def markers_due(self) -> bool:
        """Markers go with the state of this step."""
        return self.marker_every > 0 and self.plant.step_index % self.marker_every == 0

    def start(self, wall_s: float) -> bool:
        """Time starts (False: it was running) at ``wall_s``. In real time the pace starts at the
        first tick after the answer to the first state has come (``steps_due``)."""
        if not self.gate.start():
            return False
        self._first_answer_by = wall_s + self.config.lockstep_timeout
        return True

    def reset(self) -> None:
        self.plant.reset()
        self.freshness.reset()
        self.last_step = None

    def parse(self, setpoints: Sequence[Setpoint]) -> tuple[np.ndarray, list[int]]:
        """((h, 2) forces N, the piece each is meant for) in vessel order. Raises RejectedInputError."""
        return pairs_in_vessel_order(self._index, setpoints)

    def take_setpoints(self, stamp_ns: int, setpoints: Sequence[Setpoint]) -> CommandOutcome:
        """A thruster command stamped ``stamp_ns``, applied if valid (RejectedInputError otherwise)."""
        forces, pieces = self.parse(setpoints)
        decision = self.gate.on_command(stamp_ns, self.plant.t_ns, self.freshness.command_ns)
        if decision.reject is not None:
            raise RejectedInputError(decision.reject)
        if decision.ignored:
            return CommandOutcome(ignored=True)
        clipped = self.plant.command(forces, pieces)
        restored = self.freshness.accept(stamp_ns)
        return CommandOutcome(False, clipped, restored, decision.answers_back, decision.advance)

    def advance(self) -> StepReport:
        """One step (module docstring); raises PlantDivergedError when the integration fails."""
        t_ns = self.plant.t_ns
        report = StepReport(self.plant.t, self.faults.apply_due(self.plant.thrusters.set_fault, self.plant.t))
        report.zero_thrust, report.stale_started = self.freshness.check(t_ns)
        report.command_age_s = self.freshness.age_s(t_ns)
        if report.zero_thrust:
            report.stale = self.freshness.command_ns is not None
            self.plant.command(self._zero)
        else:
            report.command_ns = self.freshness.command_ns
            report.in_time = report.command_ns == t_ns
        self.plant.step()
        self.last_step = report
        report.finished = self.gate.after_step(self.plant.t)
        notices = report.notices
        for event in report.faults:
            notices.events.append(("thruster_faults", None))
            notices.warnings.append(f"t = {report.t_s:.3f} s: thruster fault '{event}' applied")
        if report.stale_started:
            notices.warnings.append(
                f"thruster command is {report.command_age_s:.3f} s old (> command_timeout "
                f"{self.freshness.timeout_s} s): zero thrust until a fresh command arrives"
            )
        if report.stale:
            notices.events.append(("stale_steps", None))
        if report.command_ns is not None and not report.in_time:
            # The thrusters followed an older step's answer: what the allocator planned for this step
            # (from the state at its start) is not what the hull gets.
            notices.events.append(("steps_answered_late", None))
        if report.finished:
            notices.infos.append(f"duration reached at t = {self.plant.t:.3f} s; stepping stopped")
        return report

    def on_timeout(self) -> Notices:
        """Lockstep: the wait for the answer ran out; the step goes on with the command in force."""
        notices = Notices(events=[("lockstep_timeouts", None)])
        if self.gate.on_timeout():
            notices.warnings.append(
                f"no thruster command answered t = {self.plant.t:.3f} s within {self.config.lockstep_timeout} s: "
                "stepping on with the last command (lockstep degraded)"
            )
        return notices

    def steps_due(self, wall_s: float) -> int:
        """Real time: the steps due at a tick at ``wall_s`` (none once finished).

        The pace starts at the first tick that has the answer to the first state, or once
        ``lockstep_timeout`` has passed without one: the graph's first answer (cold solvers, the
        first messages of each topic) costs tens of ms, which a pace already running would owe as a
        burst of late steps."""
        if self.gate.finished:
            return 0
        if not self.pacer.running and self.freshness.command_ns is None:
            if self._first_answer_by is not None and wall_s < self._first_answer_by:
                return 0
        return self.pacer.due(wall_s, self.plant.step_index)

    def tick_steps(self, wall_s: float) -> bool:
        """Real time, at a tick: whether to step now. A due step waits for its answer (which then
        steps it, ``overdue``) until a whole period past its time; then it goes with the command in
        force (the thrusters hold it: the step is answered late)."""
        if self.steps_due(wall_s) == 0:
            return False
        answered = self.freshness.command_ns == self.plant.t_ns
        return answered or self.pacer.lateness(wall_s, self.plant.step_index) >= 1.0

    def overdue(self, wall_s: float) -> bool:
        """Real time: whether to step now, on an answer: the plant is behind its pace (a late tick)
        and the command in force answers the current step."""
        return (
            not self.gate.lockstep
            and not self.gate.finished
            and self.freshness.command_ns == self.plant.t_ns
            and self.pacer.overdue(wall_s, self.plant.step_index)
        )

    def paced(self, wall_s: float) -> None:
        """Real time: the next step is taken at ``wall_s`` (its lateness counted)."""
        self.pacer.taken(wall_s, self.plant.step_index)

    def apply(self, config: SimConfig, wall_s: float) -> ConfigChange:
        """The new config as one change (ValueError with the reason: nothing changed)."""
        changed = changed_fields(self.config, config)
        if "fault_events" in changed:
            self.faults.replace(config.fault_events)  # the only check that can refuse: first
        if changed & {"disturbance", "disturbance_constant"}:
            self.plant.disturbance = make_disturbance(config.disturbance, np.array(config.disturbance_constant))
        self.plant.eta0, self.plant.nu0 = np.array(config.initial_pose), np.array(config.initial_velocity)
        self.gate.duration_s = config.duration
        self.freshness.timeout_s = config.command_timeout
        self.marker_every = self._steps_between_markers(config)
        wait = shortest_wait_s(config) if shortest_wait_s(config) != shortest_wait_s(self.config) else None
        tick = None
        if "real_time_factor" in changed and not self.gate.lockstep:
            self.pacer.factor = config.real_time_factor
            self.pacer.start(wall_s, self.plant.step_index)
            tick = config.dt / config.real_time_factor
        self.config = config
        return ConfigChange(changed, wait, tick)

    def _steps_between_markers(self, config: SimConfig) -> int:
        """Plant steps between /visualization markers (0: none), once per parameter change."""
        return round(config.visualization_period / self.plant.dt)

    def snapshot(self, step_ns: int) -> LoopSnapshot:
        """The loop at the cut after step ``step_ns`` (docs/consequence.md): the plant at the next
        step's time, its state out."""
        return take_snapshot(self, "marine_sim", step_ns)

    @classmethod
    def from_snapshot(cls, snapshot: LoopSnapshot) -> SimLoop:
        """A new loop in the snapshot's state (SnapshotError with the reason: refused)."""
        check_snapshot(snapshot, "marine_sim", cls.FINITE)
        return restored(cls, SimConfig, snapshot)
