"""The live view's configuration: every parameter with its default, written once.

Each field is a ``param``: its default and its description. The live_view
node declares its ROS parameters from them, and ``config/live_view.yaml`` is
written from them (``scripts/write_parameter_files.py``; a test checks it).
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.configs import param
from marine_common.ros.topics import SNAPSHOTS, TOPICS


@dataclass(frozen=True)
class LiveViewConfig:
    """live_view parameters: a Foxglove WebSocket server of the graph's topics."""

    host: str = param("127.0.0.1", "Address the WebSocket server binds to (loopback: this machine only)")
    port: int = param(8765, "TCP port of the server (Foxglove's default; 0: any free port)")
    topics: tuple[str, ...] = param(
        tuple(f"{t.name}:{t.type_name}" for t in TOPICS if t not in SNAPSHOTS.values()),  # state for machines
        "topic:type entries to serve",
    )
    vessel_file: str = param("", "Vessel description drawn ('' the default)")
    view_rate_hz: float = param(25.0, "Wall Hz of the transforms, the scene and the sending")
    reader_depth: int = param(
        200,
        "Messages a per-step topic's reader holds between two sends; beyond, the oldest are lost",
    )
    message_backlog: int = param(1024, "Messages queued per client; a slow client loses the oldest")
    accept_pilot: bool = param(
        False,
        "Accept a pilot from Foxglove clients (--pilot): /pilot/command and the mode service, only for the client "
        "that took command with pilot_token; loopback hosts only",
    )
    console_port: int = param(
        8766, "TCP port of the console page's HTTP server, on host, with accept_pilot (0: any free port)"
    )
    pilot_token: str = param("", "The run's token a client gives /pilot/take_command (--pilot: the orchestrator's)")
