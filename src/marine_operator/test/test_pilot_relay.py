"""The live view's pilot relay without a server: channels, the token, who is in command, bad messages."""

from __future__ import annotations

import json

import pytest

from marine_operator.live_view.pilot_relay import PILOT_TOPIC, TWIST, PilotRelay, RelayRefusedError

TOKEN = "s3cret-token"


def twist(**values) -> bytes:
    return json.dumps(
        {"linear": {"x": values.get("x", 0.0), "y": values.get("y", 0.0)}, "angular": {"z": 0.0}}
    ).encode()


def test_only_the_pilot_channel_is_taken():
    relay = PilotRelay(TOKEN)
    relay.advertise(1, 10, PILOT_TOPIC, "json", TWIST)
    for topic, schema, encoding in (("/tau", "geometry_msgs/msg/Wrench", "json"), (PILOT_TOPIC, TWIST, "cdr")):
        with pytest.raises(RelayRefusedError, match="ignored"):
            relay.advertise(1, 11, topic, encoding, schema)
    relay.take_command(1, json.dumps({"token": TOKEN}).encode())
    assert relay.message(1, 10, twist(y=-0.5))[1] == -0.5
    with pytest.raises(RelayRefusedError, match="not a /pilot/command channel"):
        relay.message(1, 11, twist(y=-0.5))


def test_without_the_token_nothing_is_taken():
    relay = PilotRelay(TOKEN)
    relay.advertise(1, 10, PILOT_TOPIC, "json", TWIST)
    with pytest.raises(RelayRefusedError, match="not in command"):
        relay.message(1, 10, twist(x=0.2))
    for payload in (b"{}", b"not json", json.dumps({"token": "guess"}).encode(), json.dumps({"token": 7}).encode()):
        with pytest.raises(RelayRefusedError, match="token"):
            relay.take_command(1, payload)
    assert relay.in_command is None and relay.counts["bad_token"] == 4


def test_taking_command_hands_it_over_and_a_disconnect_gives_it_up():
    relay = PilotRelay(TOKEN)
    for client in (1, 2):
        relay.advertise(client, 5, PILOT_TOPIC, "json", TWIST)
    good = json.dumps({"token": TOKEN}).encode()
    relay.take_command(1, good)
    assert "from client 1" in relay.take_command(2, good)
    with pytest.raises(RelayRefusedError, match="client 1 is not in command"):
        relay.message(1, 5, twist(x=0.1))
    relay.message(2, 5, twist(x=0.1))
    relay.disconnect(2)
    assert relay.in_command is None


@pytest.mark.parametrize("payload", [b"[1, 2]", b'{"linear": {"x": "fast"}}', b'{"linear": {"x": NaN}}', b"\xff"])
def test_a_bad_message_is_refused_and_counted(payload):
    relay = PilotRelay(TOKEN)
    relay.advertise(1, 10, PILOT_TOPIC, "json", TWIST)
    relay.take_command(1, json.dumps({"token": TOKEN}).encode())
    with pytest.raises(RelayRefusedError):
        relay.message(1, 10, payload)
    assert relay.counts["bad_message"] == 1
