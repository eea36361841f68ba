"""A node is matched once every graph peer of its loop topics is seen and matched (matching.py)."""

from __future__ import annotations

import rclpy
from nav_msgs.msg import Odometry
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from marine_common.ros.matching import unmatched
from marine_common.ros.topics import ODOM


def node_named(name):
    return lambda **kw: rclpy.create_node(name, **kw)


def test_a_loop_topic_waits_for_every_peer_of_the_registry_seen_and_matched(ros):
    plant = ros.add(node_named("marine_sim"))
    plant.create_publisher(Odometry, ODOM.name, ODOM.qos())
    assert unmatched(plant) == "/odom: readers of recorder, ship_controller not seen yet"

    controller = ros.add(node_named("ship_controller"))
    controller.create_subscription(Odometry, ODOM.name, lambda _: None, ODOM.qos())
    ros.wait_for(lambda: unmatched(plant) == "/odom: readers of recorder not seen yet", what="the controller seen")
    assert unmatched(controller) is None  # its one writer, the plant, is seen and matched

    # A reader that asks for more than the writer offers is seen on the graph but never matched.
    recorder = ros.add(node_named("recorder"))
    latched = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    wrong = recorder.create_subscription(Odometry, ODOM.name, lambda _: None, latched)
    ros.wait_for(lambda: unmatched(plant) == "/odom: 1 of 2 readers matched", what="the recorder seen, not matched")

    recorder.destroy_subscription(wrong)
    recorder.create_subscription(Odometry, ODOM.name, lambda _: None, ODOM.qos())
    ros.wait_for(lambda: unmatched(plant) is None, what="every reader matched")
