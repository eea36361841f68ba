"""Bumpless mode switches: the command carries on from the one sent, and the gap dies out.

At a switch the new mode's command c_k may lie far from the one sent, u_{k-1}.
The sent command is u_k = c_k + o_k with the offset o starting at
u_{k-1} - c_k at the switch step (so u does not move there) and shrinking
toward zero by at most L_k per step and axis:

    L_k = L_0 + G (t_k - t_switch) dt

with L_0 the largest step change of that axis in the ``window_s`` before the
switch and G the ``growth`` (N/s^2, N/s^2, Nm/s^2). So the step change at
the switch is zero, and on each later step it exceeds the new mode's own by
at most L_k. The offset is a schedule in time, not fed back: the law sees a
bias that is gone in finite time (about sqrt(2 |o_0| / G) seconds).
"""

from __future__ import annotations

from collections import deque

import numpy as np


class SwitchTransfer:
    def __init__(self, window_s: float, growth: np.ndarray) -> None:
        self.window_s = float(window_s)
        self.growth = np.asarray(growth, dtype=float)
        # The commands sent (t, (3,)) from the last one before the window on: the window's step changes
        # are taken from them only at a switch, not on every step.
        self._sent: deque[tuple[float, np.ndarray]] = deque()
        self._last: np.ndarray | None = None
        self._pending = False
        self._offset: np.ndarray | None = None  # (3,) o (N, N, Nm); None: no transfer
        self._limit0 = np.zeros(3)
        self._t_switch = 0.0

    @property
    def active(self) -> bool:
        return self._offset is not None

    def switch(self) -> None:
        """A mode switch takes effect at the next step."""
        self._pending = True

    def step(self, t: float, dt: float, command: np.ndarray) -> np.ndarray:
        """The command to send at ``t`` (s) for the mode's ``command`` (3,) (N, N, Nm)."""
        out = command
        if self._pending:
            self._pending = False
            if self._last is not None:
                sent = np.array([u for _, u in self._sent])
                self._limit0 = np.abs(np.diff(sent, axis=0)).max(axis=0) if len(sent) > 1 else np.zeros(3)
                self._offset = self._last - command
                self._t_switch = t
                out = self._last.copy()
        elif self._offset is not None:
            limit = self._limit0 + self.growth * ((t - self._t_switch) * dt)
            self._offset = self._offset - np.clip(self._offset, -limit, limit)
            out = command + self._offset
            if not np.any(self._offset):
                self._offset = None
        self._sent.append((t, out))
        while len(self._sent) > 1 and self._sent[1][0] <= t - self.window_s:
            self._sent.popleft()
        self._last = out
        return out
