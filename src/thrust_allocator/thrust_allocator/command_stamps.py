"""Which sim step each /tau answers, when /tau carries no stamp.

/tau is a bare ``geometry_msgs/Wrench``, so the allocator stamps its answer
with the sim time at which the command arrives. On one host the step's
/clock always arrives first. Across hosts it need not: the plant's /clock
and the controller's /tau (computed from the plant's /odom of the same
step) travel different paths, and a /tau can overtake the /clock of its
step. Stamped with the previous step's time, the answer would be taken by
the plant for a late duplicate and lockstep would stall. So, once a /clock
has come, at most one command is answered per tick (the first step, at
t = 0, included): a command that arrives before its tick waits for it (or
for a wall-time bound, after which it is answered at the current time as
before). Before any /clock (no sim running: a user publishing /tau by hand)
nothing waits. A clock that goes back (the plant's ~/reset) starts a new run.
"""

from __future__ import annotations

from typing import Generic, TypeVar

C = TypeVar("C")


class CommandStamps(Generic[C]):
    """Pairs commands with the sim time (ns) they answer; one command held at most (the newest)."""

    def __init__(self) -> None:
        self.answered_ns: int | None = None  # stamp of the last answer
        self.pending: C | None = None
        self.clock_seen = False  # a /clock has come: the sim runs, one answer per tick
        self.held = 0  # commands that waited for their tick
        self.superseded = 0  # held commands replaced by a newer one before their tick

    def on_command(self, command: C, now_ns: int) -> int | None:
        """The stamp to answer ``command`` with now, or None: it is held until :meth:`on_tick`."""
        last = self.answered_ns
        if last is not None and (0 < now_ns <= last or (now_ns == last == 0 and self.clock_seen)):
            if self.pending is not None:
                self.superseded += 1
            self.pending = command
            self.held += 1
            return None
        self.answered_ns = now_ns
        return now_ns

    def on_tick(self, now_ns: int) -> tuple[C, int] | None:
        """A /clock at ``now_ns``: the held command and its stamp, if its tick has come."""
        self.clock_seen = True
        if self.answered_ns is not None and now_ns < self.answered_ns and self.pending is None:
            self.answered_ns = None  # the clock went back (a reset): a new run
        if self.pending is None or (self.answered_ns is not None and now_ns <= self.answered_ns):
            return None
        return self.release(now_ns)

    def release(self, now_ns: int) -> tuple[C, int] | None:
        """The held command answered at ``now_ns`` (its tick did not come in time), if any."""
        command, self.pending = self.pending, None
        if command is None:
            return None
        self.answered_ns = now_ns
        return command, now_ns
