"""The Foxglove live view through the orchestrator: a client of its own against a real-time run, and
bad clients (docs/usage.md, "Live view"; a bag served with seek: test_bag_playback.py).

Each run's bag, read by rosbags, is the reference: what a client decoded (CDR by the mcap ROS 2
decoder, protobuf by the mcap protobuf decoder, each with the schema the server advertised) must
be what the bag holds for the same stamp.
"""

from __future__ import annotations

import os
import socket
import threading
from pathlib import Path

import pytest

from graph_helpers import all_by_stamp, assert_counts_consistent, by_stamp, free_port, raw_messages, scenario

pytestmark = [pytest.mark.graph, pytest.mark.xdist_group("wall_clock_graphs")]

CLIENT_TOPICS = ["/odom", "/thruster_setpoints", "/foxglove/transforms", "/foxglove/static_transforms"]
LATE_TOPICS = ["/foxglove/static_transforms", "/allocation_capacity", "/diagnostics"]


def start_live_run(tmp: Path, duration_s: float) -> tuple[int, threading.Thread, dict]:
    """A real-time run with --foxglove on a free port, in a thread: (port, thread, {"r": RunResult} at its end)."""
    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    port = free_port()
    options = RunOptions(
        scenario(tmp, duration=duration_s),
        out_dir=tmp / "run",
        mode="realtime",
        foxglove=str(port),
        plots=False,
        quiet=True,
    )
    result: dict = {}
    thread = threading.Thread(target=lambda: result.update(r=run_scenario(options)), daemon=True)
    thread.start()
    return port, thread, result


def stamp_ns(ts) -> int:
    return ts.seconds * 1_000_000_000 + ts.nanos


@pytest.fixture(scope="module")
def live_run(tmp_path_factory):
    """A real-time run with --foxglove, a client from the start and one that joins after 4 s."""
    from marine_bringup.harness.foxglove_client import FoxgloveClient

    port, thread, result = start_live_run(tmp_path_factory.mktemp("live"), 10.0)
    client = FoxgloveClient(f"ws://127.0.0.1:{port}", CLIENT_TOPICS).start()
    assert client.wait_for(lambda: len(client.messages["/odom"]) >= 400, 60.0), client.error
    late = FoxgloveClient(f"ws://127.0.0.1:{port}", LATE_TOPICS).start()
    late.wait_for(lambda: all(late.messages[t] for t in LATE_TOPICS), 10.0)
    thread.join(timeout=120.0)
    client.close()
    late.close()
    return result["r"], client, late


def test_a_client_gets_what_the_bag_holds(live_run):
    from marine_common.frames import quaternion_to_yaw, yaw_to_quaternion
    from marine_common.ros.topics import SNAPSHOTS, TOPICS
    from marine_operator.live_view.ros2_schema import ros2msg_schema

    result, client, _ = live_run
    assert result.exit_code == 0, result.reason
    assert_counts_consistent(result.metrics)
    assert client.subprotocol in ("foxglove.sdk.v1", "foxglove.websocket.v1")
    assert "clientPublish" not in client.server_info["capabilities"]
    advertised = {c["topic"]: c for c in client.channels.values()}
    served = [t for t in TOPICS if t not in SNAPSHOTS.values()]  # a loop's state is for machines, not a view
    for topic in served:  # every topic served, as on the wire, with its installed definition
        channel = advertised[topic.name]
        assert (channel["encoding"], channel["schemaEncoding"], channel["schemaName"]) == (
            "cdr",
            "ros2msg",
            topic.type_name,
        )
        assert channel["schema"] == ros2msg_schema(topic.type_name)
    bag = result.out_dir / "bag"
    for topic in ("/odom", "/thruster_setpoints"):
        recorded = all_by_stamp(bag, topic)
        received = client.messages[topic]
        assert len(received) >= 0.9 * sum(map(len, recorded.values())), (topic, len(received))
        for _, payload in received:
            msg = client.decode(topic, payload)
            ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
            assert payload in recorded[ns], f"{topic} at {ns} ns is none of the bag's"
    odom = {ns: client.decode("/odom", d) for ns, d in by_stamp(bag, "/odom").items()}
    transforms = [client.decode("/foxglove/transforms", p) for _, p in client.messages["/foxglove/transforms"]]
    assert len(transforms) >= 10, len(transforms)  # 25 Hz of wall time asked (250); a loaded machine sends fewer
    for update in transforms:
        (tf,) = update.transforms
        assert (tf.parent_frame_id, tf.child_frame_id) == ("world_ned", "base_link_frd")
        pose = odom[stamp_ns(tf.timestamp)].pose.pose  # the bag's /odom of that stamp
        assert (tf.translation.x, tf.translation.y, tf.translation.z) == (pose.position.x, pose.position.y, 0.0)
        q = pose.orientation
        expected = yaw_to_quaternion(quaternion_to_yaw(q.x, q.y, q.z, q.w))
        got = (tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w)
        assert max(abs(a - b) for a, b in zip(got, expected, strict=True)) < 1e-12
        assert max(abs(a - b) for a, b in zip(got, (q.x, q.y, q.z, q.w), strict=True)) < 1e-12
    scene = client.messages.get("/foxglove/vessel")
    assert scene is None  # not asked for: a client gets only what it subscribed to


def test_a_client_that_joins_late_gets_the_latched_topics_and_static_transforms(live_run):
    from marine_common.vessel import load_vessel_file

    result, _, late = live_run
    assert late.error is None
    frames = late.decode("/foxglove/static_transforms", late.messages["/foxglove/static_transforms"][0][1])
    children = {tf.child_frame_id: tf for tf in frames.transforms}
    assert children["world_ned"].parent_frame_id == "world"
    vessel = load_vessel_file("")
    for name, (lx, ly) in zip(vessel.thruster_names, vessel.positions_m, strict=True):
        tf = children[f"thruster/{name}"]
        assert (tf.parent_frame_id, tf.translation.x, tf.translation.y) == ("base_link_frd", lx, ly)
    assert late.messages["/allocation_capacity"], "the latched capacity did not reach a late joiner"
    recorded = raw_messages(result.out_dir / "bag", ["/allocation_capacity"])["/allocation_capacity"]
    assert late.messages["/allocation_capacity"][0][1] == recorded[0]
    assert late.messages["/diagnostics"]


def _half_a_frame_then_gone(port: int) -> None:
    """A WebSocket handshake by hand, then the header of a 1000-byte frame and 10 of its bytes, then close."""
    import base64

    with socket.create_connection(("127.0.0.1", port)) as sock:
        key = base64.b64encode(os.urandom(16)).decode()
        sock.sendall(
            (
                f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
                "Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n"
            ).encode()
        )
        assert b" 101 " in sock.recv(4096).split(b"\r\n")[0]
        sock.sendall(bytes([0x82, 0x80 | 126]) + (1000).to_bytes(2, "big") + os.urandom(4) + os.urandom(10))


def _garbage(client) -> None:
    from marine_bringup.harness.foxglove_client import PAUSE, playback_request

    for frame in (
        os.urandom(64),
        b"\x01" + os.urandom(40),  # client message data on a channel it never advertised
        b"",
        "not json",
        '{"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 99999}]}',
        '{"op": "no such op"}',
        '{"op": "advertise", "channels": [{"id": 1, "topic": "/tau", "encoding": "cdr", '
        '"schemaName": "geometry_msgs/msg/Wrench"}]}',  # a publisher into the graph: refused
        playback_request(PAUSE, 1.0, 0),  # a live run has no playback control
    ):
        try:
            client.send(frame)
        except Exception:  # the server may close on garbage; that is its right
            break


@pytest.mark.parametrize("kind", ["never_reads", "disconnects_mid_message", "sends_garbage"])
def test_a_bad_client_leaves_the_run_unharmed(tmp_path, kind):
    from marine_bringup.harness.foxglove_client import FoxgloveClient

    port, thread, result = start_live_run(tmp_path, 6.0)
    url = f"ws://127.0.0.1:{port}"
    good = FoxgloveClient(url, ["/odom"]).start()
    assert good.wait_for(lambda: len(good.messages["/odom"]) >= 100, 60.0), good.error
    if kind == "never_reads":  # every topic, a 4 kB receive buffer, never read
        bad = FoxgloveClient(url, None, read=False, receive_buffer=4096).start()
    elif kind == "disconnects_mid_message":
        _half_a_frame_then_gone(port)
        bad = FoxgloveClient(url, None).start()  # every topic, then gone while the server sends
        bad.wait_for(lambda: sum(map(len, bad.messages.values())) >= 200, 10.0)
        bad.abort()
    else:
        bad = FoxgloveClient(url, ["/odom"]).start()
        bad.wait_for(lambda: bad.messages["/odom"], 10.0)
        _garbage(bad)
    thread.join(timeout=120.0)
    last_heard = good.messages["/odom"][-1][0] / 1e9
    good.close()
    if kind != "disconnects_mid_message":
        bad.close()
    run = result["r"]
    assert run.exit_code == 0, run.reason  # 7 if the garbage had made a publisher of the view
    assert_counts_consistent(run.metrics)
    assert "live_view" not in run.killed
    assert last_heard >= 5.0, f"the good client heard the run until t = {last_heard:.2f} s only"
    log = (run.out_dir / "logs" / "live_view.log").read_text()
    assert "Traceback" not in log and "Callback failed" not in log, log[-2000:]
    assert "the live view exited" not in (run.out_dir / "logs" / "run_scenario.log").read_text()
