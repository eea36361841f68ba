"""A plan the thrusters do not deliver, told from the wrench the plant applied.

Each answered step the allocator plans the generalized force the thrusters
give over it (``AllocationResult.tau_achieved``: B U, or B f rate-aware); the
plant reports the one it applied over the same step (/applied_wrench, the
same stamp). With whole thrusters and each command in time the two agree to
solver precision. A step answered late, or a thruster that does not
follow, opens a gap. One late step closes at the next step answered in time
(the allocator plans from the measured state, ``actual_forces``); a gap
that lasts longer than the thrusters' own response allows is a plan that
is not delivered: an alarm, until the gap closes.

The gap is the largest component of |applied - planned| (N or Nm). It may
last ``allowed_s``: ``time_constants`` times the slowest thruster's lag
time constant, and never less than ``min_steps`` steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from marine_common.notices import Notices

PLAN_NOT_DELIVERED = "plan_not_delivered"  # event: a stretch of steps whose plan was not delivered starts
UNDELIVERED_STEPS = "undelivered_steps"  # event: a step inside such a stretch


@dataclass(frozen=True)
class DeliverySettings:
    threshold: float  # N (Nm): a gap above it is a step not delivered
    time_constants: float  # how many of the slowest thruster's time constants a gap may last
    min_steps: int  # a gap may always last this many steps


def allowed_gap_s(settings: DeliverySettings, time_constants_s: list[float], dt_s: float) -> float:
    """How long (s) a gap may last before it is an alarm."""
    slowest = max(time_constants_s, default=0.0)
    return max(settings.time_constants * slowest, settings.min_steps * dt_s)


class DeliveryMonitor:
    """Planned against applied, step by step; an alarm while a gap lasts longer than ``allowed_s``."""

    def __init__(self, threshold: float, allowed_s: float) -> None:
        if not (np.isfinite(threshold) and threshold > 0.0 and np.isfinite(allowed_s) and allowed_s >= 0.0):
            raise ValueError(f"delivery check: threshold > 0 and allowed time >= 0, got {threshold}, {allowed_s}")
        self.threshold = float(threshold)
        self.allowed_s = float(allowed_s)
        self.gap_since_s: float | None = None  # sim s of the first step of the open gap
        self.alarm: str | None = None  # what is not delivered, while it lasts
        self.largest_gap = 0.0  # the largest gap of the alarm in force

    def observe(self, t_s: float, planned: np.ndarray, applied: np.ndarray) -> Notices:
        """The step at ``t_s`` (sim s): the wrench planned for it and the one applied [X, Y, N]."""
        notices = Notices()
        gap = float(np.max(np.abs(np.asarray(applied, dtype=float) - np.asarray(planned, dtype=float))))
        if gap <= self.threshold:
            if self.alarm is not None:
                notices.infos.append(
                    f"t = {t_s:.3f} s: the thrusters deliver the plan again, after "
                    f"{t_s - self.gap_since_s:.3f} s (largest gap {self.largest_gap:.3f})"
                )
            self.gap_since_s, self.alarm, self.largest_gap = None, None, 0.0
            return notices
        if self.gap_since_s is None:
            self.gap_since_s = t_s
        self.largest_gap = max(self.largest_gap, gap)
        if self.alarm is None and t_s - self.gap_since_s > self.allowed_s - 1e-9:
            self.alarm = (
                f"plan not delivered since t = {self.gap_since_s:.3f} s: applied {np.round(applied, 3).tolist()}, "
                f"planned {np.round(planned, 3).tolist()} (gap {gap:.3f} > {self.threshold:g} for more than "
                f"{self.allowed_s:.3f} s)"
            )
            notices.events.append((PLAN_NOT_DELIVERED, None))
            notices.errors.append(self.alarm)
        if self.alarm is not None:
            notices.events.append((UNDELIVERED_STEPS, None))
        return notices
