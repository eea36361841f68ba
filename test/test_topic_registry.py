"""The topic registry says who publishes and who takes each topic: the loop nodes' own endpoints agree.

The registry drives the start-up matching (``ros/matching.py``) and the
stranger census (``ros/publisher_watch.py``): a node taking a topic the
registry does not name it for would start before that topic matched, and
would not see a stranger publish on it.
"""

from __future__ import annotations

import pytest

from marine_common.ros.graph_nodes import LOOP_NODES, NODES
from marine_common.ros.topics import TOPICS

REGISTERED = {t.name for t in TOPICS}


@pytest.mark.parametrize("name", LOOP_NODES)
def test_each_loop_node_publishes_and_takes_what_the_registry_says(ros, name):
    node = ros.add(NODES[name].load_class())
    published = {p.topic_name for p in node.publishers} & REGISTERED
    taken = {s.topic_name for s in node.subscriptions} & REGISTERED
    # an optional topic (a snapshot: snapshot_period_s is 0 by default) is published only when asked for
    assert published == {t.name for t in TOPICS if name in t.publishers and not t.optional}
    assert taken == {t.name for t in TOPICS if name in t.subscribers}
