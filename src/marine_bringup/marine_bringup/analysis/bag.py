"""The graph's topics and reading a run's bag back with rosbags.

The bags are rosbag2 directories (metadata.yaml + MCAP) holding the CDR
each publisher sent, under the real ROS 2 type names; the marine_msgs
definitions come from the installed .msg files, so readers that know only
the bag (Foxglove, PlotJuggler, the mcap ROS 2 decoder) decode it too.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader

from marine_common.finite import all_finite
from marine_common.ros import topics as graph_topics
from marine_common.ros.cdr import typestore
from marine_common.ros.conversions import stamp_to_ns, status_values

# Every topic of the graph with its type, and the control-loop topics (one message per
# lockstep step: the "nothing lost" set), from the one registry.
TOPICS: dict[str, str] = {t.name: t.type_name for t in graph_topics.TOPICS}
LOOP_TOPICS = graph_topics.LOOP_TOPICS


def read_bag(bag_dir: str | Path, topics: tuple[str, ...] | None = None) -> dict[str, list[tuple[int, Any]]]:
    """{topic: [(bag timestamp ns, decoded message), ...]} in bag order."""
    out: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    with AnyReader([Path(bag_dir)], default_typestore=typestore()) as reader:
        conns = [c for c in reader.connections if topics is None or c.topic in topics]
        for conn, timestamp, raw in reader.messages(connections=conns):
            out[conn.topic].append((timestamp, reader.deserialize(raw, conn.msgtype)))
    return dict(out)


def read_bag_or_recover(
    bag_dir: str | Path, topics: tuple[str, ...] | None = None
) -> tuple[dict[str, list[tuple[int, Any]]], dict[str, int], Any]:
    """(messages as ``read_bag``, per-topic counts, None) of a closed bag; of a damaged one (no
    metadata.yaml, an MCAP file without its summary) what a streaming read recovers, with the
    ``bag_recovery.Recovery`` that says how much."""
    from rosbags.highlevel import AnyReaderError

    try:
        return read_bag(bag_dir, topics), message_counts(bag_dir), None
    except (AnyReaderError, FileNotFoundError):
        from marine_bringup.analysis.bag_recovery import recover, recovered_messages

        recovery = recover(bag_dir)
        counts: dict[str, int] = defaultdict(int)
        for channel, _, _ in recovery.messages:
            counts[recovery.topics[channel][0]] += 1
        return recovered_messages(recovery, topics), dict(counts), recovery


def message_counts(bag_dir: str | Path) -> dict[str, int]:
    """Messages per topic from the bag's own index."""
    with AnyReader([Path(bag_dir)], default_typestore=typestore()) as reader:
        counts: dict[str, int] = defaultdict(int)
        for conn in reader.connections:
            counts[conn.topic] += conn.msgcount
        return dict(counts)


def _vec(values: Any) -> np.ndarray:
    return np.asarray(values, dtype=float)


def _series(messages: list[tuple[int, Any]], valid, end_ns: int | None) -> list[tuple[float, Any]]:
    """(stamp s, message) sorted by stamp, keeping only messages ``valid`` accepts, stamped no
    later than the last /clock (``end_ns``) and, for a repeated stamp, the first one recorded:
    a bag may hold messages of other publishers (e.g. a fault-injection test) that the graph
    rejected."""
    seen: set[int] = set()
    out = []
    for _, msg in messages:
        stamp = stamp_to_ns(msg.header.stamp)
        if stamp in seen or (end_ns is not None and stamp > end_ns) or not valid(msg):
            continue
        seen.add(stamp)
        out.append((stamp / 1e9, msg))
    return sorted(out, key=lambda x: x[0])


def _valid_odometry(m: Any) -> bool:
    p, q, t = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist
    return all_finite((p.x, p.y, q.x, q.y, q.z, q.w, t.linear.x, t.linear.y, t.angular.z)) and (
        q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w > 1e-12
    )


def run_arrays(
    messages: dict[str, list[tuple[int, Any]]], thruster_names: tuple[str, ...] | None = None
) -> dict[str, Any]:
    """The recorded signals as arrays keyed by name, each series sorted by its header stamp (s) and
    cut at the last /clock.

    ``thruster_names``: the vessel's thrusters; setpoint messages naming others are left out.
    """
    clocks = [m.clock.sec * 1_000_000_000 + m.clock.nanosec for _, m in messages.get(graph_topics.CLOCK.name, [])]
    end = max(clocks) if clocks else None

    def series(topic: graph_topics.Topic, valid: Callable[[Any], bool] = lambda m: True) -> list[tuple[float, Any]]:
        return _series(messages.get(topic.name, []), valid, end)

    arrays: dict[str, Any] = {}
    arrays.update(_odometry_arrays(series(graph_topics.ODOM, _valid_odometry)))
    arrays.update(_state_arrays(series(graph_topics.CONTROLLER_STATE)))
    arrays.update(_status_arrays(series(graph_topics.ALLOCATION_STATUS)))

    def valid_setpoints(m: Any) -> bool:
        names = tuple(sp.name for sp in m.thrusters)
        return (thruster_names is None or names == thruster_names) and all_finite(
            v for sp in m.thrusters for v in (sp.force_surge_n, sp.force_sway_n, sp.angle_deg, sp.force_n)
        )

    arrays.update(_setpoint_arrays(series(graph_topics.THRUSTER_SETPOINTS, valid_setpoints)))
    states = series(graph_topics.THRUSTER_STATES)
    if states:
        arrays["states_t"] = _vec([t for t, _ in states])
        arrays["states_command_ns"] = np.array([stamp_to_ns(m.command_stamp) for _, m in states], dtype=np.int64)
        arrays["states_in_time"] = np.array([m.command_in_time for _, m in states], dtype=bool)
        arrays["states_commanded"] = np.array([m.commanded for _, m in states], dtype=bool)
    applied = series(graph_topics.APPLIED_WRENCH)
    if applied:
        arrays["applied_t"] = _vec([t for t, _ in applied])
        arrays["applied_tau"] = _vec([_wrench3(m.wrench) for _, m in applied])
    return arrays


def _wrench3(w: Any) -> list[float]:
    """[X, Y, N] of a geometry_msgs/Wrench (N, N, Nm)."""
    return [w.force.x, w.force.y, w.torque.z]


def _odometry_arrays(odom: list[tuple[float, Any]]) -> dict[str, Any]:
    """odom_t, eta [x, y, psi] (m, m, rad) and nu [u, v, r] (m/s, m/s, rad/s) of /odom."""
    if not odom:
        return {}
    from marine_common.frames import quaternion_to_yaw

    def eta(m: Any) -> list[float]:
        p, q = m.pose.pose.position, m.pose.pose.orientation
        return [p.x, p.y, quaternion_to_yaw(q.x, q.y, q.z, q.w)]

    return {
        "odom_t": _vec([t for t, _ in odom]),
        "eta": _vec([eta(m) for _, m in odom]),
        "nu": _vec([[m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.angular.z] for _, m in odom]),
    }


STATE_VECTORS = (
    "eta",
    "eta_d",
    "eta_d_dot",
    "eta_error",
    "e_c",
    "eta_c_dot",
    "eta_c_ddot",
    "f_hat",
    "anti_windup_state",
)


def _state_arrays(state: list[tuple[float, Any]]) -> dict[str, Any]:
    """state_t, state_<field> of /controller_state's vectors, tau_commanded and weight_norm."""
    if not state:
        return {}
    arrays = {"state_t": _vec([t for t, _ in state])}
    for key in STATE_VECTORS:
        arrays[f"state_{key}"] = _vec([getattr(m, key) for _, m in state])
    arrays["tau_commanded"] = _vec([_wrench3(m.tau_commanded) for _, m in state])
    arrays["weight_norm"] = _vec([m.weight_norm for _, m in state])
    arrays["state_mode"] = [m.mode for _, m in state]
    arrays["state_commanded_by"] = [m.commanded_by for _, m in state]
    arrays["state_setpoint"] = _vec([m.setpoint for _, m in state])
    return arrays


def _status_arrays(status: list[tuple[float, Any]]) -> dict[str, Any]:
    """alloc_t and /allocation_status's wrenches and figures."""
    if not status:
        return {}
    arrays = {"alloc_t": _vec([t for t, _ in status])}
    # limit_shortfall is absent from bags recorded before the field existed.
    for key in (k for k in ("tau_achieved", "slack", "limit_shortfall") if hasattr(status[0][1], k)):
        arrays[key] = _vec([_wrench3(getattr(m, key)) for _, m in status])
    for key in (
        "combination",
        "slack_norm",
        "solve_time_us",
        "solve_cpu_time_us",
        "status",
        "max_region_violation_n",
        "cost",
    ):
        arrays[key] = _vec([getattr(m, key) for _, m in status])
    return arrays


def _setpoint_arrays(setpoints: list[tuple[float, Any]]) -> dict[str, Any]:
    """setpoint_t, thruster_names and per thruster its angle, force, pair, mode, region and type."""
    if not setpoints:
        return {}
    names = [sp.name for sp in setpoints[0][1].thrusters]
    arrays: dict[str, Any] = {"setpoint_t": _vec([t for t, _ in setpoints]), "thruster_names": names}
    for i, name in enumerate(names):
        rows = [m.thrusters[i] for _, m in setpoints]
        arrays[f"thruster_{name}"] = {
            "angle_deg": _vec([r.angle_deg for r in rows]),
            "force_n": _vec([r.force_n for r in rows]),
            "u": _vec([[r.force_surge_n, r.force_sway_n] for r in rows]),
            "mode": [r.mode for r in rows],
            "region": _vec([r.region for r in rows]),
            "type": rows[0].type,
        }
    return arrays


def last_diagnostics_from_end(bag_dir: str | Path, nodes: tuple[str, ...]) -> dict[str, dict[str, str]]:
    """What :func:`last_diagnostics` gives for a closed bag, read from its end with mcap's indexed
    reader: only the chunks back to the last /diagnostics of every one of ``nodes`` are read, so
    the cost does not grow with the length of the run."""
    from mcap.reader import make_reader

    from marine_bringup.analysis.bag_recovery import mcap_file

    store = typestore()
    last: dict[str, dict[str, str]] = {}
    with open(mcap_file(Path(bag_dir)), "rb") as stream:
        for schema, _, record in make_reader(stream).iter_messages(
            topics=[graph_topics.DIAGNOSTICS.name], reverse=True
        ):
            for status in store.deserialize_cdr(record.data, schema.name).status:
                last.setdefault(*status_values(status))
            if all(n in last for n in nodes):
                break
    return last


def last_diagnostics(messages: dict[str, list[tuple[int, Any]]]) -> dict[str, dict[str, str]]:
    """{node name: {key: value}} from the last /diagnostics message of each node."""
    last: dict[str, dict[str, str]] = {}
    for _, msg in messages.get(graph_topics.DIAGNOSTICS.name, []):
        for status in msg.status:
            node, values = status_values(status)
            last[node] = values
    return last
