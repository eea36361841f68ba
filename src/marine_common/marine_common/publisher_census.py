"""Who publishes a node's inputs, counted against the topic registry: strangers on the loop.

The topic registry names the graph nodes that publish each topic, one
publisher each. A node that takes a topic looks at the topic's publisher
endpoints (node name and GID) from time to time; each endpoint is either one
of the registry's (while that name has fewer endpoints than the registry
gives it), one of an allow-list of second sources, or a stranger. Counting
finds a stranger that took a graph node's name (ROS allows duplicate names):
``ship_controller`` with two /tau endpoints where the registry has one.

Which of two same-named endpoints is the stranger cannot be told from the
graph: the one seen first is taken as the graph's. The run is contaminated
either way, and a stranger stays counted after it leaves (what it published
was taken).

An endpoint is often discovered before the name of its node (ROS sends the
node names of a participant apart from its endpoints): until then it has the
rmw's placeholder name and is left for ``UNNAMED_GRACE_S``; one that still
has no name (a DDS writer that is no ROS node) is then a stranger.

Pure: endpoints come in as (fully qualified node name, GID bytes), with the
time of the look.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from marine_common.configs import param

UNNAMED = "_NODE_NAMESPACE_UNKNOWN_/_NODE_NAME_UNKNOWN_"  # the rmw's name of a node not yet discovered
UNNAMED_GRACE_S = 0.5  # s an endpoint without a node name waits for it before it counts as a stranger
POLICIES = ("stop", "warn")  # stop: the orchestrator ends the run; warn: it goes on, marked contaminated


@dataclass(frozen=True)
class ForeignPublisherConfig:
    """What a loop node does about strangers on the topics it takes (every loop node declares these)."""

    foreign_publisher_policy: str = param(
        "stop",
        "A publisher the topic registry does not know on a topic this node takes: stop (the orchestrator ends "
        "the run) or warn (the run goes on, its results marked contaminated)",
    )
    foreign_publisher_allow: tuple[str, ...] = param(
        (),
        "Node names allowed to publish the topics this node takes besides the graph's (a joystick, a DP "
        "operator station)",
    )


def node_names(value: Any) -> list[str]:
    """An allow-list as given (ValueError unless a list of non-empty node names); a YAML ``[]``
    reaches a node as "not set" (None): empty."""
    if value is None:
        return []
    if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
        raise ValueError(f"expected a list of node names, got {value!r}")
    if not all(isinstance(v, str) and v.strip("/") for v in value):
        raise ValueError(f"expected non-empty node names, got {value!r}")
    return list(value)


def qualified(name: str, namespace: str = "/") -> str:
    """The fully qualified node name: ``/ns/name``; a name given with its leading slash stays."""
    if name.startswith("/"):
        return name
    return f"{namespace.rstrip('/')}/{name}"


@dataclass(frozen=True)
class Stranger:
    topic: str
    node: str  # fully qualified node name
    gid: str  # endpoint GID, hex
    duplicate: bool  # it took the name of one of the registry's publishers

    def describe(self) -> str:
        why = " (a second publisher under a graph node's name)" if self.duplicate else ""
        return f"{self.node} on {self.topic}{why}"


class PublisherCensus:
    """The publishers of a node's input topics, counted against ``expected``.

    ``expected``: topic -> node names of its registry publishers (one endpoint each);
    ``allowed``: node names that may publish any of them besides.
    """

    def __init__(self, expected: Mapping[str, Iterable[str]], allowed: Iterable[str] = ()) -> None:
        self._expected = {topic: Counter(qualified(n) for n in names) for topic, names in expected.items()}
        self._allowed = {qualified(n) for n in allowed}
        self._known: dict[str, dict[bytes, str]] = {topic: {} for topic in self._expected}  # gid -> node
        self.strangers: list[Stranger] = []  # every stranger seen, in the order found
        self._stranger_gids: set[tuple[str, bytes]] = set()
        self._unnamed_since: dict[bytes, float] = {}  # gid -> when first seen without a node name
        self.second_sources: list[tuple[str, str]] = []  # (topic, node) of each allowed endpoint seen

    @property
    def topics(self) -> tuple[str, ...]:
        return tuple(self._expected)

    def count(self, topic: str, endpoints: Iterable[tuple[str, bytes]], now_s: float) -> list[Stranger]:
        """The strangers among ``topic``'s publisher ``endpoints``, looked at ``now_s`` (s, any
        monotonic clock), not reported before."""
        known, expected = self._known[topic], self._expected[topic]
        found = []
        for node, gid in endpoints:
            if gid in known or (topic, gid) in self._stranger_gids:
                continue
            if node == UNNAMED and now_s - self._unnamed_since.setdefault(gid, now_s) < UNNAMED_GRACE_S:
                continue
            if node in self._allowed and not expected[node]:
                known[gid] = node
                self.second_sources.append((topic, node))
                continue
            if node in self._allowed or sum(1 for n in known.values() if n == node) < expected[node]:
                known[gid] = node
                continue
            stranger = Stranger(topic, node, gid.hex(), duplicate=expected[node] > 0)
            self._stranger_gids.add((topic, gid))
            self.strangers.append(stranger)
            found.append(stranger)
        return found

    def describe(self) -> str:
        """Every stranger seen, for /diagnostics and the summary ("" when none)."""
        return "; ".join(s.describe() for s in self.strangers)
