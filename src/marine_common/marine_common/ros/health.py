"""Counting and reporting what a node rejected or had to work around.

Every rejected input is counted by kind and logged with a reason, throttled
per kind so that a flood of bad messages does not flood the log. The counts
are published on ``/diagnostics`` (diagnostic_msgs/DiagnosticArray, the
standard ROS type) once a second of wall time and once more at shutdown.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

from marine_common.notices import Notices
from marine_common.publisher_census import ForeignPublisherConfig
from marine_common.ros.conversions import set_stamp
from marine_common.ros.matching import unmatched
from marine_common.ros.publisher_watch import PublisherWatch
from marine_common.ros.runtime import released, wall_timer
from marine_common.ros.topics import DIAGNOSTICS, Topic

MATCHED_KEY = "endpoints_matched"  # /diagnostics key: every loop topic's graph peers matched (matching.py)
WORKERS_READY_KEY = "workers_ready"  # /diagnostics key of a node whose worker processes must start first
ALARM_PREFIX = "alarm."  # /diagnostics keys of the alarms in force, each with what is wrong
WARNING_PREFIX = "warning."  # /diagnostics keys of the warnings in force (a WARN status while any holds)
FINAL_KEY = "final"  # /diagnostics key, "true" on the counts a node publishes at shutdown (its last)
FINAL_HOLD_S = 1.0  # wall s a node waits, at most, for its final counts to be acknowledged or released
ACK_SLICE_S = 0.01  # wall s of one wait for the acknowledgement, between looks at the release
MATCH_CHECK_S = 0.05  # wall s between checks of the endpoints' matching, until matched
MATCH_FAST_S = 30.0  # wall s of those checks after the node starts


def alarms_in(values: dict[str, str]) -> dict[str, str]:
    """The alarms in force in a node's /diagnostics key-values: kind -> what is wrong."""
    return {k[len(ALARM_PREFIX) :]: v for k, v in values.items() if k.startswith(ALARM_PREFIX)}


class NodeHealth:
    """Counters of a node, with throttled logging and /diagnostics publication."""

    def __init__(self, node: Node, *, period_s: float = 1.0, throttle_s: float = 2.0) -> None:
        self._node = node
        self._throttle_s = throttle_s
        self._last_log: dict[str, float] = {}
        self.rejected: Counter[str] = Counter()
        self.events: Counter[str] = Counter()
        self.published: Counter[str] = Counter()  # topic -> messages published
        # more key-values of the node's own (e.g. running figures), read at each publication
        self.extra_values: Callable[[], dict[str, str]] | None = None
        # the time (ns) a publication is stamped with; None: the node's clock (a node that takes its
        # time from its inputs' stamps gives it here)
        self.stamp_ns: Callable[[], int] | None = None
        self._pub = node.create_publisher(DiagnosticArray, DIAGNOSTICS.name, DIAGNOSTICS.qos())
        self._timer = wall_timer(node, period_s, self.publish)
        # Whether every loop topic's graph peers are matched (matching.py): checked every MATCH_CHECK_S
        # for the first MATCH_FAST_S, published at once when they are (MATCHED_KEY); after that
        # (a node run without the rest of the graph) only at each publication.
        self.matched = False
        self._match_until = time.monotonic() + MATCH_FAST_S
        self._matching_over = False
        self._match_timer = wall_timer(node, MATCH_CHECK_S, self._check_matched)
        self.watch: PublisherWatch | None = None
        self.alarms: dict[str, str] = {}  # kind -> what is wrong now: the status is an ERROR while any holds
        self.warnings: dict[str, str] = {}  # kind -> what to watch now: at least a WARN while any holds

    def watch_publishers(self, config: ForeignPublisherConfig) -> None:
        """Watch who publishes the topics this node takes (``publisher_watch.py``), with the node's
        ``foreign_publisher_policy`` and ``foreign_publisher_allow``."""
        self.watch = PublisherWatch(
            self._node,
            config.foreign_publisher_policy,
            config.foreign_publisher_allow,
            self._now_ns,
            self._on_strangers,
        )

    def _on_strangers(self, strangers: list) -> None:
        """New strangers on this node's inputs: logged (throttled per topic), counted, and on
        /diagnostics at once."""
        for stranger in strangers:
            self.events["foreign_publishers"] += 1
            if self._throttled("foreign:" + stranger.topic):
                continue  # counted, and on /diagnostics with the others
            self._node.get_logger().error(
                f"foreign publisher: {stranger.describe()}, gid {stranger.gid}; not in the topic registry and "
                f"not allowed (policy {self.watch.policy}): its messages cannot be told from the graph's"
            )
        self.publish()

    def _check_matched(self) -> None:
        # Once done the timer only returns (deadline.py: the nodes' timers are never cancelled).
        if self._matching_over:
            return
        if unmatched(self._node) is None:
            self.matched = self._matching_over = True
            self.publish()
        elif time.monotonic() > self._match_until:
            self._matching_over = True

    @property
    def rejected_total(self) -> int:
        return sum(self.rejected.values())

    def _throttled(self, key: str) -> bool:
        now = time.monotonic()
        if now - self._last_log.get(key, -1e9) < self._throttle_s:
            return True
        self._last_log[key] = now
        return False

    def reject(self, kind: str, reason: str) -> None:
        """Count a rejected input of ``kind`` and log why (throttled per kind)."""
        self.rejected[kind] += 1
        if not self._throttled("reject:" + kind):
            self._node.get_logger().warning(f"rejected {kind}: {reason} ({self.rejected[kind]} {kind} rejected so far)")

    def event(self, kind: str, message: str | None = None) -> None:
        """Count an event (clipping, timeout, fallback); log ``message`` throttled if given."""
        self.events[kind] += 1
        if message is not None and not self._throttled("event:" + kind):
            self._node.get_logger().warning(f"{message} ({self.events[kind]} so far)")

    def tell(self, notices: Notices) -> None:
        """What a core asked for: its events counted (messages logged, throttled), its lines logged."""
        for kind, message in notices.events:
            self.event(kind, message)
        for line in notices.infos:
            self._node.get_logger().info(line)
        for line in notices.warnings:
            self._node.get_logger().warning(line)
        for line in notices.errors:
            self._node.get_logger().error(line)

    def set_alarm(self, kind: str, text: str | None) -> None:
        """An alarm of ``kind`` in force (``text``) or over (None); a change is on /diagnostics at once."""
        self._set(self.alarms, kind, text)

    def set_warning(self, kind: str, text: str | None) -> None:
        """A warning of ``kind`` in force (``text``) or over (None), as :meth:`set_alarm`."""
        self._set(self.warnings, kind, text)

    def _set(self, held: dict[str, str], kind: str, text: str | None) -> None:
        if held.get(kind) == text:
            return
        if text is None:
            del held[kind]
        else:
            held[kind] = text
        self.publish()

    def publisher(self, topic: Topic) -> CountingPublisher:
        """A publisher of ``topic`` (registry type and QoS) whose messages are counted in ``published``."""
        publisher = self._node.create_publisher(topic.msg_class(), topic.name, topic.qos())
        return CountingPublisher(publisher, topic.name, self.published)

    def publish_final(self, hold_s: float = FINAL_HOLD_S) -> None:
        """Publish the counters once more, marked final (``FINAL_KEY``), and stay until every reader
        has acknowledged them, a second stop signal releases the node (``runtime.released``), or
        ``hold_s`` passes.

        In one process (composed) the acknowledgement is immediate. Across processes Fast DDS
        acknowledges at the writer's next periodic heartbeat, seconds away, and a sample whose
        writer process is gone is lost to a reader that had not yet taken it (a recorder stalled
        for 0.5 s lost every node's final counts). The orchestrator therefore releases the nodes
        once the recorder reports their final counts taken (``processes.stop_graph``); the
        ``hold_s`` bound is for a node stopped by hand with no one to release it.
        """
        from rclpy.duration import Duration

        self.publish(final=True)
        end = time.monotonic() + hold_s
        slice_ = Duration(seconds=ACK_SLICE_S)
        while not self._pub.wait_for_all_acked(slice_) and not released() and time.monotonic() < end:
            pass

    def finish(self, summary: str = "stopped") -> None:
        """At shutdown: the final /diagnostics and one log line with the counts."""
        self.publish_final()
        self._node.get_logger().info(f"{summary}; rejected {dict(self.rejected)}, events {dict(self.events)}")

    def publish(self, final: bool = False) -> None:
        """The counters on /diagnostics; ``final``: the last ones, at shutdown (``FINAL_KEY``)."""
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if self.rejected_total else DiagnosticStatus.OK,
            name=self._node.get_fully_qualified_name(),
            message=f"{self.rejected_total} inputs rejected",
            hardware_id=self._node.get_name(),
        )
        if not self.matched and self._matching_over:
            self.matched = unmatched(self._node) is None
        values = [
            KeyValue(key="rejected_total", value=str(self.rejected_total)),
            KeyValue(key=MATCHED_KEY, value=str(self.matched).lower()),
        ]
        values += [KeyValue(key=f"rejected.{k}", value=str(v)) for k, v in sorted(self.rejected.items())]
        values += [KeyValue(key=f"events.{k}", value=str(v)) for k, v in sorted(self.events.items())]
        values += [KeyValue(key=f"published.{k}", value=str(v)) for k, v in sorted(self.published.items())]
        if final:
            values.append(KeyValue(key=FINAL_KEY, value="true"))
        if self.extra_values is not None:
            values += [KeyValue(key=k, value=v) for k, v in self.extra_values().items()]
        if self.warnings:
            status.level = max(status.level, DiagnosticStatus.WARN)
            status.message += "; " + "; ".join(self.warnings.values())
            values += [KeyValue(key=f"{WARNING_PREFIX}{k}", value=v) for k, v in sorted(self.warnings.items())]
        if self.alarms:
            status.level = DiagnosticStatus.ERROR
            status.message += "; " + "; ".join(self.alarms.values())
            values += [KeyValue(key=f"{ALARM_PREFIX}{k}", value=v) for k, v in sorted(self.alarms.items())]
        if self.watch is not None:
            values += [KeyValue(key=k, value=v) for k, v in self.watch.values().items()]
            if self.watch.since_ns is not None:
                status.level = DiagnosticStatus.ERROR
                status.message += f"; foreign publishers: {self.watch.census.describe()}"
        status.values = values
        msg = DiagnosticArray(status=[status])
        set_stamp(msg.header.stamp, self._now_ns())
        self._pub.publish(msg)

    def _now_ns(self) -> int:
        """The time the node's reports are stamped with (ns): ``stamp_ns`` or the node's clock."""
        if self.stamp_ns is None:
            return self._node.get_clock().now().nanoseconds
        return self.stamp_ns()


class CountingPublisher:
    """A publisher that counts what it publishes (for "nothing lost" checks against the bag)."""

    def __init__(self, publisher, topic: str, counter: Counter) -> None:
        self._publish = publisher.publish
        self.publisher = publisher
        self._topic = topic
        self._counter = counter

    def publish(self, msg) -> None:
        self._publish(msg)
        self._counter[self._topic] += 1
