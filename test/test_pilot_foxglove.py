"""A pilot through Foxglove's WebSocket protocol, in a real-time run with --pilot: the token, the
channels taken and ignored, the mode service, the ship moving as commanded; and nothing taken
without --pilot."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

from graph_helpers import read_with_rosbags, stamp_s, start_live_run
from marine_bringup.harness.foxglove_client import FoxgloveClient

pytestmark = pytest.mark.graph

STATION = {"type": "station_keeping", "station_target": [0.0, 0.0, 0.0]}
TWIST = "geometry_msgs/msg/Twist"


def twist(y: float) -> bytes:
    return json.dumps({"linear": {"x": 0.0, "y": y, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": 0.0}}).encode()


def start(tmp_path, pilot: bool, duration: float = 18.0):
    return start_live_run(tmp_path, "pilot_live", duration, pilot)


def reply(raw) -> dict:
    assert isinstance(raw, bytes), raw
    return json.loads(raw)


def parameter_values(client: FoxgloveClient, request: dict, request_id: str) -> list[dict]:
    client.send(json.dumps({**request, "id": request_id}))
    found = lambda: [t for t in client.texts if t.get("op") == "parameterValues" and t.get("id") == request_id]  # noqa: E731
    assert client.wait_for(lambda: bool(found()), 10.0), request
    return found()[0]["parameters"]


def check_parameters(client: FoxgloveClient) -> None:
    """The nodes' parameters as foxglove_bridge names them, types kept; a bad gain refused with the reason."""
    listed = {p["name"]: p for p in parameter_values(client, {"op": "getParameters", "parameterNames": []}, "all")}
    assert {"/ship_controller.k_c", "/thrust_allocator.solver", "/marine_sim.dt"} <= set(listed)
    assert listed["/ship_controller.hidden_nodes"]["value"] == 1000  # an integer stays an integer
    assert isinstance(listed["/ship_controller.k_c"]["value"], list)
    bad = {"op": "setParameters", "parameters": [{"name": "/ship_controller.k_c", "value": [-1.0, 15.0, 15.0]}]}
    after = parameter_values(client, bad, "bad")
    assert after[0]["value"] == listed["/ship_controller.k_c"]["value"]  # unchanged
    reason = lambda: [s["message"] for s in client.statuses if "k_c refused by ship_controller" in s["message"]]  # noqa: E731
    assert client.wait_for(lambda: bool(reason()), 5.0)
    assert "positive" in reason()[0] or "> 0" in reason()[0], reason()
    good = {"op": "setParameters", "parameters": [{"name": "/ship_controller.k_c", "value": [15, 15, 15]}]}
    assert parameter_values(client, good, "good")[0]["value"] == [15.0, 15.0, 15.0]  # ints given, doubles kept


def test_a_client_with_the_token_steers_and_others_are_told_why(tmp_path):
    port, thread, held = start(tmp_path, pilot=True)
    client = FoxgloveClient(f"ws://127.0.0.1:{port}", topics=[]).start()
    assert client.wait_for(lambda: client.server_info is not None, 10.0)
    assert {"clientPublish", "services"} <= set(client.server_info["capabilities"])
    client.advertise(1, "/pilot/command", TWIST)
    client.advertise(2, "/tau", "geometry_msgs/msg/Wrench")
    assert client.wait_for(lambda: any("'/tau'" in s["message"] for s in client.statuses), 5.0)
    client.publish(1, twist(-0.5))  # no token yet
    assert client.wait_for(lambda: any("not in command" in s["message"] for s in client.statuses), 5.0)
    assert not reply(client.call("/pilot/take_command", json.dumps({"token": "guess"}).encode()))["accepted"]
    token = held["orch"].pilot_token
    assert reply(client.call("/pilot/take_command", json.dumps({"token": token}).encode()))["accepted"]
    check_parameters(client)
    refused = reply(client.call("/ship_controller/set_mode", json.dumps({"mode": "sail"}).encode()))
    assert not refused["accepted"] and "unknown mode" in refused["reason"]
    assert reply(client.call("/ship_controller/set_mode", json.dumps({"mode": "joystick"}).encode()))["accepted"]
    sent_from = held["t"]
    for _ in range(60):  # 6 s at 10 Hz, to starboard (REP 103: y to port)
        client.publish(1, twist(-0.5))
        client.publish(2, b"{}")  # the ignored channel: never reaches the graph
        time.sleep(0.1)
    client.close()
    thread.join(timeout=120.0)
    result = held["r"]
    assert result.exit_code == 0, result.reason
    messages = read_with_rosbags(result.out_dir / "bag")
    y_max = messages["/allocation_capacity"][-1][1].axis_max.force.y
    states = [(stamp_s(m), m) for _, m in messages["/controller_state"]]
    joy = [(t, m) for t, m in states if m.mode == "joystick" and m.pilot_fresh]
    assert joy, "no joystick step with a fresh command"
    steady = [m.tau_commanded.force.y for t, m in joy if t > joy[0][0] + 2.0]
    assert np.median(steady) == pytest.approx(0.5 * y_max, rel=1e-6)
    assert states[-1][1].eta[1] > 0.05  # the ship went to starboard
    # The dead man on the wall clock: the client stops at its close; 1.5 s later the command is stale,
    # and the pilot's force is gone after the ramp (0.5 at 2 per s) and a step.
    fresh = [(t, m.pilot_fresh, m.tau_commanded.force.y) for t, m in states if m.mode == "joystick"]
    stale_at = next(t for (t, f, _), (_, before, _) in zip(fresh[1:], fresh, strict=False) if before and not f)
    assert stale_at < states[-1][0] - 0.5, "the run ended before the dead man let go"
    assert all(y == 0.0 for t, _, y in fresh if t >= stale_at + 0.25 + 0.011)
    assert len(messages["/pilot/command"]) >= 55 and sent_from > 0.0
    assert all(m.linear.y == -0.5 for _, m in messages["/pilot/command"])  # the /tau channel never published


def test_without_pilot_nothing_is_taken(tmp_path):
    port, thread, held = start(tmp_path, pilot=False, duration=6.0)
    client = FoxgloveClient(f"ws://127.0.0.1:{port}", topics=[]).start()
    assert client.wait_for(lambda: client.server_info is not None, 10.0)
    assert "clientPublish" not in client.server_info["capabilities"]
    client.advertise(1, "/pilot/command", TWIST)
    for _ in range(20):
        client.publish(1, twist(-0.5))
        time.sleep(0.05)
    client.close()
    thread.join(timeout=120.0)
    result = held["r"]
    assert result.exit_code == 0, result.reason
    assert read_with_rosbags(result.out_dir / "bag").get("/pilot/command", []) == []
