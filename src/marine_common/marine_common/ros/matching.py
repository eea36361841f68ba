"""Whether a node has matched every graph peer it knows of (start-up readiness).

A node that another participant sees on the graph has not necessarily been
matched by every peer yet: discovery announces an endpoint to all at once,
but each participant matches it in its own time, which on a loaded machine
or across hosts can lag by tenths of a second. A loop message sent before
its reader matched is lost (volatile QoS) and the first lockstep step then
waits in vain. So each node says, in its /diagnostics, once every loop topic
it publishes is matched by the graph readers it knows of and every one it
takes by the graph writers, and the orchestrator starts time only then.
"""

from __future__ import annotations

from typing import Any

from marine_common.ros.graph_nodes import RECORDER
from marine_common.ros.topics import BY_NAME


def unmatched(node: Any) -> str | None:
    """What ``node`` still waits for on its loop topics, or None: a graph peer of the registry it
    has not seen yet, or one seen but not matched yet (readers of what it publishes: the topic's
    subscribers and the recorder; writers of what it takes: the topic's publishers)."""
    for publisher in node.publishers:
        topic = BY_NAME.get(publisher.topic_name)
        if topic is not None and topic.per_step:
            infos = node.get_subscriptions_info_by_topic(topic.name)
            waiting = _waiting(
                topic.name, "readers", {*topic.subscribers, RECORDER}, infos, publisher.get_subscription_count()
            )
            if waiting is not None:
                return waiting
    for subscription in node.subscriptions:
        topic = BY_NAME.get(subscription.topic_name)
        if topic is not None and topic.per_step:
            infos = node.get_publishers_info_by_topic(topic.name)
            waiting = _waiting(topic.name, "writers", set(topic.publishers), infos, subscription.get_publisher_count())
            if waiting is not None:
                return waiting
    return None


def _waiting(name: str, kind: str, peers: set[str], infos: list[Any], matched: int) -> str | None:
    seen = [i.node_name for i in infos if i.node_name in peers]
    if missing := peers - set(seen):
        return f"{name}: {kind} of {', '.join(sorted(missing))} not seen yet"
    if matched < len(seen):
        return f"{name}: {matched} of {len(seen)} {kind} matched"
    return None
