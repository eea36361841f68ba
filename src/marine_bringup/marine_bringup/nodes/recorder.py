"""recorder node: every topic of the graph into a rosbag2 directory with MCAP storage.

Subscribes to each topic raw (the serialized CDR as published) with
reliable QoS and writes it with the rosbags writer, timestamped with the sim
time: the last /clock it took, as ``ros2 bag record --use-sim-time`` stamps
(read from its own /clock subscription, not through rclpy's time source,
which would take every /clock a second time).
On SIGINT/SIGTERM it takes what is still queued, then closes the bag
(metadata.yaml and the MCAP summary).

For the orchestrator it prints JSON lines on stdout: ``ready`` once every
topic has a matched publisher, ``progress`` periodically (sim time, message
counts, current position error), ``final`` when a node's last /diagnostics
(its counts at shutdown) is written, ``closed`` with the final counts.
"""

from __future__ import annotations

import importlib
import json
import math
import shutil
import sys
import time
from pathlib import Path
from typing import Any

from rclpy.node import Node
from rclpy.serialization import deserialize_message

from marine_bringup.nodes.bag_disk import BagOnDisk
from marine_bringup.nodes.recorder_config import RecorderConfig
from marine_bringup.nodes.status_events import StatusEvents
from marine_common.ros.cdr import decoder, typestore
from marine_common.ros.parameters import (
    ConfigurationError,
    ParameterSet,
    integer,
    positive,
    spec_maker,
    text,
    vector,
)
from marine_common.ros.runtime import main_exit, wall_timer
from marine_common.ros.topics import BY_NAME, CLOCK, CONTROLLER_STATE, DIAGNOSTICS
from marine_msgs.msg import ControllerState

spec = spec_maker(RecorderConfig)  # a parameter's default and description: from the config
SPECS = [
    spec("output", text(), read_only=True),
    spec("topics", vector(None, text()), read_only=True),
    spec("progress_period", positive()),
    spec("drain_time", positive()),
    spec("queue_depth", integer(1)),
    spec("reserve_bytes", integer(0)),
    spec("space_check_period", positive()),
    spec("ballast_bytes", integer(0)),
]


def message_class(msgtype: str) -> type:
    """The Python class of a 'pkg/msg/Type' name."""
    package, kind, name = msgtype.split("/")
    if kind != "msg":
        raise ValueError("not a message type")
    return getattr(importlib.import_module(f"{package}.msg"), name)


_events_pipe_open = [True]


def emit(event: str, **fields: Any) -> None:
    """One JSON event line for the orchestrator on stdout. A pipe whose reader is gone (the
    orchestrator killed) is not the recorder's end: it stops writing events and records on, and
    closes the bag when it is stopped (SIGTERM: its parent's death signal)."""
    if not _events_pipe_open[0]:
        return
    try:
        print(json.dumps({"event": event, **fields}), flush=True)
    except OSError:  # BrokenPipeError, EIO
        _events_pipe_open[0] = False


class RecorderNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("recorder", **kwargs)
        self.params = ParameterSet(self, SPECS)
        if not self.params["output"]:
            raise ConfigurationError("output: a bag directory is required")
        topics = []
        for entry in self.params["topics"]:
            topic, _, msgtype = entry.partition(":")
            if not topic.startswith("/") or not msgtype:
                raise ConfigurationError(f"topics: expected '/topic:pkg/msg/Type', got {entry!r}")
            topics.append((topic, msgtype))
        store = typestore()
        self.bag = BagOnDisk(Path(self.params["output"]), self.params["ballast_bytes"])
        self.counts: dict[str, int] = {}
        # Topics a node reported a stranger or an allowed second source on: one that goes on
        # publishing must not keep the drain at shutdown from ever seeing its quiet time.
        self.foreign_topics: set[str] = set()
        self._status_events = StatusEvents(emit, self.foreign_topics)
        self._subs = []
        depth = self.params["queue_depth"]
        for topic, msgtype in topics:
            try:
                msg_class = message_class(msgtype)
            except (AttributeError, ImportError, ValueError) as exc:
                raise ConfigurationError(f"topics: unknown type {msgtype!r} ({exc})") from None
            conn = self.bag.add_connection(topic, msgtype, store)
            self.counts[topic] = 0
            known = BY_NAME.get(topic)
            qos = (known or CLOCK).qos(depth)
            self._subs.append(self.create_subscription(msg_class, topic, self._writer_for(topic, conn), qos, raw=True))
        self._now_ns = 0  # sim time of the last /clock (ns); 0 before the first
        self._first_clock: tuple[int, float] | None = None  # (sim ns, wall time) of the first /clock
        self._last_clock_wall = 0.0
        self._last_state: bytes | None = None
        self._last_message = time.monotonic()  # of a topic no stranger publishes on (the drain's quiet)
        self._ready = False
        self._told_stop = False  # the recording's stop was told
        self._wall0 = time.monotonic()
        wall_timer(self, 0.1, self._check_ready)
        wall_timer(self, self.params["space_check_period"], self._check_space)
        wall_timer(self, self.params["progress_period"], self._progress)
        self.get_logger().info(f"recording {len(topics)} topics to {self.params['output']}")

    def _writer_for(self, topic: str, conn: Any):
        """The callback of one topic: write the CDR as received, stamped with the sim time.

        The bag time is the last /clock received (what ``use_sim_time`` would make the
        node's clock read, without a Time object per message)."""

        def write(t_ns: int, data: bytes) -> bool:
            if self.bag.write(conn, t_ns, data):
                return True
            if self.bag.stopped is not None and not self._told_stop:  # this write failed
                self._stopped_recording()
            return False

        if topic == CLOCK.name:
            return self._clock_writer(write)
        on_message = self._message_writer(topic, write)
        return self._diagnostics_writer(on_message) if topic == DIAGNOSTICS.name else on_message

    def _clock_writer(self, write):
        """/clock's callback: the sim time of every later message, and the clock's wall span."""
        decode, topic = decoder(CLOCK), CLOCK.name

        def on_clock(data: bytes) -> None:
            c = decode(data).clock
            self._now_ns = c.sec * 1_000_000_000 + c.nanosec
            if not write(self._now_ns, data):
                return
            self.counts[topic] += 1
            self._last_clock_wall = time.monotonic()
            if topic not in self.foreign_topics:
                self._last_message = self._last_clock_wall
            if self._first_clock is None:
                self._first_clock = (self._now_ns, self._last_clock_wall)

        return on_clock

    def _message_writer(self, topic: str, write):
        """Any other topic's callback: counted, and the controller's state kept for the progress."""
        counts, foreign, keep_last = self.counts, self.foreign_topics, topic == CONTROLLER_STATE.name

        def on_message(data: bytes) -> None:
            if not write(self._now_ns, data):
                return
            counts[topic] += 1
            if topic not in foreign:
                self._last_message = time.monotonic()
            if keep_last:
                self._last_state = data

        return on_message

    def _diagnostics_writer(self, on_message):
        """/diagnostics' callback: recorded as any message, then its events told (``status_events``)."""
        decode = decoder(DIAGNOSTICS)

        def on_diagnostics(data: bytes) -> None:
            if not self.bag.recording:
                return
            on_message(data)
            try:
                statuses = decode(data).status
            except ValueError:
                return  # recorded as it came; the report's reader says what it makes of it
            self._status_events.take(statuses, self._now_ns / 1e9)

        return on_diagnostics

    def _check_space(self) -> None:
        """Stop recording, and close the bag, once the disk's free space (the ballast's included) falls
        below the reserve: checked as the bag grows, so that closing it and the report still fit. A
        disk filled faster than this is caught at the write that fails (``bag_disk.py``)."""
        if not self.bag.recording:
            return
        free = self.bag.free_bytes()
        if free >= self.params["reserve_bytes"]:
            return
        reserve = self.params["reserve_bytes"] / 1e6
        self.bag.stop(f"disk nearly full ({free / 1e6:.1f} MB free, {reserve:.1f} MB kept in reserve)")
        self._stopped_recording()

    def _stopped_recording(self) -> None:
        """The bag stopped recording (its reserve reached, or a write failed): said once, logged and
        told to the orchestrator, with whether the bag needs recovering."""
        self._told_stop = True
        stopped, t, kept = self.bag.stopped, self._now_ns / 1e9, sum(self.counts.values())
        free = shutil.disk_usage(self.params["output"]).free if Path(self.params["output"]).exists() else 0
        closed = "bag closed" if stopped.closed else "the bag could not be closed: recover it with --reindex"
        self.get_logger().error(
            f"{stopped.reason}: recording stopped at t = {t:.2f} s with {kept} messages kept; {closed}"
        )
        emit(
            "recording_stopped",
            t=t,
            kept=kept,
            free_bytes=free,
            reason=stopped.reason,
            closed=stopped.closed,
            errno=stopped.errno_name,
        )

    def _check_ready(self) -> None:
        if not self._ready and all(
            s.get_publisher_count() > 0 for s in self._subs if BY_NAME.get(s.topic_name, CLOCK).per_step
        ):
            self._ready = True
            emit("ready", topics=len(self._subs))

    def _progress(self) -> None:
        t = self._now_ns / 1e9 if self._first_clock is not None else None
        error = None
        if self._last_state is not None:
            e = deserialize_message(self._last_state, ControllerState).eta_error
            error = math.hypot(e[0], e[1])
        emit("progress", t=t, wall=time.monotonic() - self._wall0, position_error=error, counts=self.counts)

    def drain(self, executor: Any) -> None:
        """Take what is queued until ``drain_time`` passes without a message (at most 10 s)."""
        end = time.monotonic() + 10.0
        self._last_message = time.monotonic()
        while time.monotonic() < end and time.monotonic() - self._last_message < self.params["drain_time"]:
            executor.spin_once(timeout_sec=0.05)

    def on_shutdown(self) -> None:
        if self.bag.recording:
            stopped = self.bag.close()
            if not stopped.closed:
                self.get_logger().error("the bag could not be closed: recover it with --reindex")
        span = wall = None
        if self._first_clock is not None:
            span = (self._now_ns - self._first_clock[0]) / 1e9
            wall = self._last_clock_wall - self._first_clock[1]
        emit("closed", counts=self.counts, clock_span_s=span, clock_wall_span_s=wall)
        self.get_logger().info(f"bag closed: {sum(self.counts.values())} messages {self.counts}")


def main() -> None:
    main_exit(RecorderNode, "recorder")


if __name__ == "__main__":
    sys.exit(main())
