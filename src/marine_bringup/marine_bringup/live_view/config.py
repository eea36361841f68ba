"""The live view's configuration: every parameter with its default, written once.

The live_view node declares its ROS parameters from :class:`LiveViewConfig`'s
defaults and ``config/live_view.yaml`` repeats them for users (a test checks
that they agree).
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.ros.topics import TOPICS


@dataclass(frozen=True)
class LiveViewConfig:
    host: str = "127.0.0.1"  # address the WebSocket server binds to (loopback: this machine only)
    port: int = 8765  # TCP port of the server (Foxglove's default); 0: any free port
    topics: tuple[str, ...] = tuple(f"{t.name}:{t.type_name}" for t in TOPICS)  # "topic:pkg/msg/Type" to serve
    vessel_file: str = ""  # the vessel description drawn (thruster positions); "" the default vessel
    view_rate_hz: float = 25.0  # wall Hz of the vessel's transforms and scene, and of the sending
    reader_depth: int = 200  # messages a per-step topic's reader holds between two sends; beyond, the oldest are lost
    message_backlog: int = 1024  # messages queued per client; a slow client loses the oldest
