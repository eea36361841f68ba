"""What a pure core tells its node about an input or a step (no ROS here).

A core returns :class:`Notices`; the node hands them to ``NodeHealth.tell``,
which counts each event on /diagnostics (logging its message, throttled)
and logs the lines. An input a core does not take raises
:class:`RejectedInputError`; the node counts it as rejected with its message.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Notices:
    events: list[tuple[str, str | None]] = field(default_factory=list)  # (kind, message to log throttled, or None)
    infos: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)  # an alarm: logged as an error


class RejectedInputError(ValueError):
    """An input the core does not take; the message says why."""
