"""What a Foxglove client may send into the graph with ``--pilot``, and from whom (no ROS here).

The Foxglove protocol has no authentication, and any web page open in the
user's browser can reach a WebSocket on 127.0.0.1; the SDK has no Origin
check. So a client's pilot commands count only once it has called the
service ``/pilot/take_command`` with the run's token (printed by the
orchestrator; in the console page's URL). The client that last took command
is the one in command: taking it is the explicit hand-over, and the others'
commands are ignored and counted until they take it back.

Client channels: only ``/pilot/command`` with schema ``geometry_msgs/msg/Twist``
in JSON is taken. The SDK cannot refuse a channel; any other is ignored,
and the client told why in a status message.
"""

from __future__ import annotations

import hmac
import json
from collections import Counter
from dataclasses import dataclass, field

from marine_common.finite import all_finite

PILOT_TOPIC = "/pilot/command"
TWIST = "geometry_msgs/msg/Twist"
ENCODING = "json"
TAKE_COMMAND = "/pilot/take_command"
SET_MODE = "/ship_controller/set_mode"


class RelayRefusedError(ValueError):
    """What a client sent is not taken; the message says why (for its status message)."""


@dataclass
class PilotRelay:
    token: str
    in_command: int | None = None  # the client id in command
    counts: Counter = field(default_factory=Counter)  # "taken", "no_command", "bad_message", "ignored_channel"
    _channels: dict[tuple[int, int], bool] = field(default_factory=dict)  # (client, channel) -> taken

    def advertise(self, client: int, channel: int, topic: str, encoding: str, schema_name: str) -> None:
        """A client's channel; RelayRefusedError (it is ignored) unless it is the pilot's."""
        taken = topic == PILOT_TOPIC and schema_name == TWIST and encoding == ENCODING
        self._channels[(client, channel)] = taken
        if not taken:
            self.counts["ignored_channel"] += 1
            raise RelayRefusedError(
                f"channel {topic!r} ({schema_name}, {encoding}) ignored: clients publish only "
                f"{PILOT_TOPIC} ({TWIST}, {ENCODING})"
            )

    def unadvertise(self, client: int, channel: int) -> None:
        self._channels.pop((client, channel), None)

    def disconnect(self, client: int) -> None:
        for key in [k for k in self._channels if k[0] == client]:
            del self._channels[key]
        if self.in_command == client:
            self.in_command = None

    def take_command(self, client: int, payload: bytes) -> str:
        """``/pilot/take_command`` with JSON {"token": ...}: ``client`` is in command (what to log).
        RelayRefusedError for a wrong or missing token."""
        try:
            token = json.loads(payload.decode("utf-8")).get("token", "")
        except (UnicodeDecodeError, ValueError, AttributeError):
            token = ""
        if not (isinstance(token, str) and token and hmac.compare_digest(token.encode(), self.token.encode())):
            self.counts["bad_token"] += 1
            raise RelayRefusedError("take_command refused: the run's token is needed (printed by run_scenario)")
        before, self.in_command = self.in_command, client
        return f"client {client} takes command" + (f" from client {before}" if before not in (None, client) else "")

    def authorized(self, client: int) -> None:
        """RelayRefusedError unless ``client`` is in command."""
        if self.in_command != client:
            self.counts["no_command"] += 1
            raise RelayRefusedError(f"client {client} is not in command: call {TAKE_COMMAND} with the run's token")

    def message(self, client: int, channel: int, data: bytes) -> tuple[float, float, float, float, float, float]:
        """A pilot message of ``client``: the Twist's (linear x, y, z, angular x, y, z). RelayRefusedError
        for an ignored channel, a client not in command, or a message that is not a finite Twist."""
        if not self._channels.get((client, channel), False):
            self.counts["ignored_channel"] += 1
            raise RelayRefusedError(f"client {client} channel {channel}: not a {PILOT_TOPIC} channel; ignored")
        self.authorized(client)
        try:
            msg = json.loads(data.decode("utf-8"))
            values = tuple(float(msg.get(part, {}).get(axis, 0.0)) for part in ("linear", "angular") for axis in "xyz")
        except (UnicodeDecodeError, ValueError, TypeError, AttributeError):
            self.counts["bad_message"] += 1
            raise RelayRefusedError(f"client {client}: not a JSON {TWIST}") from None
        if not all_finite(values):
            self.counts["bad_message"] += 1
            raise RelayRefusedError(f"client {client}: non-finite value in the Twist")
        self.counts["taken"] += 1
        return values  # type: ignore[return-value]
