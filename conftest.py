"""Shared test helpers: an isolated in-process ROS graph per test (no launch_testing).

``ros`` gives each test a :class:`marine_bringup.harness.inprocess.RosGraph`: its own
rclpy Context on a ROS_DOMAIN_ID of its own with localhost-only discovery,
the nodes under test spun on an executor thread, waits with deadlines.
"""

from __future__ import annotations

import pytest

from marine_bringup.harness.inprocess import RosGraph


@pytest.fixture
def ros():
    graph = RosGraph()
    try:
        yield graph
    finally:
        graph.close()
