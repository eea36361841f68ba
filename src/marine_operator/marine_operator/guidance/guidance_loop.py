"""What the guidance node does with its inputs, without ROS: the controller step and the setpoints of
each period's stamp paired, then one frame of the core.

The two topics arrive in either order; each is kept by stamp (only the
stamps on the period's grid) until its pair comes. Entries more than
``KEEP_S`` older than the newest are dropped (a lost message leaves no frame,
and no unbounded memory).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from marine_operator.guidance.guidance import GuidanceCore, GuidanceFrame, GuidanceInput

KEEP_S = 2.0


class GuidanceLoop:
    def __init__(self, core: GuidanceCore, publish_period_s: float, with_utilization: bool = True) -> None:
        """``with_utilization`` false: no capability LP per frame (a score sheet does not read it)."""
        self.core = core
        self.with_utilization = with_utilization
        self.tick_ns = round(publish_period_s * 1e9)
        self._states: dict[int, dict[str, Any]] = {}
        self._forces: dict[int, np.ndarray] = {}
        self.frames = 0

    def on_grid(self, stamp_ns: int) -> bool:
        return stamp_ns % self.tick_ns == 0

    def take_state(self, stamp_ns: int, **state: Any) -> GuidanceFrame | None:
        """A controller step (mode, station, eta, setpoint, tau); the frame it completes, if any."""
        if not self.on_grid(stamp_ns):
            return None
        self._states[stamp_ns] = state
        return self._pair(stamp_ns)

    def take_forces(self, stamp_ns: int, forces: np.ndarray) -> GuidanceFrame | None:
        """The thruster setpoints (h, 2) (N); the frame they complete, if any."""
        if not self.on_grid(stamp_ns):
            return None
        self._forces[stamp_ns] = forces
        return self._pair(stamp_ns)

    def _pair(self, stamp_ns: int) -> GuidanceFrame | None:
        old = stamp_ns - round(KEEP_S * 1e9)
        for held in (self._states, self._forces):
            for stale in [k for k in held if k < old]:
                del held[stale]
        if stamp_ns not in self._states or stamp_ns not in self._forces:
            return None
        s = self._states.pop(stamp_ns)
        forces = self._forces.pop(stamp_ns)
        step = GuidanceInput(stamp_ns / 1e9, s["mode"], s["station"], s["eta"], s["setpoint"], s["tau"], forces)
        self.frames += 1
        return self.core.frame(step, self.with_utilization)
