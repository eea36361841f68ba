"""When the plant steps: the lockstep handshake and the staleness watchdog (no ROS here).

Lockstep (docs/design.md, "Time"): the plant publishes the state of step k and
waits, bounded in wall time, for the thruster command stamped with exactly
t_k; that command, and only that one, advances the plant. When the wait
runs out, the plant steps on with the command in force and waits only
briefly per step (degraded) until answers come back. The node owns the
timers and the messages; this module decides.

Staleness: a command older than ``command_timeout`` sim seconds gives zero
thrust until a fresh one arrives, in both modes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

# Real time: a tick this many steps behind gives up catching up and holds the pace from there
# (a process stopped for a while does not then run a burst of the whole gap).
MAX_CATCH_UP_STEPS = 50
# Real time: a step taken more than this many periods after it was due is counted late (the
# sim's event ``steps_late``, the run's pacing figure); more than one period late is counted too
# (``steps_late_one_period``: the step's answer could not have come in time).
LATE_PERIODS = 2


class Wait(Enum):
    NORMAL = "normal"  # lockstep_timeout
    DEGRADED = "degraded"  # lockstep_degraded_timeout


@dataclass(frozen=True)
class CommandDecision:
    """What to do with a thruster command stamped ``stamp_ns`` at sim time ``now_ns``."""

    accept: bool  # apply it to the plant
    advance: bool  # it answers the step being waited for: integrate now
    reject: str | None = None  # why it was rejected (an input error)
    ignored: bool = False  # older than the command in force (reordered delivery), not an error
    answers_back: bool = False  # the first answer after a degraded stretch


class LockstepGate:
    """The lockstep handshake of one run. ``lockstep`` False: real time, commands never advance."""

    def __init__(self, lockstep: bool, duration_s: float) -> None:
        self.lockstep = lockstep
        self.duration_s = duration_s
        self.running = False
        self.finished = False
        self.degraded = False

    def start(self) -> bool:
        """Time starts; False if it was already running."""
        if self.running:
            return False
        self.running = True
        return True

    @property
    def wait(self) -> Wait:
        return Wait.DEGRADED if self.degraded else Wait.NORMAL

    def on_command(self, stamp_ns: int, now_ns: int, in_force_ns: int | None) -> CommandDecision:
        if stamp_ns > now_ns:
            return CommandDecision(
                False, False, f"stamp {stamp_ns / 1e9:.3f} s is ahead of sim time {now_ns / 1e9:.3f} s"
            )
        if in_force_ns is not None and stamp_ns < in_force_ns:
            return CommandDecision(False, False, ignored=True)
        answers = self.lockstep and self.running and not self.finished and stamp_ns == now_ns
        back = answers and self.degraded
        if back:
            self.degraded = False
        return CommandDecision(True, answers, answers_back=back)

    def on_timeout(self) -> bool:
        """The wait for an answer ran out: step on. True when this starts a degraded stretch."""
        newly = not self.degraded
        self.degraded = True
        return newly

    def after_step(self, t_s: float) -> bool:
        """After integrating to ``t_s``: True once ``duration_s`` (if > 0) is reached."""
        if self.duration_s > 0.0 and t_s >= self.duration_s - 1e-9:
            self.finished = True
        return self.finished


class CommandFreshness:
    """The command in force and the staleness watchdog (``timeout_s`` sim seconds)."""

    def __init__(self, timeout_s: float) -> None:
        self.timeout_s = timeout_s
        self.command_ns: int | None = None
        self.stale = False

    def reset(self) -> None:
        self.command_ns = None
        self.stale = False

    def accept(self, stamp_ns: int) -> bool:
        """A fresh command is in force; True when it ends a stale stretch."""
        self.command_ns = stamp_ns
        restored, self.stale = self.stale, False
        return restored

    def age_s(self, now_ns: int) -> float:
        return float("inf") if self.command_ns is None else (now_ns - self.command_ns) / 1e9

    def check(self, now_ns: int) -> tuple[bool, bool]:
        """(zero thrust this step, a stale stretch starts now). No command yet: zero, not stale."""
        if self.age_s(now_ns) <= self.timeout_s:
            return False, False
        if self.command_ns is None:
            return True, False
        newly = not self.stale
        self.stale = True
        return True, newly


class RealTimePacer:
    """Real time: which steps are due, so that sim time keeps to wall time x ``factor``.

    Counting the steps due from the start keeps the pace whatever the timer does (a tick that fires
    late owes the periods it missed). The plant takes a due step once the answer to its state is
    in: at the tick, or when the answer comes after it; without an answer, a tick a whole period
    past the step's time takes it with the command in force (``SimLoop.tick_steps``). Behind its
    pace it takes each next step as soon as its answer is in: a late tick is caught up at the speed
    of the loop, each step with its own answer, not by a burst of steps in one tick, whose first
    states no answer could have reached. Beyond ``MAX_CATCH_UP_STEPS`` behind, the pace starts again
    from that tick.
    """

    def __init__(self, dt_s: float, factor: float) -> None:
        self.dt_s, self.factor = dt_s, factor
        self._wall0: float | None = None  # wall s of the pace's start
        self._step0 = 0  # steps done then
        self.late_steps = 0  # steps taken more than LATE_PERIODS periods after they were due
        self.late_steps_one_period = 0  # steps taken more than one period after they were due

    @property
    def running(self) -> bool:
        """Whether the pace has started."""
        return self._wall0 is not None

    def start(self, wall_s: float, steps_done: int) -> None:
        """The pace starts (again) at ``wall_s`` with ``steps_done`` steps taken."""
        self._wall0, self._step0 = wall_s, steps_done

    def _periods(self, wall_s: float) -> float:
        """Periods of wall time since the pace's start, at ``wall_s``."""
        return (wall_s - self._wall0) * self.factor / self.dt_s

    def due(self, wall_s: float, steps_done: int) -> int:
        """Steps due at a tick at ``wall_s`` (rounded to the nearest step: a tick a little early or
        late at its period boundary takes one); the first call starts the pace."""
        if self._wall0 is None:
            self.start(wall_s, steps_done)
        behind = self._step0 + round(self._periods(wall_s)) - steps_done
        if behind > MAX_CATCH_UP_STEPS:
            self.start(wall_s - self.dt_s / self.factor, steps_done)
            return 1
        return max(behind, 0)

    def lateness(self, wall_s: float, steps_done: int) -> float:
        """Periods since the step after ``steps_done`` was due, at ``wall_s`` (< 0: not due yet)."""
        if self._wall0 is None:
            return -math.inf
        return self._periods(wall_s) - (steps_done - self._step0 + 1)

    def overdue(self, wall_s: float, steps_done: int) -> bool:
        """Whether the next step's time has passed at ``wall_s`` (not rounded: the plant is behind)."""
        return self.lateness(wall_s, steps_done) >= 0.0

    def taken(self, wall_s: float, steps_done: int) -> None:
        """The step after ``steps_done`` is taken at ``wall_s``: counted when it is late."""
        if self._wall0 is None:
            return
        late = self._step0 + round(self._periods(wall_s)) - steps_done - 1  # periods after it was due
        if late > LATE_PERIODS:
            self.late_steps += 1
        if late > 1:
            self.late_steps_one_period += 1
