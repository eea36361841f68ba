"""The live view's pilot path with ``--pilot``: Foxglove's client publish and services, gated.

The SDK calls these from its own threads. With the pilot come the
parameters: the graph nodes' ROS parameters listed for every client and set
for the client in command, through each node's own parameter services
(``parameter_bridge.py``); a refusal reaches the clients with the node's
reason. A client's Twist on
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
from foxglove.websocket import (
    Capability,
    MessageSchema,
    Parameter,
    Service,
    ServiceRequest,
    ServiceSchema,
    StatusLevel,
)
from rcl_interfaces.msg import ParameterValue as RosValue

from marine_operator.live_view.parameter_bridge import foxglove_name, split_name, to_foxglove, to_ros
from marine_operator.live_view.pilot_relay import ENCODING, SET_MODE, TAKE_COMMAND, PilotRelay, RelayRefusedError

TAKE_COMMAND_REQUEST = {"type": "object", "properties": {"token": {"type": "string"}}}
SET_MODE_REQUEST = {"type": "object", "properties": {"mode": {"type": "string"}, "station": {"type": "string"}}}
REPLY = {"type": "object", "properties": {"accepted": {"type": "boolean"}, "reason": {"type": "string"}}}
CAPABILITIES = (Capability.ClientPublish, Capability.Services, Capability.Parameters)


class NodeParameters:
    """A node's ROS parameter services as calls (the live view node makes them): ``names(node)``,
    ``get(node, names) -> [RosValue]``, ``set(node, [(name, RosValue)]) -> [(ok, reason)]``; each
    raises RuntimeError when the node does not answer."""

    def __init__(self, nodes: tuple[str, ...], names: Callable, get: Callable, set_: Callable) -> None:
        self.nodes, self.names, self.get, self.set = nodes, names, get, set_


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
        parameters: NodeParameters | None = None,
    ) -> None:
        self.relay = PilotRelay(token)
        self._publish, self._set_mode = publish_twist, set_mode
        self.parameters = parameters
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

    def get_parameters(self, names: list[str]) -> list[Parameter]:
        """The parameters ``names`` ('/node.name'; none: every one of the graph's nodes)."""
        params = self.parameters
        if params is None:
            return []
        wanted: dict[str, list[str]] = {}
        if names:
            for full in names:
                try:
                    node, name = split_name(full)
                except ValueError:
                    continue
                wanted.setdefault(node, []).append(name)
        else:
            for node in params.nodes:
                try:
                    wanted[node] = params.names(node)
                except RuntimeError as exc:
                    self.status(str(exc), StatusLevel.Warning)
        out = []
        for node, node_names in wanted.items():
            if node not in params.nodes:
                continue
            try:
                values = params.get(node, node_names)
            except RuntimeError as exc:
                self.status(str(exc), StatusLevel.Warning)
                continue
            out += [
                p for n, v in zip(node_names, values, strict=False) if (p := to_foxglove(foxglove_name(node, n), v))
            ]
        return out

    def set_parameters(self, client: int, parameters: list[Parameter]) -> list[Parameter]:
        """Set ``parameters`` for the client in command, each in its node's own type; a refusal (not in
        command, a value of another type, the node's reason) is a status message. Returns the values
        in force after."""
        try:
            self.relay.authorized(client)
        except RelayRefusedError as exc:
            self._refused(exc)
            return self.get_parameters([p.name for p in parameters])
        for parameter in parameters:
            self._set_one(parameter)
        return self.get_parameters([p.name for p in parameters])

    def _set_one(self, parameter: Parameter) -> None:
        params = self.parameters
        try:
            node, name = split_name(parameter.name)
            if params is None or node not in params.nodes:
                raise ValueError(f"{parameter.name}: not a parameter of the graph's nodes")
            (current,) = params.get(node, [name])
            value: RosValue = to_ros(parameter, current.type)
            ((ok, reason),) = params.set(node, [(name, value)])
        except (ValueError, RuntimeError) as exc:
            self.status(f"{parameter.name} not set: {exc}", StatusLevel.Warning)
            return
        if not ok:
            self.status(f"{parameter.name} refused by {node}: {reason}", StatusLevel.Warning)
        else:
            self.log(f"{parameter.name} set by client {self.relay.in_command}")
