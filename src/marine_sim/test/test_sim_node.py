"""marine_sim node over real DDS, in-process (no launch_testing)."""

from __future__ import annotations

import math
import subprocess
import time

import numpy as np
import pytest
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.parameter import Parameter
from rclpy.qos import ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from marine_common.ros.conversions import stamp_to_ns
from marine_msgs.msg import ThrusterSetpoint, ThrusterSetpoints
from marine_sim.sim_node import SimNode

NAMES = ("tunnel", "main_port", "main_starboard")


def setpoints(stamp, forces, names=NAMES):
    msg = ThrusterSetpoints()
    msg.header.stamp = stamp
    msg.thrusters = [
        ThrusterSetpoint(name=n, force_surge_n=float(f[0]), force_sway_n=float(f[1]))
        for n, f in zip(names, forces, strict=True)
    ]
    return msg


def params(**values):
    return [Parameter(k, value=v) for k, v in values.items()]


def answer_each_step(ros, policy):
    """Answer every /odom with setpoints stamped like it; policy(odom) -> (3, 2) forces."""
    pub = ros.publisher(ThrusterSetpoints, "/thruster_setpoints")
    odoms = []

    def on_odom(msg):
        odoms.append(msg)
        forces = policy(msg)
        if forces is not None:
            pub.publish(setpoints(msg.header.stamp, forces))

    ros.helper.create_subscription(Odometry, "/odom", on_odom, 100)
    ros.executor.wake()
    return pub, odoms


def state(msg):
    p, t = msg.pose.pose, msg.twist.twist
    psi = 2 * math.atan2(p.orientation.z, p.orientation.w)
    return (p.position.x, p.position.y, psi, t.linear.x, t.linear.y, t.angular.z)


def test_topics_types_qos_and_default_parameters(ros):
    node = ros.add(SimNode, parameter_overrides=params(autostart=False))
    ros.wait_for(lambda: ros.helper.get_publishers_info_by_topic("/odom"), what="/odom on the graph")
    for topic, kind in [
        ("/odom", "nav_msgs/msg/Odometry"),
        ("/clock", "rosgraph_msgs/msg/Clock"),
        ("/applied_wrench", "geometry_msgs/msg/WrenchStamped"),
    ]:
        ros.wait_for(lambda t=topic: ros.helper.get_publishers_info_by_topic(t), what=topic)
        (info,) = ros.helper.get_publishers_info_by_topic(topic)
        assert info.topic_type == kind
        assert info.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    (sub,) = ros.helper.get_subscriptions_info_by_topic("/thruster_setpoints")
    assert sub.topic_type == "marine_msgs/msg/ThrusterSetpoints"
    assert node.get_parameter("dt").value == 0.01
    assert node.get_parameter("mode").value == "lockstep"
    assert node.get_parameter("command_timeout").value == 0.5
    assert node.get_parameter("initial_pose").value == pytest.approx([0.0, 0.0, math.pi / 3])


def test_constant_setpoint_accelerates_along_the_heading(ros):
    _, odoms = answer_each_step(ros, lambda m: [(0.0, 0.0), (4.0, 0.0), (4.0, 0.0)])
    ros.add(SimNode, parameter_overrides=params(disturbance="none"))
    ros.wait_for(lambda: len(odoms) >= 300, what="300 steps")
    first, last = state(odoms[0]), state(odoms[299])
    assert last[3] > 0.1  # surging ahead
    heading_of_motion = math.atan2(last[1] - first[1], last[0] - first[0])
    assert heading_of_motion == pytest.approx(math.pi / 3, abs=0.01)  # eta0 heading, NED
    stamps = [stamp_to_ns(m.header.stamp) for m in odoms[:300]]
    assert stamps == [k * 10_000_000 for k in range(300)]


def _lockstep_run(steps=400):
    from conftest import RosGraph

    ros = RosGraph()
    try:

        def policy(msg):
            x, y, psi, u, v, r = state(msg)
            return [(0.0, -4.0 * v - 2.0 * r), (3.0 - 2.0 * u, 0.0), (3.0 - 2.0 * u + r, 0.0)]

        _, odoms = answer_each_step(ros, policy)
        ros.add(SimNode, parameter_overrides=params(disturbance="paper"))
        ros.wait_for(lambda: len(odoms) >= steps, timeout=30.0, what=f"{steps} steps")
        return np.array([state(m) for m in odoms[:steps]])
    finally:
        ros.close()


def test_lockstep_is_bit_identical():
    a, b = _lockstep_run(), _lockstep_run()
    assert np.array_equal(a, b)
    assert np.abs(a[-1, 3]) > 0.01  # it moved


def test_stale_command_gives_zero_thrust_after_the_timeout(ros):
    answered = []

    def policy(msg):
        if len(answered) >= 20:
            return None  # the controller side goes silent
        answered.append(stamp_to_ns(msg.header.stamp))
        return [(0.0, 2.0), (4.0, 0.0), (4.0, 0.0)]

    wrenches = ros.collect(WrenchStamped, "/applied_wrench")
    answer_each_step(ros, policy)
    node = ros.add(
        SimNode, parameter_overrides=params(command_timeout=0.1, lockstep_timeout=0.05, lockstep_degraded_timeout=0.002)
    )
    ros.wait_for(lambda: len(wrenches) >= 60, what="60 applied wrenches")
    last_command = answered[-1]
    for w in wrenches[:60]:
        age = (stamp_to_ns(w.header.stamp) - last_command) / 1e9
        force = abs(w.wrench.force.x) + abs(w.wrench.force.y)
        if age <= 0.1 - 1e-9:
            assert force > 1.0, age
        elif age > 0.1 + 1e-9:
            assert force == 0.0, age
    assert node.health.events["stale_steps"] > 0
    assert node.health.events["lockstep_timeouts"] > 0


def test_bad_setpoints_are_rejected_and_counted_while_odometry_flows(ros):
    odoms = ros.collect(Odometry, "/odom")
    clocks = ros.collect(Clock, "/clock")
    node = ros.add(SimNode, parameter_overrides=params(mode="realtime", real_time_factor=2.0))
    pub = ros.publisher(ThrusterSetpoints, "/thruster_setpoints")
    ros.wait_matched(pub)
    ros.wait_for(lambda: len(clocks) > 5, what="clock")
    now = clocks[-1].clock
    bad = [
        setpoints(now, [(0.0, float("nan")), (1.0, 0.0), (1.0, 0.0)]),
        setpoints(now, [(0.0, 0.0), (float("inf"), 0.0), (1.0, 0.0)]),
        setpoints(now, [(0.0, 0.0), (1.0, 0.0)], names=NAMES[:2]),
        setpoints(now, [(0.0, 0.0)] * 4, names=(*NAMES, "extra")),
        setpoints(now, [(0.0, 0.0)] * 3, names=("tunnel", "main_port", "main_port")),
        setpoints(now, [(0.0, 0.0)] * 3, names=("tunnel", "bow_azimuth", "main_port")),
    ]
    future = Clock().clock
    future.sec = now.sec + 100
    bad.append(setpoints(future, [(0.0, 0.0)] * 3))
    before = len(odoms)
    for msg in bad * 10:
        pub.publish(msg)
    ros.wait_for(lambda: node.health.rejected["setpoints"] >= len(bad) * 10, what="all rejections")
    assert node.health.rejected["setpoints"] == len(bad) * 10
    ros.wait_for(lambda: len(odoms) > before + 20, what="odometry keeps flowing")
    assert all(np.all(np.isfinite(state(m))) for m in odoms)
    assert np.all(np.isfinite(node.plant.state))


def test_reset_service_and_parameter_validation(ros):
    _, odoms = answer_each_step(ros, lambda m: [(0.0, 0.0), (6.0, 0.0), (6.0, 0.0)])
    node = ros.add(SimNode)
    ros.wait_for(lambda: len(odoms) > 200, what="steps")
    assert node.plant.eta[0] != 0.0
    client = ros.helper.create_client(Trigger, "/marine_sim/reset")
    assert client.wait_for_service(timeout_sec=5.0)
    before = len(odoms)
    result = client.call(Trigger.Request(), timeout_sec=5.0)
    assert result is not None and result.success
    ros.wait_for(lambda: len(odoms) > before + 50, what="steps after the reset")
    # Some step right after the reset starts again at the initial pose, at rest.
    assert any(abs(state(m)[0]) < 1e-3 and abs(state(m)[3]) < 0.01 for m in odoms[before:])

    ok = node.set_parameters(params(command_timeout=0.25))[0]
    assert ok.successful and node.get_parameter("command_timeout").value == 0.25
    for name, value in [
        ("command_timeout", -1.0),
        ("command_timeout", float("nan")),
        ("disturbance", "storm"),
        ("initial_pose", [1.0, 2.0]),
        ("dt", 0.02),
    ]:
        result = node.set_parameters(params(**{name: value}))[0]
        assert not result.successful and result.reason
    assert node.get_parameter("command_timeout").value == 0.25
    assert node.get_parameter("dt").value == 0.01


def test_divergence_stops_the_process_non_zero(tmp_path):
    from marine_bringup.run.processes import executable

    result = subprocess.run(
        [
            str(executable("marine_sim", "sim_node")),
            "--ros-args",
            "-p",
            "initial_velocity:=[1000.0, 0.0, 0.0]",
            "-p",
            "lockstep_timeout:=0.01",
        ],
        capture_output=True,
        text=True,
        timeout=30,
        env={**__import__("os").environ, "ROS_DOMAIN_ID": "232"},
    )
    assert result.returncode == 1
    assert "diverged" in result.stderr


def test_invalid_parameter_file_refuses_to_start(tmp_path):
    from marine_bringup.run.processes import executable

    bad = tmp_path / "bad.yaml"
    bad.write_text("/**:\n  ros__parameters:\n    dt: -0.01\n    mode: warp\n")
    result = subprocess.run(
        [str(executable("marine_sim", "sim_node")), "--ros-args", "--params-file", str(bad)],
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert result.returncode == 2
    assert "dt" in result.stderr and "mode" in result.stderr


def test_late_duplicate_answers_do_not_step_the_plant(ros):
    # Over DDS, each step's answer is followed one step later by a duplicate of it (a late,
    # repeated delivery). Only the answer stamped with the step advances it: 50 answers, 50 steps.
    pub = ros.publisher(ThrusterSetpoints, "/thruster_setpoints")
    odoms, answers = [], []

    def on_odom(msg):
        odoms.append(msg)
        if answers:
            pub.publish(answers[-1])  # the previous step's answer again, late
        if len(answers) < 50:
            answers.append(setpoints(msg.header.stamp, [(0.0, 0.5), (2.0, 0.0), (2.0, 0.0)]))
            pub.publish(answers[-1])

    ros.helper.create_subscription(Odometry, "/odom", on_odom, 100)
    ros.executor.wake()
    node = ros.add(SimNode, parameter_overrides=params(lockstep_timeout=5.0))
    ros.wait_for(lambda: len(answers) == 50 and len(odoms) >= 51, timeout=20.0, what="50 answers")
    time.sleep(0.3)  # any extra step would show now
    assert node.plant.step_index == 50 and len(odoms) == 51
    stamps = [stamp_to_ns(m.header.stamp) for m in odoms]
    assert stamps == [k * 10_000_000 for k in range(51)]
    assert node.health.events.get("lockstep_timeouts", 0) == 0
