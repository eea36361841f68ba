"""A wall deadline expires once after its timeout, not when disarmed, and arming again replaces it."""

from __future__ import annotations

import time

import pytest
import rclpy

from marine_common.ros.deadline import CHECKS_PER_TIMEOUT, WallDeadline


def test_a_deadline_expires_once_after_its_timeout_and_never_when_disarmed(ros):
    node = ros.add(lambda **kw: rclpy.create_node("waiting", **kw))
    expired: list[float] = []
    deadline = WallDeadline(node, 0.05, lambda: expired.append(time.monotonic()))
    start = time.monotonic()
    deadline.arm(0.2)
    ros.wait_for(lambda: expired, what="the expiry")
    # At the check nearest the deadline: never more than half a check early (how late it may be
    # is the scheduler's, on a loaded machine as much as it likes).
    half_check = 0.5 * 0.05 / CHECKS_PER_TIMEOUT
    assert 0.2 - half_check <= expired[0] - start
    assert not deadline.armed
    time.sleep(0.2)
    assert len(expired) == 1  # once per arming

    deadline.arm(0.1)
    deadline.disarm()
    time.sleep(0.3)
    assert len(expired) == 1  # the awaited message came in time

    start = time.monotonic()
    deadline.arm(0.05)
    deadline.arm(0.3)  # the later one replaces it
    ros.wait_for(lambda: len(expired) == 2, what="the replaced deadline's expiry")
    assert expired[1] - start >= 0.3 - half_check


def test_a_new_shortest_timeout_spaces_the_checks_by_it(ros):
    node = ros.add(lambda **kw: rclpy.create_node("waiting", **kw))
    expired: list[float] = []
    deadline = WallDeadline(node, 2.0, lambda: expired.append(time.monotonic()))  # checks every 0.5 s
    assert deadline.check_period_s == pytest.approx(0.5)
    deadline.set_shortest_timeout(0.02)  # every 5 ms from the next check on
    assert deadline.check_period_s == pytest.approx(0.005)
    time.sleep(0.6)
    start = time.monotonic()
    deadline.arm(0.02)
    ros.wait_for(lambda: expired, what="the expiry")
    assert expired[0] - start >= 0.02 - 0.5 * 0.005
