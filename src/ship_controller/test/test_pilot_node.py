"""The pilot through the controller node over real DDS, in-process: ~/set_mode, /pilot/command as a
Twist (REP 103), the dead man on sim time in lockstep, and bad pilot input refused and counted."""

from __future__ import annotations

import math

import numpy as np
import pytest
from geometry_msgs.msg import Twist, Wrench
from nav_msgs.msg import Odometry
from rclpy.parameter import Parameter

from marine_common.ros.conversions import fill_odometry, fill_wrench
from marine_common.ros.topics import ALLOCATION_CAPACITY, PILOT_COMMAND
from marine_msgs.msg import AllocationCapacity, ControllerState
from marine_msgs.srv import SetMode
from ship_controller.controller_node import ControllerNode

Y_MAX = 6.4
STEP_NS = 10_000_000


@pytest.fixture
def pilot(ros):
    taus = ros.collect(Wrench, "/tau")
    states = ros.collect(ControllerState, "/controller_state")
    overrides = {
        "anti_windup": False,
        "force_limits_enabled": False,
        "hidden_nodes": 20,
        "reference": "station_keeping",
    }
    node = ros.add(ControllerNode, parameter_overrides=[Parameter(k, value=v) for k, v in overrides.items()])
    odom = ros.publisher(Odometry, "/odom")
    twist = ros.publisher(Twist, PILOT_COMMAND.name, PILOT_COMMAND.qos())
    capacity = ros.publisher(AllocationCapacity, ALLOCATION_CAPACITY.name, ALLOCATION_CAPACITY.qos())
    msg = AllocationCapacity()
    fill_wrench(msg.axis_max, np.array([16.0, Y_MAX, 7.3]))
    fill_wrench(msg.axis_min, np.array([-11.0, -Y_MAX, -7.3]))
    capacity.publish(msg)
    ros.wait_matched(odom)
    ros.wait_matched(twist)
    client = ros.helper.create_client(SetMode, "/ship_controller/set_mode")
    assert client.wait_for_service(timeout_sec=5.0)
    steps = [0]

    def step(n: int = 1) -> None:
        for _ in range(n):
            want = len(taus) + 1
            odom.publish(fill_odometry(Odometry(), steps[0] * STEP_NS, np.zeros(3), np.zeros(3)))
            steps[0] += 1
            ros.wait_for(lambda want=want: len(taus) >= want and len(states) >= want, what="the controller's answer")

    def set_mode(mode: str, station: str = "") -> SetMode.Response:
        result = client.call(SetMode.Request(mode=mode, station=station), timeout_sec=5.0)
        assert result is not None
        return result

    def command(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> None:
        before = node.loop.modes.pilot.accepted + node.loop.pilot_refused + node.loop.pilot_ignored
        msg = Twist()
        msg.linear.x, msg.linear.y, msg.angular.z = x, y, z
        twist.publish(msg)
        seen = lambda: node.loop.modes.pilot.accepted + node.loop.pilot_refused + node.loop.pilot_ignored > before  # noqa: E731
        ros.wait_for(seen, what="the pilot command taken")

    step()
    return ros, node, step, set_mode, command, taus, states


def test_a_mode_switch_by_service_and_a_twist_in_rep_103(pilot):
    ros, node, step, set_mode, command, taus, states = pilot
    refused = set_mode("sail")
    assert not refused.accepted and "unknown mode 'sail'" in refused.reason and refused.mode == "auto_track"
    done = set_mode("joystick")
    assert done.accepted and done.mode == "joystick"
    command(x=0.25, y=-0.5, z=0.5)  # ahead, to starboard (REP 103: y to port), counter-clockwise
    step(100)
    np.testing.assert_allclose([taus[-1].force.x, taus[-1].force.y, taus[-1].torque.z], [4.0, 3.2, -3.65], atol=1e-9)
    last = states[-1]
    assert last.mode == "joystick" and last.commanded_by == "pilot_topic" and last.pilot_refused == 1


def test_the_dead_man_zeroes_the_pilots_force_on_sim_time(pilot):
    ros, node, step, set_mode, command, taus, states = pilot
    set_mode("joystick")
    for _ in range(20):  # 2 s of sim time at one command per 0.1 s
        last_t = (len(taus) - 1) * 0.01  # a command is stamped with the sim time of the last measurement
        command(y=-0.5)
        step(10)
    step(300)
    t = np.arange(len(taus)) * 0.01
    sway = np.array([w.force.y for w in taus])
    assert sway[np.searchsorted(t, last_t + 1.5) - 1] == pytest.approx(0.5 * Y_MAX)  # still fresh at the timeout
    gone = last_t + 1.5 + 0.5 / 2.0 + 0.011  # the timeout plus the ramp from 0.5 at 2 per s
    assert np.all(sway[t >= gone] == 0.0)


def test_bad_pilot_input_is_refused_or_clamped_and_counted(pilot):
    ros, node, step, set_mode, command, taus, states = pilot
    set_mode("joystick")
    for bad in (math.nan, math.inf, -math.inf):
        command(y=bad)
    command(x=1e9)  # clamped to 1
    step(1)
    assert node.loop.pilot_refused == 3 and node.loop.modes.pilot.clamped == 1
    assert node.health.rejected["pilot_command"] == 3
    set_mode("joystick", station="wing")  # another station takes command: the topic's commands are ignored
    command(y=-0.5)
    step(300)
    assert node.loop.pilot_ignored == 1 and taus[-1].force.y == 0.0
    assert states[-1].pilot_ignored == 1 and states[-1].commanded_by == "wing"
