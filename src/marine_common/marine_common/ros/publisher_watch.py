"""A loop node's watch over who publishes the topics it takes (``publisher_census.py``).

Every ``WATCH_PERIOD_S`` of wall time the node reads the publisher endpoints
of each topic the registry has it take (graph introspection: node name,
namespace, endpoint GID) and counts them against the registry. A stranger is
logged, counted as the event ``foreign_publishers`` and reported at once on
/diagnostics (``FOREIGN_KEY`` and the keys below), with the policy the node
was given; the orchestrator acts on it (stop: it ends the run; warn: the run
goes on, its results marked contaminated from ``FOREIGN_SINCE_KEY``).

Detection is not rejection: a geometry_msgs/Wrench carries no sender, and the
message info rclpy gives a callback in Jazzy (source and reception
timestamps, sequence numbers) has no publisher GID, so while a stranger
publishes its messages cannot be told from the graph's own.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from rclpy.node import Node

from marine_common.publisher_census import (
    POLICIES,
    ForeignPublisherConfig,
    PublisherCensus,
    Stranger,
    node_names,
    qualified,
)
from marine_common.ros.parameters import one_of, spec_maker
from marine_common.ros.runtime import wall_timer
from marine_common.ros.topics import TOPICS

WATCH_PERIOD_S = 0.25  # wall s between looks at the publishers (a look costs about 0.15 ms per topic)
FOREIGN_KEY = "foreign_publishers"  # /diagnostics: every stranger seen ("" never published)
FOREIGN_TOPICS_KEY = "foreign_topics"  # /diagnostics: the topics strangers published on, comma-separated
FOREIGN_POLICY_KEY = "foreign_publisher_policy"
SECOND_SOURCES_KEY = "second_sources"  # /diagnostics: the allowed second sources seen, comma-separated topics
FOREIGN_SINCE_KEY = "foreign_since_s"  # sim s of the first stranger: results contaminated from then
FOREIGN_WALL_KEY = "foreign_detected_wall"  # wall clock (Unix s) of the first detection


spec = spec_maker(ForeignPublisherConfig)  # a parameter's default and description: from the config
SPECS = [
    spec("foreign_publisher_policy", one_of(*POLICIES), read_only=True),
    spec("foreign_publisher_allow", node_names, read_only=True),
]
"""The parameters every loop node declares (their defaults: ``ForeignPublisherConfig``)."""


def watched_topics(node_name: str) -> dict[str, tuple[str, ...]]:
    """{topic the registry has ``node_name`` take: the graph nodes that publish it}."""
    return {t.name: t.publishers for t in TOPICS if node_name in t.subscribers and not t.open_publishers}


class PublisherWatch:
    """The census of one node's input topics, looked at every ``WATCH_PERIOD_S``.

    ``now_ns()`` gives the sim time the node stamps its reports with; ``on_found(strangers)`` is
    called with the strangers of each look that found new ones.
    """

    def __init__(
        self,
        node: Node,
        policy: str,
        allow: list[str] | tuple[str, ...],
        now_ns: Callable[[], int],
        on_found: Callable[[list[Stranger]], None],
    ) -> None:
        self._node = node
        self.policy = policy
        self.census = PublisherCensus(watched_topics(node.get_name()), allow)
        self._now_ns = now_ns
        self._on_found = on_found
        self.since_ns: int | None = None
        self.detected_wall: float | None = None
        if self.census.topics:
            self._timer = wall_timer(node, WATCH_PERIOD_S, self.look)

    def look(self) -> None:
        found: list[Stranger] = []
        now = time.monotonic()
        for topic in self.census.topics:
            endpoints = [
                (qualified(i.node_name, i.node_namespace), bytes(i.endpoint_gid))
                for i in self._node.get_publishers_info_by_topic(topic)
            ]
            found += self.census.count(topic, endpoints, now)
        if not found:
            return
        if self.since_ns is None:
            self.since_ns, self.detected_wall = self._now_ns(), time.time()
        self._on_found(found)

    def values(self) -> dict[str, str]:
        """The /diagnostics keys: the topics of allowed second sources once one is seen, the
        strangers once one is."""
        values = {}
        if self.census.second_sources:
            values[SECOND_SOURCES_KEY] = ",".join(sorted({topic for topic, _ in self.census.second_sources}))
        if self.since_ns is None:
            return values
        return {
            **values,
            FOREIGN_KEY: self.census.describe(),
            FOREIGN_TOPICS_KEY: ",".join(sorted({s.topic for s in self.census.strangers})),
            FOREIGN_POLICY_KEY: self.policy,
            FOREIGN_SINCE_KEY: f"{self.since_ns / 1e9:.3f}",
            FOREIGN_WALL_KEY: f"{self.detected_wall:.3f}",
        }


def foreign_fields(values: dict[str, str]) -> dict[str, Any]:
    """What a node's /diagnostics ``values`` say of strangers: publishers, topics, policy, since_s
    (sim s) and detected_wall (Unix s); a value that does not parse (a stranger's own /diagnostics)
    is None."""

    def number(key: str) -> float | None:
        try:
            return float(values[key])
        except (KeyError, ValueError):
            return None

    return {
        "publishers": values.get(FOREIGN_KEY, ""),
        "topics": [t for t in values.get(FOREIGN_TOPICS_KEY, "").split(",") if t],
        "policy": values.get(FOREIGN_POLICY_KEY),
        "since_s": number(FOREIGN_SINCE_KEY),
        "detected_wall": number(FOREIGN_WALL_KEY),
    }


def other_sources(values: dict[str, str]) -> set[str]:
    """The topics a node's /diagnostics ``values`` say another publisher than the graph's is on: a
    stranger or an allowed second source (their messages are in the topic's count in a bag)."""
    topics = values.get(FOREIGN_TOPICS_KEY, "").split(",") + values.get(SECOND_SOURCES_KEY, "").split(",")
    return {t for t in topics if t}
