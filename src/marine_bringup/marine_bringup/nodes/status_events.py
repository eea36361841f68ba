"""What the recorder tells the orchestrator from the nodes' /diagnostics.

Each node's status says when it has written its final counts, which
strangers publish on its inputs, and which alarms are in force. The recorder
tells each once, when it changes, as an event line (``recorder.emit``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from marine_common.ros.conversions import status_values
from marine_common.ros.health import FINAL_KEY, alarms_in
from marine_common.ros.publisher_watch import FOREIGN_KEY, foreign_fields, other_sources


class StatusEvents:
    """The events of the nodes' statuses, each told once; ``foreign``: the topics a node names as
    having another source (kept here for the recorder's quiet test)."""

    def __init__(self, emit: Callable[..., None], foreign: set[str]) -> None:
        self._emit = emit
        self.foreign = foreign
        self._strangers: dict[str, str] = {}  # node -> the strangers it reported, as last told
        self._alarms: dict[str, dict[str, str]] = {}  # node -> its alarms in force, as last told

    def take(self, statuses: Iterable[Any], t_s: float) -> None:
        """The ``diagnostic_msgs/DiagnosticStatus`` entries of one /diagnostics at sim time ``t_s``."""
        for node, values in map(status_values, statuses):
            if values.get(FINAL_KEY) == "true":
                self._emit("final", node=node)
            self.foreign.update(other_sources(values))
            if (strangers := values.get(FOREIGN_KEY)) and self._strangers.get(node) != strangers:
                self._strangers[node] = strangers
                self._emit("foreign_publishers", node=node, **foreign_fields(values))
            alarms = alarms_in(values)
            if alarms != self._alarms.get(node, {}):
                self._alarms[node] = alarms
                self._emit("alarms", node=node, t=t_s, alarms=alarms)
