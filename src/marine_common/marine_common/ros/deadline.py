"""A bounded wait on the steady wall clock: a deadline checked by one periodic timer.

Each of the nodes' waits (the plant's lockstep answer, the controller's
allocation status, the allocator's /clock tick) is one timer that runs all
along, never cancelled or reset, and a deadline kept here. A step costs no
timer call (they were a cancel and a reset per step), and a timeout changed
at run time holds from the next wait on (the plant's lockstep timeouts kept
their start values before).
"""

from __future__ import annotations

import time
from collections.abc import Callable

from rclpy.node import Node

from marine_common.ros.runtime import wall_timer

# Checks per shortest timeout: a wait ends within half a check of its deadline.
CHECKS_PER_TIMEOUT = 4


class WallDeadline:
    """``on_expired()`` once per armed wait, at the check nearest its wall-clock deadline (checks
    every ``shortest_timeout_s / CHECKS_PER_TIMEOUT`` s); arming again replaces the deadline.

    Nearest, not the first after: a wait armed in a check's callback (the plant's degraded steps)
    has its deadline on a later check, give or take the timer's jitter, and ends there rather than
    one check late.
    """

    def __init__(self, node: Node, shortest_timeout_s: float, on_expired: Callable[[], None]) -> None:
        self._on_expired = on_expired
        self._due: float | None = None  # time.monotonic() s less half a check, None: not armed
        self._half_check_s = 0.5 * self._check_period_s(shortest_timeout_s)
        self._timer = wall_timer(node, self._check_period_s(shortest_timeout_s), self._check)

    @staticmethod
    def _check_period_s(shortest_timeout_s: float) -> float:
        return shortest_timeout_s / CHECKS_PER_TIMEOUT

    def set_shortest_timeout(self, shortest_timeout_s: float) -> None:
        """A new shortest timeout (s): the checks' period follows (the period is exchanged, the
        timer not reset)."""
        self._half_check_s = 0.5 * self._check_period_s(shortest_timeout_s)
        self._timer.timer_period_ns = round(self._check_period_s(shortest_timeout_s) * 1e9)

    @property
    def check_period_s(self) -> float:
        """Wall s between the checks (the timer's period)."""
        return self._timer.timer_period_ns / 1e9

    @property
    def armed(self) -> bool:
        return self._due is not None

    def arm(self, timeout_s: float) -> None:
        """Wait ``timeout_s`` wall seconds from now."""
        self._due = time.monotonic() + timeout_s - self._half_check_s

    def disarm(self) -> None:
        """The awaited message came: no expiry."""
        self._due = None

    def _check(self) -> None:
        due = self._due
        if due is not None and time.monotonic() >= due:
            self._due = None
            self._on_expired()
