"""Pairing each measurement with the allocator's answer to the previous command (no ROS here).

In lockstep the controller's answer to /odom at t_k needs the allocator's
status for the command of t_{k-1} (its limit-caused shortfall feeds the anti-windup).
When that status is not in yet, the measurement is held until it arrives or
the wait times out; after a timeout the controller stops waiting (it uses
the force box only) until statuses come back. A newer measurement
supersedes a held one. The node owns the timer and the messages.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Measurement:
    stamp_ns: int
    eta: np.ndarray  # (3,) [x, y, psi] (m, m, rad)
    nu: np.ndarray  # (3,) [u, v, r] (m/s, m/s, rad/s)


class AllocationSync:
    """``needed`` False (no anti-windup): never wait."""

    def __init__(self, needed: bool) -> None:
        self.needed = needed
        self.waiting_enabled = True
        self.last_command_ns: int | None = None  # stamp of the last published /tau
        self._status: tuple[int, np.ndarray] | None = None  # (stamp ns, limit shortfall (3,))
        self.pending: Measurement | None = None

    def answered(self) -> bool:
        """The latest status answers the last command (equal stamps in lockstep; later in real time)."""
        return self._status is not None and self.last_command_ns is not None and self._status[0] >= self.last_command_ns

    def shortfall(self) -> np.ndarray | None:
        """The limit-caused shortfall (3,) (N, N, Nm) answering the last command, or None."""
        return self._status[1] if self.answered() else None

    def on_status(self, stamp_ns: int, shortfall: np.ndarray) -> tuple[Measurement | None, bool]:
        """(a held measurement now ready to process, statuses are back after a timeout)."""
        self._status = (stamp_ns, shortfall)
        back = not self.waiting_enabled
        self.waiting_enabled = True
        if self.pending is not None and self.answered():
            ready, self.pending = self.pending, None
            return ready, back
        return None, back

    def on_measurement(self, m: Measurement) -> tuple[Measurement | None, bool]:
        """(the measurement to process now or None: held, a held one was superseded)."""
        superseded = self.pending is not None
        self.pending = None
        must_wait = self.needed and self.waiting_enabled and self.last_command_ns is not None and not self.answered()
        if must_wait:
            self.pending = m
            return None, superseded
        return m, superseded

    def on_timeout(self) -> Measurement | None:
        """The wait ran out: the held measurement (processed without a status), waiting disabled."""
        if self.pending is None:
            return None
        self.waiting_enabled = False
        ready, self.pending = self.pending, None
        return ready

    def commanded(self, stamp_ns: int) -> None:
        """A command answering the measurement at ``stamp_ns`` was published."""
        self.last_command_ns = stamp_ns
