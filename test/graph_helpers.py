"""Helpers of the graph-level tests: short scenarios, independent bag readers."""

from __future__ import annotations

import socket
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "config" / "scenarios"
PAPER = SCENARIOS / "paper_ellipse.yaml"


def scenario(tmp_path: Path, name: str = "short", **changes) -> Path:
    """The paper scenario with ``changes`` (e.g. duration=10.0), written next to the run."""
    data = yaml.safe_load(PAPER.read_text())
    data["name"] = name
    nodes = changes.pop("nodes", {})
    data.update(changes)
    for node, overrides in nodes.items():
        data["nodes"].setdefault(node, {}).setdefault("overrides", {}).update(overrides)
    # Keep the parameter files of the paper scenario, whose paths are relative to it.
    for entry in data["nodes"].values():
        if "params_file" in entry:
            entry["params_file"] = str((PAPER.parent / entry["params_file"]).resolve())
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def variant(
    tmp_path: Path, base: str, duration: float, changes: dict, solver: str | None = None, name: str | None = None
) -> Path:
    """``base`` with ``changes`` (node overrides under ``nodes``), written beside the scenarios' own
    parameter files (its paths are relative to them)."""
    data = yaml.safe_load((SCENARIOS / base).read_text())
    changes = dict(changes)
    for node, overrides in changes.pop("nodes", {}).items():
        data.setdefault("nodes", {}).setdefault(node, {}).setdefault("overrides", {}).update(overrides)
    if solver is not None:
        data.setdefault("nodes", {}).setdefault("thrust_allocator", {}).setdefault("overrides", {})["solver"] = solver
    name = name or f"variant_{Path(base).stem}"
    data.update(changes, duration=duration, name=name)
    for entry in data.get("nodes", {}).values():
        if "params_file" in entry:
            entry["params_file"] = str((SCENARIOS / entry["params_file"]).resolve())
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def graph_poses(bag: Path) -> np.ndarray:
    """(stamp s, x m, y m, heading rad) of every /odom of a bag, the heading back from its
    quaternion as the controller reads it; shape (n, 4)."""
    from marine_bringup.analysis.bag import read_bag
    from marine_common.frames import quaternion_to_yaw

    rows = []
    for _, m in read_bag(bag, ("/odom",))["/odom"]:
        p, q = m.pose.pose.position, m.pose.pose.orientation
        rows.append((stamp_s(m), p.x, p.y, quaternion_to_yaw(q.x, q.y, q.z, q.w)))
    return np.array(rows)


def read_with_rosbags(bag: Path) -> dict[str, list]:
    from marine_bringup.analysis.bag import read_bag

    return read_bag(bag)


def stamp_s(msg) -> float:
    """A stamped message's header stamp in seconds."""
    from marine_common.ros.conversions import stamp_to_ns

    return stamp_to_ns(msg.header.stamp) / 1e9


def odom_poses(bag: Path) -> np.ndarray:
    """(stamp s, x m, y m, heading quaternion z) of every /odom of a bag, in bag order; shape (n, 4)."""
    from marine_bringup.analysis.bag import read_bag

    odom = read_bag(bag, ("/odom",))["/odom"]
    return np.array(
        [(stamp_s(m), m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.orientation.z) for _, m in odom]
    )


def kill_at(child: str, t_s: float, heard_on: str | None = None, written: Path | None = None):
    """(an on_progress callback that SIGKILLs the run's process ``child`` once sim time reaches t_s,
    with ``heard_on``, once the recorder has a message on that topic (a node starved of CPU on a
    loaded machine may not have answered yet), and with ``written``, once that bag folder holds a
    non-empty MCAP file (the recorder writes whole chunks; a slow start may not have filled one by
    t_s); the list that records the sim time it did so)."""
    import os
    import signal

    killed: list[float] = []

    def on_disk() -> bool:
        return written is None or any(f.stat().st_size > 0 for f in written.glob("*.mcap"))

    def on_progress(orch, progress) -> None:
        heard = heard_on is None or (progress.get("counts") or {}).get(heard_on, 0) > 0
        if not killed and heard and (progress.get("t") or 0.0) >= t_s and on_disk():
            os.kill(orch.children[child].proc.pid, signal.SIGKILL)
            killed.append(progress["t"])

    return on_progress, killed


def raw_messages(bag: Path, topics) -> dict[str, list[bytes]]:
    """{topic: [CDR bytes, ...]} in bag order, as published."""
    from rosbags.highlevel import AnyReader

    from marine_common.ros.cdr import typestore

    out: dict[str, list[bytes]] = {t: [] for t in topics}
    with AnyReader([bag], default_typestore=typestore()) as reader:
        conns = [c for c in reader.connections if c.topic in out]
        for conn, _, raw in reader.messages(connections=conns):
            out[conn.topic].append(bytes(raw))
    return out


def loop_messages(bag: Path) -> dict[str, list[bytes]]:
    """Every control-loop message of a bag as published (CDR), for byte-for-byte comparison of two
    lockstep runs; /allocation_status with its solve times (wall and thread CPU) cleared, the
    fields that may differ."""
    from marine_bringup.analysis.bag import LOOP_TOPICS
    from marine_common.ros.cdr import typestore

    store = typestore()
    kind = "marine_msgs/msg/AllocationStatus"

    def without_wall_time(data: bytes) -> bytes:
        msg = store.deserialize_cdr(data, kind)
        msg.solve_time_us = msg.solve_cpu_time_us = 0.0
        return bytes(store.serialize_cdr(msg, kind))

    raw = raw_messages(bag, LOOP_TOPICS)
    raw["/allocation_status"] = [without_wall_time(x) for x in raw["/allocation_status"]]
    return raw


def mcap_summary(bag: Path) -> dict[str, int]:
    """Per-topic message counts from the MCAP summary, and every message decoded by the mcap
    library's own ROS 2 decoder (independent of rosbags)."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    (mcap_file,) = sorted(bag.glob("*.mcap"))
    with open(mcap_file, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None, "no MCAP summary: the bag was not closed"
        counts = {summary.channels[cid].topic: n for cid, n in summary.statistics.channel_message_counts.items()}
        decoded = 0
        for _schema, _channel, _message, ros_msg in reader.iter_decoded_messages():
            assert ros_msg is not None
            decoded += 1
        assert decoded == sum(counts.values())
    return counts


def assert_counts_consistent(metrics: dict) -> None:
    lost = metrics["messages_lost"]
    assert lost, "no published counts"
    assert all(v == 0 for v in lost.values()), lost


def finite_wrenches(messages: dict[str, list], topic: str) -> bool:
    values = [(m.force.x, m.force.y, m.torque.z) for _, m in messages.get(topic, [])]
    return bool(values) and bool(np.all(np.isfinite(values)))


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def by_stamp(bag: Path, topic: str) -> dict[int, bytes]:
    """{header stamp ns: CDR} of a stamped topic of the bag (the last of a stamp)."""

    return {ns: kept[-1] for ns, kept in all_by_stamp(bag, topic).items()}


def all_by_stamp(bag: Path, topic: str) -> dict[int, list[bytes]]:
    """{header stamp ns: [CDR, ...]} of a stamped topic of the bag (the allocator may answer one stamp twice)."""
    from marine_common.ros.cdr import typestore
    from marine_common.ros.conversions import stamp_to_ns
    from marine_common.ros.topics import BY_NAME

    kind = BY_NAME[topic].type_name
    store = typestore()
    out: dict[int, list[bytes]] = {}
    for data in raw_messages(bag, [topic])[topic]:
        out.setdefault(stamp_to_ns(store.deserialize_cdr(data, kind).header.stamp), []).append(data)
    return out


def start_live_run(
    tmp_path: Path,
    name: str,
    duration: float,
    pilot: bool,
    nodes: dict | None = None,
    console_port: int | None = None,
    path: Path | None = None,
    consequence: bool = False,
):
    """A real-time run holding station at the origin (or of scenario ``path``), with a live view on a
    free port (and ``pilot``, its console on ``console_port``; ``consequence``: the online
    consequence analysis), in a thread, once its time runs:
    (port, thread, {"orch": the orchestrator, "t": sim s, "r": result})."""
    import threading
    import time

    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    path = path or scenario(
        tmp_path,
        name=name,
        duration=duration,
        mode="realtime",
        initial_pose=[0.0, 0.0, 0.0],
        reference={"type": "station_keeping", "station_target": [0.0, 0.0, 0.0]},
        nodes={"thrust_allocator": {"solver": "daqp"}, **(nodes or {})},
    )
    port = free_port()
    held: dict = {}
    options = RunOptions(
        path,
        out_dir=tmp_path / "run",
        quiet=True,
        plots=False,
        foxglove=str(port),
        pilot=pilot,
        console_port=console_port,
        mode="realtime",
        duration=duration,
        consequence=consequence,
        on_progress=lambda orch, p: held.update(orch=orch, t=p.get("t") or 0.0),
    )
    thread = threading.Thread(target=lambda: held.update(r=run_scenario(options)), daemon=True)
    thread.start()
    end = time.monotonic() + 60.0
    while held.get("t", 0.0) < 1.0 and time.monotonic() < end and thread.is_alive():
        time.sleep(0.05)
    return port, thread, held
