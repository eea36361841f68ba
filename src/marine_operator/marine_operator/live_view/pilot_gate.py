"""The live view's pilot path with ``--pilot``: Foxglove's client publish and services, gated.

The SDK calls these from its own threads. A client's Twist on
``/pilot/command`` (JSON) goes into the graph as a ROS Twist, once its client
holds command (``pilot_relay.py``); ``/ship_controller/set_mode`` is the
controller's service, called for a client in command. What is refused reaches
the clients as a status message with the reason (the SDK's status goes to
every client; the message names the one it is about).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

from foxglove import Schema
from foxglove.websocket import Capability, MessageSchema, Service, ServiceRequest, ServiceSchema, StatusLevel

from marine_operator.live_view.pilot_relay import ENCODING, SET_MODE, TAKE_COMMAND, PilotRelay, RelayRefusedError

TAKE_COMMAND_REQUEST = {"type": "object", "properties": {"token": {"type": "string"}}}
SET_MODE_REQUEST = {"type": "object", "properties": {"mode": {"type": "string"}, "station": {"type": "string"}}}
REPLY = {"type": "object", "properties": {"accepted": {"type": "boolean"}, "reason": {"type": "string"}}}
CAPABILITIES = (Capability.ClientPublish, Capability.Services)


def _schema(name: str, request: dict[str, Any]) -> ServiceSchema:
    def message(title: str, body: dict[str, Any]) -> MessageSchema:
        return MessageSchema(
            encoding=ENCODING, schema=Schema(name=title, encoding="jsonschema", data=json.dumps(body).encode())
        )

    return ServiceSchema(
        name=name, request=message(f"{name}_Request", request), response=message(f"{name}_Reply", REPLY)
    )


class PilotGate:
    """``publish_twist(values)``: put a Twist's six values on /pilot/command; ``set_mode(mode, station)``:
    the controller's reply as a dict {accepted, reason, mode}; ``status(text, level)``: tell the clients."""

    def __init__(
        self,
        token: str,
        publish_twist: Callable[[tuple[float, ...]], None],
        set_mode: Callable[[str, str], dict[str, Any]],
    ) -> None:
        self.relay = PilotRelay(token)
        self._publish, self._set_mode = publish_twist, set_mode
        self.status: Callable[[str, Any], None] = lambda text, level: None  # the server sets it
        self.log: Callable[[str], None] = lambda text: None

    def services(self) -> list[Service]:
        return [
            Service(TAKE_COMMAND, schema=_schema("TakeCommand", TAKE_COMMAND_REQUEST), handler=self._take_command),
            Service(SET_MODE, schema=_schema("SetMode", SET_MODE_REQUEST), handler=self._call_set_mode),
        ]

    def _refused(self, exc: RelayRefusedError) -> None:
        self.status(str(exc), StatusLevel.Warning)

    def advertise(self, client: int, channel: Any) -> None:
        try:
            self.relay.advertise(client, channel.id, channel.topic, channel.encoding, channel.schema_name)
        except RelayRefusedError as exc:
            self._refused(exc)

    def unadvertise(self, client: int, channel_id: int) -> None:
        self.relay.unadvertise(client, channel_id)

    def message(self, client: int, channel_id: int, data: bytes) -> None:
        try:
            values = self.relay.message(client, channel_id, data)
        except RelayRefusedError as exc:
            self._refused(exc)
            return
        self._publish(values)

    def _take_command(self, request: ServiceRequest) -> bytes:
        try:
            said = self.relay.take_command(request.client_id, request.payload)
        except RelayRefusedError as exc:
            self._refused(exc)
            return json.dumps({"accepted": False, "reason": str(exc)}).encode()
        self.log(said)
        return json.dumps({"accepted": True, "reason": said}).encode()

    def _call_set_mode(self, request: ServiceRequest) -> bytes:
        try:
            self.relay.authorized(request.client_id)
            body = json.loads(request.payload.decode("utf-8"))
            mode, station = str(body.get("mode") or ""), str(body.get("station") or "")
        except RelayRefusedError as exc:
            self._refused(exc)
            return json.dumps({"accepted": False, "reason": str(exc)}).encode()
        except (UnicodeDecodeError, ValueError, AttributeError):
            return json.dumps({"accepted": False, "reason": "set_mode: expected JSON {mode, station}"}).encode()
        reply = self._set_mode(mode, station)
        if not reply["accepted"]:
            self.status(f"set_mode {mode!r} refused: {reply['reason']}", StatusLevel.Warning)
        return json.dumps(reply).encode()
