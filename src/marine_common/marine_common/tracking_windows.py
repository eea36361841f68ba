"""Tracking error over fixed windows of sim time, kept as running sums (O(1) per step).

The run report computes the same windows from the bag (``marine_bringup.analysis.metrics``);
the controller keeps these sums while it runs and publishes them with its
/diagnostics, so that a stopped run's report needs only the last /diagnostics
of the bag, however long the run was.
"""

from __future__ import annotations

import math

# (t0, t1) s of each window; t1 None: to the end of the run. After the initial transient
# (30-60 s) and over the paper's steady state (from 100 s).
WINDOWS_S: tuple[tuple[float, float | None], ...] = ((0.0, 30.0), (30.0, 60.0), (60.0, None), (100.0, None))

KEY_PREFIX = "tracking_window."
END_KEY = "tracking.t_end_s"
FINAL_KEY = "tracking.final_position_error_m"


def reported_span(t0: float, t1: float | None, end: float) -> tuple[float, float] | None:
    """The part (t0, t1) s of a window that a run ending at ``end`` s reports (t1 None: to the end),
    or None: the run ended before the window began."""
    if t0 >= end:
        return None
    return t0, end if t1 is None else min(t1, end)


def window_summary(
    t0: float, t1: float, count: int, sum_sq_position: float, max_position: float, sum_sq_heading: float
) -> dict[str, float]:
    """The report's figures of one window from its sums (m^2, m, rad^2) over ``count`` samples."""
    return {
        "t0": t0,
        "t1": t1,
        "rms_position_error_m": math.sqrt(sum_sq_position / count),
        "max_position_error_m": max_position,
        "rms_heading_error_deg": math.degrees(math.sqrt(sum_sq_heading / count)),
    }


class TrackingWindows:
    """Running count, sum of squares and maximum of the position error (m) and the sum of squares
    of the heading error (rad) over each window of :data:`WINDOWS_S` (ends inclusive)."""

    def __init__(self, windows: tuple[tuple[float, float | None], ...] = WINDOWS_S) -> None:
        self.windows = windows
        self.reset()

    def reset(self) -> None:
        # one [count, sum_sq_position, max_position, sum_sq_heading] per window
        self._sums = [[0, 0.0, 0.0, 0.0] for _ in self.windows]
        self.t_end: float | None = None
        self.final_position_error_m: float | None = None

    def add(self, t: float, position_error_m: float, heading_error_rad: float) -> None:
        """One sample at sim time t (s). A time before the last sample starts the sums again (a
        plant reset)."""
        if self.t_end is not None and t < self.t_end:
            self.reset()
        self.t_end = t
        self.final_position_error_m = position_error_m
        p2, h2 = position_error_m * position_error_m, heading_error_rad * heading_error_rad
        for (t0, t1), sums in zip(self.windows, self._sums, strict=True):
            if t0 <= t and (t1 is None or t <= t1):
                sums[0] += 1
                sums[1] += p2
                sums[3] += h2
                if position_error_m > sums[2]:
                    sums[2] = position_error_m

    def as_values(self) -> dict[str, str]:
        """The sums as /diagnostics key-values (floats in repr, which reads back exactly)."""
        if self.t_end is None:
            return {}
        out = {END_KEY: repr(self.t_end), FINAL_KEY: repr(self.final_position_error_m)}
        for (t0, t1), (n, p2, p_max, h2) in zip(self.windows, self._sums, strict=True):
            out[f"{KEY_PREFIX}{t0!r}:{'end' if t1 is None else repr(t1)}"] = f"{n} {p2!r} {p_max!r} {h2!r}"
        return out


def windows_from_values(values: dict[str, str]) -> tuple[list[dict[str, float]], float | None] | None:
    """(window figures as the report writes them, final position error m) from the key-values of
    :meth:`TrackingWindows.as_values`; None when they hold no tracking sums."""
    if END_KEY not in values:
        return None
    end = float(values[END_KEY])
    out = []
    for key, value in values.items():
        if not key.startswith(KEY_PREFIX):
            continue
        t0_text, _, t1_text = key[len(KEY_PREFIX) :].partition(":")
        span = reported_span(float(t0_text), None if t1_text == "end" else float(t1_text), end)
        n_text, *sums = value.split()
        if span is None or int(n_text) == 0:
            continue
        p2, p_max, h2 = (float(s) for s in sums)
        out.append(window_summary(*span, int(n_text), p2, p_max, h2))
    return sorted(out, key=lambda w: (w["t0"], w["t1"])), float(values[FINAL_KEY])
