"""guidance node over real DDS, in-process: pairs a step's state and setpoints, publishes /guidance."""

from __future__ import annotations

import pytest

from marine_common.ros.conversions import set_stamp
from marine_common.ros.topics import CONTROLLER_STATE, GUIDANCE, THRUSTER_SETPOINTS
from marine_msgs.msg import ControllerState, Guidance, ThrusterSetpoint, ThrusterSetpoints
from marine_operator.guidance_node import GuidanceNode

NAMES = ("tunnel", "main_port", "main_starboard")


def test_a_state_and_its_setpoints_give_one_guidance(ros):
    got = ros.collect(Guidance, GUIDANCE.name, GUIDANCE.qos())
    node = ros.add(GuidanceNode)
    states = ros.publisher(ControllerState, CONTROLLER_STATE.name)
    setpoints = ros.publisher(ThrusterSetpoints, THRUSTER_SETPOINTS.name)
    ros.wait_matched(states)
    ros.wait_matched(setpoints)
    for t_ns in (100_000_000, 110_000_000):  # on the 0.1 s grid, then off it
        sp = ThrusterSetpoints(thrusters=[ThrusterSetpoint(name=n) for n in NAMES])
        sp.thrusters[0].force_sway_n = 2.0
        set_stamp(sp.header.stamp, t_ns)
        st = ControllerState(mode="joystick", commanded_by="bridge", eta=[0.05, 0.0, 0.0], setpoint=[0.0, 0.0, 0.0])
        st.tau_commanded.force.y = 2.0
        set_stamp(st.header.stamp, t_ns)
        setpoints.publish(sp)
        states.publish(st)
    ros.wait_for(lambda: got, what="/guidance")
    ros.wait_for(lambda: node.loop.frames >= 1)
    (msg,) = got
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (0, 100_000_000)
    assert msg.mode == "joystick" and msg.commanded_by == "bridge" and list(msg.thruster_names) == list(NAMES)
    assert msg.position_deviation_m == pytest.approx(0.05) and msg.limit_state == Guidance.AMBER
    assert msg.thruster_load[0] > 0.0 and msg.thruster_load[1] == 0.0
    assert msg.thruster_angle_deg[0] == pytest.approx(90.0)  # to starboard, paper convention
    assert 0.0 < msg.command_utilization < 1.0
    (alarm,) = msg.active
    assert alarm.name == "position" and alarm.level == 1 and alarm.cleared_s == -1.0
