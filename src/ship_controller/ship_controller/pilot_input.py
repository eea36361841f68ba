"""The pilot's command: checked, clamped, timed out by a dead man and ramped.

A command is [surge, sway, yaw] in the body frame FRD, each in [-1, 1]: a
fraction of full deflection (``modes.py`` says what each mode reads it as).
The node converts a ROS Twist (REP 103, FLU) into it. Times are the
controller's pilot clock in seconds (sim time in lockstep, wall time in real
time: ``control_loop.py``).
"""

from __future__ import annotations

import math

import numpy as np

from marine_common.finite import all_finite
from marine_common.notices import RejectedInputError

FULL = 1.0  # full deflection


def twist_command(linear: tuple[float, float, float], angular: tuple[float, float, float]) -> np.ndarray:
    """A Twist's linear and angular parts (REP 103, body FLU) -> the pilot's [surge, sway, yaw] (3,) in
    the project's FRD: [x, -y, -z]. RejectedInputError when any of the six values is not finite."""
    if not all_finite((*linear, *angular)):
        raise RejectedInputError("non-finite value in the Twist")
    return np.array([linear[0], -linear[1], -angular[2]], dtype=float)


class PilotInput:
    """The last accepted command, with the dead man and a slew-rate ramp on what is used."""

    def __init__(self, timeout_s: float, ramp_per_s: float, max_rate_hz: float) -> None:
        self.timeout_s, self.ramp_per_s = float(timeout_s), float(ramp_per_s)
        self.min_interval_s = 1.0 / float(max_rate_hz)
        self.target = np.zeros(3)  # the last accepted command, clamped
        self.used = np.zeros(3)  # what the step uses: the target ramped, or zero ramped after the dead man
        self.last_s: float | None = None  # when the last command was accepted
        self._last_arrival_s: float | None = None  # arrival clock of the last accepted message
        self.accepted = 0
        self.clamped = 0

    def take(self, command: np.ndarray, t_s: float, arrival_s: float | None = None) -> bool:
        """Accept ``command`` (3,) at ``t_s``; True when a value past +/-1 was clamped.

        ``arrival_s``: when a message arrived (s, wall), for the burst check; None: a scripted
        event, which holds until the next one (the script is a pilot who is there: no dead man).
        Raises RejectedInputError (nothing changes) for a wrong shape, a non-finite value or a
        message closer than 1 / max_rate to the last accepted one."""
        command = np.asarray(command, dtype=float)
        if command.shape != (3,):
            raise RejectedInputError(f"pilot command needs 3 values, got shape {command.shape}")
        if not all_finite(command):
            raise RejectedInputError("non-finite pilot command")
        if arrival_s is not None and self._last_arrival_s is not None:
            gap = arrival_s - self._last_arrival_s
            if 0.0 <= gap < self.min_interval_s:
                raise RejectedInputError(f"pilot command burst: {gap * 1e3:.1f} ms after the last one")
        clamped = bool(np.any(np.abs(command) > FULL))
        self.target = np.clip(command, -FULL, FULL)
        self.last_s = float(t_s) if arrival_s is not None else math.inf
        if arrival_s is not None:
            self._last_arrival_s = float(arrival_s)
        self.accepted += 1
        self.clamped += int(clamped)
        return clamped

    def fresh(self, t_s: float) -> bool:
        """A command came within ``timeout_s`` of ``t_s``: the dead man is held."""
        if self.last_s is None:
            return False
        return self.last_s == math.inf or t_s - self.last_s <= self.timeout_s

    def centre(self) -> None:
        """Forget the command (a mode switch: the stick means another thing in the new mode)."""
        self.target = np.zeros(3)
        self.used = np.zeros(3)
        self.last_s = None

    def step(self, t_s: float, dt: float) -> np.ndarray:
        """What the step at ``t_s`` uses (3,): the target, or zero once the dead man lets go, reached
        at ``ramp_per_s`` full deflections per second."""
        goal = self.target if self.fresh(t_s) else np.zeros(3)
        reach = self.ramp_per_s * dt
        self.used = self.used + np.clip(goal - self.used, -reach, reach)
        return self.used
