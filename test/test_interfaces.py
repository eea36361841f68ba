"""marine_msgs over real DDS: every message round-trips; the bag's type hashes are ROS 2's own."""

from __future__ import annotations

import json

import numpy as np
import pytest

from marine_common.ros.cdr import marine_msgs_dir, typestore
from marine_msgs.msg import AllocationCapacity, AllocationStatus, ControllerState, ThrusterSetpoint, ThrusterSetpoints


def _setpoints():
    m = ThrusterSetpoints()
    m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id = 12, 340_000_000, "base_link_frd"
    m.thrusters = [
        ThrusterSetpoint(
            name="tunnel",
            type=ThrusterSetpoint.TYPE_FIXED,
            mode="fixed",
            region=0,
            angle_deg=90.0,
            force_n=-2.5,
            force_surge_n=0.0,
            force_sway_n=-2.5,
        ),
        ThrusterSetpoint(
            name="main_port",
            type=ThrusterSetpoint.TYPE_PROPELLER_RUDDER,
            mode="reverse",
            region=1,
            angle_deg=0.0,
            force_n=4.0,
            force_surge_n=-4.0,
            force_sway_n=0.0,
        ),
    ]
    return m


def _status():
    m = AllocationStatus()
    m.header.stamp.sec = 3
    m.tau_achieved.force.x, m.slack.force.x = 1.9, -0.1
    m.slack_norm, m.combination, m.cost, m.solver = 0.1, 2, 12.5, "osqp"
    m.status, m.status_text, m.solve_time_us, m.iterations = AllocationStatus.STATUS_FALLBACK_PREVIOUS, "x", 321.0, 25
    m.max_region_violation_n, m.rejected_inputs = 1e-9, 7
    return m


def _capacity():
    m = AllocationCapacity(thrusters_in_use=["main_port", "main_starboard"], degraded=True)
    m.header.stamp.sec, m.header.frame_id = 3, "base_link_frd"
    m.attainable_min.force.x, m.attainable_max.torque.z = -4.0, 2.5
    return m


def _state():
    m = ControllerState()
    m.header.stamp.nanosec, m.header.frame_id, m.law = 5, "world_ned", "rbfnn"
    for i, field in enumerate(
        ("eta", "eta_d", "eta_d_dot", "eta_error", "e_c", "eta_c_dot", "eta_c_ddot", "f_hat", "anti_windup_state")
    ):
        setattr(m, field, np.array([i, i + 0.5, -i]))
    m.tau_commanded.torque.z, m.limit_shortfall.force.y, m.limit_shortfall_known = 1.5, -2.0, True
    m.weight_norm, m.rejected_inputs = 3.25, 2
    return m


@pytest.mark.parametrize(
    "make, topic", [(_setpoints, "/sp"), (_status, "/status"), (_capacity, "/capacity"), (_state, "/state")]
)
def test_round_trip_over_dds(ros, make, topic):
    sent = make()
    received = ros.collect(type(sent), topic)
    pub = ros.publisher(type(sent), topic)
    ros.wait_matched(pub)
    pub.publish(sent)
    ros.wait_for(lambda: received, what=topic)
    assert received[0] == sent


def test_rosbags_type_hashes_match_rosidl():
    store = typestore()
    for name in ("ThrusterSetpoint", "ThrusterSetpoints", "AllocationStatus", "AllocationCapacity", "ControllerState"):
        description = json.loads((marine_msgs_dir() / f"{name}.json").read_text())
        expected = description["type_hashes"][0]["hash_string"]
        assert store.hash_rihs01(f"marine_msgs/msg/{name}") == expected, name


def test_the_allocator_status_codes_are_the_message_constants():
    from thrust_allocator.status import STATUS_NAMES

    constants = {k: getattr(AllocationStatus, k) for k in dir(AllocationStatus) if k.startswith("STATUS_")}
    assert {f"STATUS_{name.upper()}": code for code, name in STATUS_NAMES.items()} == constants
