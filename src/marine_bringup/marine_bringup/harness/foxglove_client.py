"""A Foxglove WebSocket client of its own, for the tests and the benchmark (``websockets``).

It speaks the protocol (Foxglove's published WebSocket specification,
``foxglove/ws-protocol`` docs/spec.md) as the Foxglove app does: offers the subprotocols
``foxglove.sdk.v1`` (foxglove-sdk 0.30) and ``foxglove.websocket.v1``
(earlier servers), reads ``serverInfo`` and ``advertise``, subscribes to the
topics asked for, and keeps each message's payload with its log time. It
decodes with the schema the server advertised: CDR by the mcap ROS 2
decoder, protobuf by the mcap protobuf decoder. ``read=False`` makes a
client that subscribes and then never reads (a stalled viewer). As a pilot's
station it advertises client channels (``advertise``), publishes on them
(Client Message Data, binary opcode 0x01) and calls the server's services
(Service Call Request 0x02, answered by 0x03 or a ``serviceCallFailure``).
"""

from __future__ import annotations

import asyncio
import base64
import json
import socket
import struct
import threading
import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from typing import Any

import websockets
from mcap.records import Schema

SUBPROTOCOLS = ("foxglove.sdk.v1", "foxglove.websocket.v1")
MESSAGE_DATA, TIME, SERVICE_CALL_RESPONSE = 1, 2, 3  # server binary opcodes
CLIENT_MESSAGE_DATA, SERVICE_CALL_REQUEST, PLAYBACK_CONTROL = 1, 2, 3  # client binary opcodes
PLAY, PAUSE = 0, 1


def playback_request(command: int, playback_speed: float, seek_ns: int | None = None, request_id: str = "r") -> bytes:
    """A playback control request: opcode, command, speed (f32), had-seek, seek time (u64), request id."""
    rid = request_id.encode()
    header = struct.pack(
        "<BBfBQI", PLAYBACK_CONTROL, command, playback_speed, seek_ns is not None, seek_ns or 0, len(rid)
    )
    return header + rid


class FoxgloveClient:
    """Connects in a thread of its own; ``messages[topic]`` is [(log time ns, payload bytes)]."""

    def __init__(
        self, url: str, topics: Sequence[str] | None = None, read: bool = True, receive_buffer: int | None = None
    ) -> None:
        self.url = url
        self.receive_buffer = receive_buffer  # SO_RCVBUF (bytes) of the socket: a small one fills soon
        self.wanted = None if topics is None else set(topics)
        self.read = read
        self.server_info: dict[str, Any] | None = None
        self.subprotocol: str | None = None
        self.channels: dict[int, dict[str, Any]] = {}  # channel id -> advertisement
        self.messages: dict[str, list[tuple[int, bytes]]] = defaultdict(list)
        self.times: list[int] = []
        self.texts: list[dict[str, Any]] = []
        self._subscriptions: dict[int, str] = {}  # subscription id -> topic
        self.services: dict[str, dict[str, Any]] = {}  # service name -> its advertisement
        self.responses: dict[int, bytes | str] = {}  # call id -> response payload, or the failure's message
        self.statuses: list[dict[str, Any]] = []  # the server's status messages
        self._decoders: dict[str, Callable[[bytes], Any]] = {}
        self._loop: asyncio.AbstractEventLoop | None = None
        self._ws: Any = None
        self._closed = threading.Event()
        self.error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="foxglove-client", daemon=True)

    # --- thread --------------------------------------------------------------
    def start(self, timeout_s: float = 30.0) -> FoxgloveClient:
        self._connect_by = time.monotonic() + timeout_s
        self._thread.start()
        return self

    def _run(self) -> None:
        self._loop = asyncio.new_event_loop()
        try:
            self._loop.run_until_complete(self._session())
        except BaseException as exc:  # kept for the test to see
            self.error = exc
        finally:
            self._closed.set()

    async def _session(self) -> None:
        while True:
            try:
                self._ws = await websockets.connect(
                    self.url, subprotocols=list(SUBPROTOCOLS), max_size=None, sock=self._socket()
                )
                break
            except OSError:
                if time.monotonic() > self._connect_by:
                    raise
                await asyncio.sleep(0.2)
        self.subprotocol = self._ws.subprotocol
        try:
            async for frame in self._ws:
                if isinstance(frame, str):
                    await self._on_text(json.loads(frame))
                else:
                    self._on_binary(frame)
                if not self.read and self._subscriptions:
                    await asyncio.Event().wait()  # subscribed: never read again
        except websockets.ConnectionClosed:
            pass

    def _socket(self) -> socket.socket:
        host, _, port = self.url.removeprefix("ws://").partition(":")
        sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        if self.receive_buffer is not None:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, self.receive_buffer)
        try:
            sock.connect((host, int(port.rstrip("/"))))
        except OSError:
            sock.close()
            raise
        return sock

    def abort(self) -> None:
        """Drop the connection at once, without a closing handshake (mid-stream for the server)."""
        self._loop.call_soon_threadsafe(self._ws.transport.abort)
        self._thread.join(timeout=5.0)

    async def _on_text(self, msg: dict[str, Any]) -> None:
        self.texts.append(msg)
        if msg.get("op") == "serverInfo":
            self.server_info = msg
        elif msg.get("op") == "status":
            self.statuses.append(msg)
        elif msg.get("op") == "advertiseServices":
            self.services.update({service["name"]: service for service in msg["services"]})
        elif msg.get("op") == "serviceCallFailure":
            self.responses[msg["callId"]] = str(msg.get("message", ""))
        elif msg.get("op") == "advertise":
            new = []
            for channel in msg["channels"]:
                self.channels[channel["id"]] = channel
                if self.wanted is None or channel["topic"] in self.wanted:
                    sub_id = len(self._subscriptions) + 1
                    self._subscriptions[sub_id] = channel["topic"]
                    new.append({"id": sub_id, "channelId": channel["id"]})
            if new:
                await self._ws.send(json.dumps({"op": "subscribe", "subscriptions": new}))

    def _on_binary(self, frame: bytes) -> None:
        if frame[0] == MESSAGE_DATA:
            sub_id, log_ns = struct.unpack_from("<IQ", frame, 1)
            topic = self._subscriptions.get(sub_id)
            if topic is not None:
                self.messages[topic].append((log_ns, bytes(frame[13:])))
        elif frame[0] == TIME:
            self.times.append(struct.unpack_from("<Q", frame, 1)[0])
        elif frame[0] == SERVICE_CALL_RESPONSE:
            _, call_id, length = struct.unpack_from("<III", frame, 1)
            self.responses[call_id] = bytes(frame[13 + length :])

    # --- from the test's thread -----------------------------------------------
    def send(self, frame: bytes | str) -> None:
        """A frame to the server, text or binary, as given."""
        asyncio.run_coroutine_threadsafe(self._ws.send(frame), self._loop).result(timeout=5.0)

    def advertise(self, channel_id: int, topic: str, schema_name: str, encoding: str = "json") -> None:
        """Client Advertise of one channel."""
        channel = {"id": channel_id, "topic": topic, "encoding": encoding, "schemaName": schema_name}
        self.send(json.dumps({"op": "advertise", "channels": [channel]}))

    def publish(self, channel_id: int, payload: bytes) -> None:
        """Client Message Data on an advertised channel."""
        self.send(struct.pack("<BI", CLIENT_MESSAGE_DATA, channel_id) + payload)

    def call(self, service: str, payload: bytes, encoding: str = "json", timeout_s: float = 10.0) -> bytes | str:
        """A service call; its response payload (bytes) or a failure's message (str)."""
        if not self.wait_for(lambda: service in self.services, timeout_s):
            raise AssertionError(f"service {service} not advertised: {sorted(self.services)}")
        call_id = len(self.responses) + 1000 + len(self.texts)
        enc = encoding.encode()
        header = struct.pack("<BIII", SERVICE_CALL_REQUEST, self.services[service]["id"], call_id, len(enc))
        self.send(header + enc + payload)
        if not self.wait_for(lambda: call_id in self.responses, timeout_s):
            raise AssertionError(f"no response to {service}")
        return self.responses[call_id]

    def wait_for(self, condition: Callable[[], bool], timeout_s: float) -> bool:
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if condition():
                return True
            if self._closed.is_set():
                return condition()
            time.sleep(0.05)
        return condition()

    def close(self) -> None:
        if self._loop is not None and self._ws is not None and not self._closed.is_set():
            try:
                asyncio.run_coroutine_threadsafe(self._ws.close(), self._loop).result(timeout=5.0)
            except Exception:  # already gone
                pass
        self._thread.join(timeout=5.0)

    def topic_channel(self, topic: str) -> dict[str, Any]:
        return next(c for c in self.channels.values() if c["topic"] == topic)

    def decode(self, topic: str, payload: bytes) -> Any:
        """The payload decoded by the schema the server advertised for ``topic``."""
        if topic not in self._decoders:
            channel = self.topic_channel(topic)
            data = channel["schema"]
            data = base64.b64decode(data) if channel["schemaEncoding"] == "protobuf" else data.encode()
            schema = Schema(id=channel["id"], name=channel["schemaName"], encoding=channel["schemaEncoding"], data=data)
            if channel["encoding"] == "cdr":
                from mcap_ros2.decoder import DecoderFactory as Ros2Decoders

                self._decoders[topic] = Ros2Decoders().decoder_for("cdr", schema)
            else:
                from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoders

                self._decoders[topic] = ProtobufDecoders().decoder_for("protobuf", schema)
        return self._decoders[topic](payload)
