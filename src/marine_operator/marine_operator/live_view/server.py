"""The Foxglove WebSocket server of the live view and of a bag's playback (foxglove-sdk).

What it serves:

- each of the graph's topics as it was on the wire: CDR, with the ``ros2msg``
  schema of its type (``ros2_schema.py``), never decoded and encoded again;
- with ``--pilot``, the console page's JSON channels ``/console/guidance`` and
  ``/console/state`` (``console_channels.py``, transcoded by the feed);
- ``/foxglove/transforms`` (world_ned -> base_link_frd of each drawn /odom),
  ``/foxglove/static_transforms`` and ``/foxglove/vessel`` (hull and thrust
  arrows), in Foxglove's own schemas (``vessel_scene.py``).

A client that subscribes to a latched topic or to the static transforms
gets what is in force at once (resent on the next tick to that channel's
subscribers; for them it is the same message again). Clients cannot
publish into the graph unless the view runs with ``--pilot``: then the
pilot path of ``pilot_gate.py`` adds client publish (``/pilot/command`` only)
and the services ``/pilot/take_command`` and ``/ship_controller/set_mode``. A
slow client is the SDK's to handle: its queue keeps ``message_backlog``
messages and drops the oldest, never blocking the caller.
"""

from __future__ import annotations

import json
import threading
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import foxglove
import numpy as np
from foxglove import Channel, Schema
from foxglove.channels import FrameTransformsChannel, SceneUpdateChannel
from foxglove.websocket import (
    Capability,
    ChannelView,
    Client,
    ClientChannel,
    PlaybackControlRequest,
    PlaybackState,
    ServerListener,
)

from marine_common.ros.topics import BY_NAME
from marine_operator.live_view.config import LiveViewConfig
from marine_operator.live_view.console_channels import (
    CONSEQUENCE_SCHEMA,
    CONSOLE_CONSEQUENCE,
    CONSOLE_GUIDANCE,
    CONSOLE_STATE,
    GUIDANCE_SCHEMA,
    STATE_SCHEMA,
)
from marine_operator.live_view.pilot_gate import CAPABILITIES, PilotGate
from marine_operator.live_view.ros2_schema import ros2msg_schema
from marine_operator.live_view.vessel_scene import VesselScene

TRANSFORMS = "/foxglove/transforms"
STATIC_TRANSFORMS = "/foxglove/static_transforms"
VESSEL = "/foxglove/vessel"
LOOPBACK = ("127.0.0.1", "localhost", "::1")


@dataclass(frozen=True)
class ServedTopic:
    name: str
    type_name: str  # "pkg/msg/Type"
    latched: int = 0  # how many of the latest a client that subscribes late gets (0: not latched)


def served_topic(name: str, type_name: str) -> ServedTopic:
    """A topic to serve, latched as the topic registry says (an unknown topic: not latched)."""
    known = BY_NAME.get(name)
    return ServedTopic(name, type_name, known.latched_depth if known is not None and known.latched else 0)


class _Listener(ServerListener):
    """The SDK's callbacks (its own threads): note a subscription to a latched channel; pass playback
    requests on; pass a client's channels and messages to the pilot gate (with ``--pilot``)."""

    def __init__(
        self, on_subscribe: Callable[[int], None], on_playback: Callable | None, pilot: PilotGate | None = None
    ) -> None:
        self._on_subscribe = on_subscribe
        self._on_playback = on_playback
        self._pilot = pilot

    def on_client_advertise(self, client: Client, channel: ClientChannel) -> None:
        if self._pilot is not None:
            self._pilot.advertise(client.id, channel)

    def on_client_unadvertise(self, client: Client, client_channel_id: int) -> None:
        if self._pilot is not None:
            self._pilot.unadvertise(client.id, client_channel_id)

    def on_message_data(self, client: Client, client_channel_id: int, data: bytes) -> None:
        if self._pilot is not None:
            self._pilot.message(client.id, client_channel_id, data)

    def on_get_parameters(self, client: Client, param_names: list[str], request_id: str | None = None) -> list:
        return self._pilot.get_parameters(param_names) if self._pilot is not None else []

    def on_set_parameters(self, client: Client, parameters: list, request_id: str | None = None) -> list:
        return self._pilot.set_parameters(client.id, parameters) if self._pilot is not None else []

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        self._on_subscribe(channel.id)

    def on_playback_control_request(self, request: PlaybackControlRequest) -> PlaybackState | None:
        return self._on_playback(request) if self._on_playback is not None else None


class ViewServer:
    """One Foxglove server: ``forward`` the graph's CDR, ``draw`` the vessel, ``tick`` the time."""

    def __init__(
        self,
        topics: Sequence[ServedTopic],
        scene: VesselScene,
        host: str,
        port: int,
        message_backlog: int,
        name: str = "marine live view",
        playback_range_ns: tuple[int, int] | None = None,
        on_playback: Callable[[PlaybackControlRequest], PlaybackState | None] | None = None,
        pilot: PilotGate | None = None,
    ) -> None:
        """``pilot``: the pilot path (``--pilot``): client publish and the pilot's services, gated."""
        self.scene = scene
        self._lock = threading.Lock()
        self._resend: set[int] = set()
        self._latched: dict[str, deque] = {}
        self._channels: dict[str, Channel] = {}
        for topic in topics:
            schema = Schema(name=topic.type_name, encoding="ros2msg", data=ros2msg_schema(topic.type_name).encode())
            self._channels[topic.name] = Channel(topic.name, message_encoding="cdr", schema=schema)
            if topic.latched:
                self._latched[topic.name] = deque(maxlen=topic.latched)
        self.console = pilot is not None  # the console page's JSON channels (console_channels.py)
        if self.console:
            channels = (
                (CONSOLE_GUIDANCE, GUIDANCE_SCHEMA),
                (CONSOLE_STATE, STATE_SCHEMA),
                (CONSOLE_CONSEQUENCE, CONSEQUENCE_SCHEMA),
            )
            for topic, body in channels:
                schema = Schema(name=body["title"], encoding="jsonschema", data=json.dumps(body).encode())
                self._channels[topic] = Channel(topic, message_encoding="json", schema=schema)
            for latest in (CONSOLE_GUIDANCE, CONSOLE_CONSEQUENCE):  # a page that opens late has the last at once
                self._latched[latest] = deque(maxlen=1)
        self._by_id = {c.id(): name for name, c in self._channels.items()}
        self._transforms = FrameTransformsChannel(TRANSFORMS)
        self._static = FrameTransformsChannel(STATIC_TRANSFORMS)
        self._vessel = SceneUpdateChannel(VESSEL)
        self._static_id = self._static.id()
        capabilities = [Capability.Time]
        if playback_range_ns is not None:
            capabilities.append(Capability.PlaybackControl)
        if pilot is not None:
            capabilities.extend(CAPABILITIES)
        self.server = foxglove.start_server(
            name=name,
            host=host,
            port=port,
            capabilities=capabilities,
            server_listener=_Listener(self._note_subscription, on_playback, pilot),
            playback_time_range=playback_range_ns,
            message_backlog_size=message_backlog,
            supported_encodings=["json"] if pilot is not None else None,
            services=pilot.services() if pilot is not None else None,
        )
        if pilot is not None:
            pilot.status = lambda text, level: self.server.publish_status(text, level)
        self._static.log(scene.static_transforms())

    @property
    def port(self) -> int:
        return self.server.port

    def _note_subscription(self, channel_id: int) -> None:
        if channel_id == self._static_id or self._by_id.get(channel_id) in self._latched:
            with self._lock:
                self._resend.add(channel_id)

    def forward(self, topic: str, data: bytes, log_ns: int) -> None:
        """One message of ``topic`` as it came (CDR), logged at ``log_ns`` (sim time, ns)."""
        channel = self._channels.get(topic)
        if channel is None:
            return
        channel.log(data, log_time=log_ns)
        if (kept := self._latched.get(topic)) is not None:
            with self._lock:
                kept.append((data, log_ns))

    def draw(self, ns: int, eta: np.ndarray, forces_n: np.ndarray | None) -> None:
        """The body's transform at pose eta [x, y, psi] (m, m, rad) and the scene with thrusts (h, 2) N."""
        self._transforms.log(self.scene.pose_transform(ns, (float(eta[0]), float(eta[1]), float(eta[2]))), log_time=ns)
        self._vessel.log(self.scene.scene(ns, forces_n), log_time=ns)

    def tick(self, now_ns: int) -> None:
        """Send what late subscribers are owed, and the server's time."""
        with self._lock:
            owed, self._resend = self._resend, set()
            latched = {self._by_id[i]: list(self._latched[self._by_id[i]]) for i in owed if i in self._by_id}
        if self._static_id in owed:
            self._static.log(self.scene.static_transforms(), log_time=now_ns)
        for topic, kept in latched.items():
            for data, log_ns in kept:
                self._channels[topic].log(data, log_time=log_ns)
        self.server.broadcast_time(now_ns)

    def clear_latched(self) -> None:
        """Forget the latched messages (a bag's playback seeks backwards)."""
        with self._lock:
            for kept in self._latched.values():
                kept.clear()

    def stop(self) -> None:
        self.server.stop()


def url_host(host: str) -> str:
    """A host as a URL writes it (an IPv6 address in brackets)."""
    return f"[{host}]" if ":" in host else host


def parse_address(text: str) -> tuple[str, int]:
    """'[HOST:]PORT' -> (host, port), '' -> the live view's defaults; raises ValueError naming what is wrong."""
    if text == "":
        return LiveViewConfig.host, LiveViewConfig.port
    host, sep, port_text = text.rpartition(":")
    host = host.strip("[]") if sep else LiveViewConfig.host
    try:
        port = int(port_text)
    except ValueError:
        raise ValueError(f"{text!r}: expected [HOST:]PORT, the port a number") from None
    if not 0 <= port <= 65535:
        raise ValueError(f"{text!r}: port outside 0-65535")
    if not host:
        raise ValueError(f"{text!r}: empty host")
    return host, port
