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
from marine_bringup.nodes.topic_writers import Taken, TopicWriters
from marine_common.ros.cdr import typestore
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
from marine_common.ros.topics import BY_NAME, CLOCK, message_class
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


def parse_topics(entries: list[str]) -> list[tuple[str, str]]:
    """[(topic, 'pkg/msg/Type')] of 'topic:type' entries (ConfigurationError naming a bad one)."""
    topics = []
    for entry in entries:
        topic, _, msgtype = entry.partition(":")
        if not topic.startswith("/") or not msgtype:
            raise ConfigurationError(f"topics: expected '/topic:pkg/msg/Type', got {entry!r}")
        topics.append((topic, msgtype))
    return topics


class RecorderNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("recorder", **kwargs)
        self.params = ParameterSet(self, SPECS, RecorderConfig)
        self.config: RecorderConfig = self.params.config
        if not self.config.output:
            raise ConfigurationError("output: a bag directory is required")
        topics = parse_topics(list(self.config.topics))
        self.bag = BagOnDisk(Path(self.config.output), self.config.ballast_bytes)
        self.taken = Taken({topic: 0 for topic, _ in topics}, set())
        self._writers = TopicWriters(
            self.bag, self.taken, StatusEvents(emit, self.taken.foreign_topics), self._stopped_recording
        )
        self._subs = [self._subscribe(topic, msgtype, typestore()) for topic, msgtype in topics]
        self._ready = False
        self._wall0 = time.monotonic()
        wall_timer(self, 0.1, self._check_ready)
        wall_timer(self, self.config.space_check_period, self._check_space)
        wall_timer(self, self.config.progress_period, self._progress)
        self.get_logger().info(f"recording {len(topics)} topics to {self.config.output}")

    def _subscribe(self, topic: str, msgtype: str, store: Any):
        """The raw subscription of one topic into its bag connection."""
        try:
            msg_class = message_class(msgtype)
        except (AttributeError, ImportError, ValueError) as exc:
            raise ConfigurationError(f"topics: unknown type {msgtype!r} ({exc})") from None
        conn = self.bag.add_connection(topic, msgtype, store)
        qos = (BY_NAME.get(topic) or CLOCK).qos(self.config.queue_depth)
        return self.create_subscription(msg_class, topic, self._writers.for_topic(topic, conn), qos, raw=True)

    def _check_space(self) -> None:
        """Stop recording, and close the bag, once the disk's free space (the ballast's included) falls
        below the reserve: checked as the bag grows, so that closing it and the report still fit. A
        disk filled faster than this is caught at the write that fails (``bag_disk.py``)."""
        if not self.bag.recording:
            return
        free = self.bag.free_bytes()
        if free >= self.config.reserve_bytes:
            return
        reserve = self.config.reserve_bytes / 1e6
        self.bag.stop(f"disk nearly full ({free / 1e6:.1f} MB free, {reserve:.1f} MB kept in reserve)")
        self._writers.stopped()

    def _stopped_recording(self) -> None:
        """The bag stopped recording (its reserve reached, or a write failed): said once, logged and
        told to the orchestrator, with whether the bag needs recovering."""
        stopped, t, kept = self.bag.stopped, self.taken.now_ns / 1e9, sum(self.taken.counts.values())
        free = shutil.disk_usage(self.config.output).free if Path(self.config.output).exists() else 0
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
        taken = self.taken
        t = taken.now_ns / 1e9 if taken.first_clock is not None else None
        error = None
        if taken.last_state is not None:
            e = deserialize_message(taken.last_state, ControllerState).eta_error
            error = math.hypot(e[0], e[1])
        emit("progress", t=t, wall=time.monotonic() - self._wall0, position_error=error, counts=self.taken.counts)

    def drain(self, executor: Any) -> None:
        """Take what is queued until ``drain_time`` passes without a message (at most 10 s)."""
        end = time.monotonic() + 10.0
        self.taken.last_message = time.monotonic()
        while time.monotonic() < end and time.monotonic() - self.taken.last_message < self.config.drain_time:
            executor.spin_once(timeout_sec=0.05)

    def on_shutdown(self) -> None:
        if self.bag.recording:
            stopped = self.bag.close()
            if not stopped.closed:
                self.get_logger().error("the bag could not be closed: recover it with --reindex")
        span = wall = None
        first = self.taken.first_clock
        if first is not None:
            span = (self.taken.now_ns - first[0]) / 1e9
            wall = self.taken.last_clock_wall - first[1]
        counts = self.taken.counts
        emit("closed", counts=counts, clock_span_s=span, clock_wall_span_s=wall)
        self.get_logger().info(f"bag closed: {sum(counts.values())} messages {counts}")


def main() -> None:
    main_exit(RecorderNode, "recorder")


if __name__ == "__main__":
    sys.exit(main())
