"""ship_controller node over real DDS, in-process."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Wrench
from nav_msgs.msg import Odometry
from rclpy.parameter import Parameter
from rclpy.qos import ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from marine_common.ros.conversions import fill_odometry, ns_to_stamp, odometry_to_state, stamp_to_ns
from marine_common.ros.qos import diagnostics_qos
from marine_msgs.msg import AllocationStatus, ControllerState
from ship_controller.config import ControllerConfig
from ship_controller.controller import build_controller
from ship_controller.controller_node import ControllerNode


def odom(t_ns, eta=(0.0, 0.0, math.pi / 3), nu=(0.0, 0.0, 0.0)):
    return fill_odometry(Odometry(), t_ns, np.array(eta), np.array(nu))


def params(**values):
    return [Parameter(k, value=v) for k, v in values.items()]


@pytest.fixture
def graph(ros):
    taus = ros.collect(Wrench, "/tau")
    states = ros.collect(ControllerState, "/controller_state")
    node = ros.add(ControllerNode, parameter_overrides=params(anti_windup=False, force_limits_enabled=False))
    pub = ros.publisher(Odometry, "/odom")
    clock = ros.publisher(Clock, "/clock")
    ros.wait_matched(pub)
    return ros, node, pub, clock, taus, states


def test_topics_types_and_qos(graph):
    ros, node, *_ = graph
    ros.wait_for(lambda: ros.helper.get_publishers_info_by_topic("/tau"), what="/tau")
    (tau,) = ros.helper.get_publishers_info_by_topic("/tau")
    assert tau.topic_type == "geometry_msgs/msg/Wrench"
    assert tau.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    (state,) = ros.helper.get_publishers_info_by_topic("/controller_state")
    assert state.topic_type == "marine_msgs/msg/ControllerState"
    subs = {
        i.topic_type
        for t in ("/odom", "/allocation_status")
        for i in ros.helper.get_subscriptions_info_by_topic(t)
        if i.node_name == "ship_controller"
    }
    assert subs == {"nav_msgs/msg/Odometry", "marine_msgs/msg/AllocationStatus"}
    # Time comes from the /odom stamps: no /clock subscription (rclpy's time source is off)
    assert node.get_parameter("use_sim_time").value is False
    assert not [i for i in ros.helper.get_subscriptions_info_by_topic("/clock") if i.node_name == "ship_controller"]
    assert node.get_parameter("hidden_nodes").value == 1000
    assert node.get_parameter("k_c").value == [15.0, 15.0, 15.0]


def test_odometry_in_tau_and_state_out_as_the_core_computes_them(graph):
    # The node's /tau and /controller_state against the core law stepped in-process on the same
    # measurements with the same parameters: the node adds nothing and loses nothing.
    ros, node, pub, clock, taus, states = graph
    diagnostics = ros.collect(DiagnosticArray, "/diagnostics", diagnostics_qos())
    core = build_controller(replace(ControllerConfig(), anti_windup=False, force_limits_enabled=False))
    motion = [(0.01 * k, 0.02 * k, math.pi / 3 - 0.01 * k) for k in range(5)]
    expected = []
    for k, eta in enumerate(motion):
        t_ns = k * 10_000_000
        msg = odom(t_ns, eta=eta, nu=(0.1, -0.05 * k, 0.02))
        clock.publish(Clock(clock=ns_to_stamp(t_ns)))
        pub.publish(msg)
        expected.append(core.step(t_ns / 1e9, *odometry_to_state(msg), None))
        ros.wait_for(lambda k=k: len(states) > k and len(taus) > k, what=f"state and tau {k}")
    assert len(taus) == 5
    assert [stamp_to_ns(s.header.stamp) for s in states] == [k * 10_000_000 for k in range(5)]
    for tau, state, step in zip(taus, states, expected, strict=True):
        out = step.output
        np.testing.assert_allclose([tau.force.x, tau.force.y, tau.torque.z], out.tau, rtol=1e-12, atol=1e-12)
        assert np.abs(out.tau).max() > 1.0  # a real command, not zeros on both sides
        np.testing.assert_allclose(state.e_c, out.e_c, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(state.f_hat, out.f_hat, rtol=1e-12, atol=1e-15)
        assert state.weight_norm == pytest.approx(out.weight_norm, rel=1e-12)
        assert state.tau_commanded.force.x == tau.force.x
        assert state.law == "rbfnn" and state.header.frame_id == "world_ned"
    # Paper scenario at t = 0: eta_d = [0, 2, 0], eta = [0, 0, pi/3].
    np.testing.assert_allclose(states[0].eta_d, [0.0, 2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(states[0].eta_error, [0.0, -2.0, math.pi / 3], atol=1e-12)
    assert states[-1].weight_norm > 0.0 and not states[-1].limit_shortfall_known  # no allocator here
    # Eq. (20) from W = 0: W^T r grows along the errors it was trained on (r > 0), whatever the core says.
    trained = np.sum([s.e_c for s in states[1:]], axis=0)
    assert np.all(np.sign(states[-1].f_hat) == np.sign(trained)) and np.all(np.abs(trained) > 1e-3)
    # /diagnostics (once a wall second) is stamped with the sim time of the last odometry taken
    before = len(diagnostics)
    node.health.publish()
    ros.wait_for(lambda: len(diagnostics) > before, what="/diagnostics")
    assert stamp_to_ns(diagnostics[before].header.stamp) == 4 * 10_000_000


def test_bad_odometry_is_rejected_and_tau_stays_finite(graph):
    ros, node, pub, clock, taus, states = graph
    pub.publish(odom(10_000_000))
    ros.wait_for(lambda: len(taus) == 1, what="first tau")
    bad = []
    m = odom(20_000_000)
    m.pose.pose.position.x = float("nan")
    bad.append(m)
    m = odom(30_000_000)
    m.twist.twist.linear.y = float("inf")
    bad.append(m)
    m = odom(40_000_000)
    m.pose.pose.orientation.z = m.pose.pose.orientation.w = 0.0
    bad.append(m)
    bad.append(odom(10_000_000))  # time not increasing
    bad.append(odom(5_000_000))  # time going backwards
    for msg in bad:
        pub.publish(msg)
    ros.wait_for(lambda: node.health.rejected["odometry"] == len(bad), what="rejections")
    pub.publish(odom(50_000_000))
    # /tau goes out before /controller_state: wait for both before reading the state.
    ros.wait_for(lambda: len(taus) == len(states) == 2, what="second tau and state")
    assert all(np.all(np.isfinite([t.force.x, t.force.y, t.torque.z])) for t in taus)
    assert states[-1].rejected_inputs == len(bad)


def test_parameter_updates(graph):
    ros, node, pub, clock, taus, states = graph
    ok = node.set_parameters(params(k_c=[20, 20, 20]))[0]  # integers are fine for a float list
    assert ok.successful and node.controller.law.k_c.tolist() == [20.0, 20.0, 20.0]
    for name, value in [
        ("k_c", [1.0, 2.0]),
        ("k_c", [1.0, -2.0, 3.0]),
        ("k_eta", [float("nan")] * 3),
        ("sigma", -5.0),
        ("hidden_nodes", 0),
        ("law", "mpc"),
        ("gamma", "fast"),
    ]:
        result = node.set_parameters(params(**{name: value}))[0]
        assert not result.successful and result.reason, (name, value)
    assert node.get_parameter("k_c").value == [20, 20, 20]
    old = node.loop.network
    assert node.set_parameters(params(hidden_nodes=100))[0].successful
    assert node.loop.network is not old and node.loop.network.n_hidden == 100
    assert node.set_parameters(params(seed=7))[0].successful
    assert node.loop.network.seed == 7
    pub.publish(odom(10_000_000))
    ros.wait_for(lambda: len(taus) == 1, what="tau after the rebuild")


def test_waits_for_the_allocation_status_of_the_previous_step(ros):
    taus = ros.collect(Wrench, "/tau")
    states = ros.collect(ControllerState, "/controller_state")
    node = ros.add(ControllerNode, parameter_overrides=params(allocation_wait_timeout=5.0))
    pub = ros.publisher(Odometry, "/odom")
    status = ros.publisher(AllocationStatus, "/allocation_status")
    ros.wait_matched(pub)
    ros.wait_matched(status)
    pub.publish(odom(0))
    ros.wait_for(lambda: len(taus) == 1, what="first tau")
    pub.publish(odom(10_000_000))  # held: no status for t = 0 yet
    import time

    time.sleep(0.2)
    assert len(taus) == 1
    s = AllocationStatus()
    s.header.stamp = ns_to_stamp(0)
    s.limit_shortfall.force.x = -1.5
    status.publish(s)
    ros.wait_for(lambda: len(taus) == len(states) == 2, what="tau and state once the status is in")
    assert states[-1].limit_shortfall_known and states[-1].limit_shortfall.force.x == -1.5
    assert node.health.rejected_total == 0


def test_force_box_without_anti_windup_is_refused(ros):
    # The combination gave a bang-bang limit cycle of about 0.4 m: refused at start-up and at run time.
    from marine_common.ros.parameters import ConfigurationError

    with pytest.raises(ConfigurationError, match="force_limits_enabled true needs anti_windup true"):
        ros.add(ControllerNode, parameter_overrides=params(anti_windup=False))
    node = ros.add(ControllerNode)
    refused = node.set_parameters(params(anti_windup=False))[0]
    assert not refused.successful and "force_limits_enabled" in refused.reason
    assert node.get_parameter("anti_windup").value is True and node.loop.sync.needed
    # Both off, box first: accepted.
    assert node.set_parameters(params(force_limits_enabled=False))[0].successful
    assert node.set_parameters(params(anti_windup=False))[0].successful
    assert node.controller.law.anti_windup is None and node.controller.law.force_limits is None
