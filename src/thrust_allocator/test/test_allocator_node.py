"""thrust_allocator node over real DDS, in-process."""

from __future__ import annotations

import time

import numpy as np
import pytest
from geometry_msgs.msg import Wrench
from rclpy.parameter import Parameter
from rclpy.qos import ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from solver_stubs import fail_combination, fail_everything

from marine_common.ros.conversions import ns_to_stamp, stamp_to_ns
from marine_common.ros.topics import ALLOCATION_CAPACITY
from marine_common.thruster_geometry import paper_angle_to_direction
from marine_common.vessel import default_vessel_path, load_vessel
from marine_msgs.msg import AllocationCapacity, AllocationStatus, ThrusterSetpoints
from thrust_allocator.allocator_node import AllocatorNode

VESSEL = load_vessel(default_vessel_path())


def wrench(x, y, n):
    msg = Wrench()
    msg.force.x, msg.force.y, msg.torque.z = float(x), float(y), float(n)
    return msg


@pytest.fixture
def graph(ros):
    setpoints = ros.collect(ThrusterSetpoints, "/thruster_setpoints")
    statuses = ros.collect(AllocationStatus, "/allocation_status")
    node = ros.add(AllocatorNode)
    tau = ros.publisher(Wrench, "/tau")
    clock = ros.publisher(Clock, "/clock")
    ros.wait_matched(tau)
    ros.wait_matched(clock)
    return ros, node, tau, clock, setpoints, statuses


def _answered(status) -> list[float]:
    """The tau [X, Y, N] a status answers: B U - S (eq. (38))."""
    a, s = status.tau_achieved, status.slack
    return [a.force.x - s.force.x, a.force.y - s.force.y, a.torque.z - s.torque.z]


def _in_regions(msg):
    """Largest distance (N) of a published setpoint from the piece it names, from its polar form
    (angle and force, what a thruster driver takes) and the vessel file: independent of the
    allocator's own report and of the message's Cartesian copy."""
    by_name = {t.name: t for t in VESSEL.thrusters}
    worst = 0.0
    for sp in msg.thrusters:
        u = sp.force_n * paper_angle_to_direction(sp.angle_deg)
        np.testing.assert_allclose(u, [sp.force_surge_n, sp.force_sway_n], atol=1e-9)
        worst = max(worst, by_name[sp.name].regions[sp.region].violation(u))
    return worst


def test_topics_types_and_qos(graph):
    ros, node, *_ = graph
    for topic, kind in [
        ("/thruster_setpoints", "marine_msgs/msg/ThrusterSetpoints"),
        ("/allocation_status", "marine_msgs/msg/AllocationStatus"),
    ]:
        ros.wait_for(lambda t=topic: ros.helper.get_publishers_info_by_topic(t), what=topic)
        (info,) = ros.helper.get_publishers_info_by_topic(topic)
        assert info.topic_type == kind and info.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    assert node.get_parameter("solver").value == "osqp"
    assert node.get_parameter("q_diag").value == [100.0, 100.0, 1000.0]
    # The node follows /clock itself: rclpy's time source (use_sim_time) is off, one /clock subscription
    assert node.get_parameter("use_sim_time").value is False
    ros.wait_for(lambda: ros.helper.get_subscriptions_info_by_topic("/clock"), what="/clock subscription")
    assert [i.node_name for i in ros.helper.get_subscriptions_info_by_topic("/clock")] == ["thrust_allocator"]


def test_wrench_in_setpoints_and_status_out_with_matching_stamps(graph):
    ros, node, tau, clock, setpoints, statuses = graph
    clock.publish(Clock(clock=ns_to_stamp(1_230_000_000)))
    ros.wait_for(lambda: node.loop.sim_time_ns == 1_230_000_000, what="sim time")
    tau.publish(wrench(3.0, 1.0, -0.5))
    ros.wait_for(lambda: setpoints and statuses, what="outputs")
    sp, st = setpoints[0], statuses[0]
    assert stamp_to_ns(sp.header.stamp) == stamp_to_ns(st.header.stamp) == 1_230_000_000
    assert [t.name for t in sp.thrusters] == ["tunnel", "main_port", "main_starboard"]
    assert st.status == AllocationStatus.STATUS_OPTIMAL and st.solver == "osqp"
    assert 1 <= st.combination <= 4
    assert _answered(st) == pytest.approx([3.0, 1.0, -0.5])
    u = np.array([[t.force_surge_n, t.force_sway_n] for t in sp.thrusters]).reshape(-1)
    achieved = VESSEL.configuration_matrix @ u
    np.testing.assert_allclose(achieved, [st.tau_achieved.force.x, st.tau_achieved.force.y, st.tau_achieved.torque.z])
    np.testing.assert_allclose(
        achieved - [3.0, 1.0, -0.5], [st.slack.force.x, st.slack.force.y, st.slack.torque.z], atol=1e-12
    )
    assert _in_regions(sp) <= 1e-6
    assert sp.thrusters[0].angle_deg == 90.0 and sp.thrusters[0].type == "fixed"


def test_a_tau_ahead_of_its_clock_is_answered_with_the_step_it_belongs_to(graph):
    # Across hosts a /tau can overtake the /clock of its step: it waits for that tick rather than
    # being stamped with the previous step, which the plant would take for a late duplicate.
    ros, node, tau, clock, setpoints, statuses = graph
    clock.publish(Clock(clock=ns_to_stamp(0)))
    ros.wait_for(lambda: node.loop._stamps.clock_seen, what="the first /clock")
    tau.publish(wrench(0.5, 0.0, 0.0))
    ros.wait_for(lambda: len(setpoints) == len(statuses) == 1, what="the answer of the step at 0")
    tau.publish(wrench(1.0, 0.0, 0.0))  # the 10 ms step's command, before the first tick
    ros.wait_for(lambda: node.health.events["commands_ahead_of_clock"] == 1, what="the first command held")
    clock.publish(Clock(clock=ns_to_stamp(10_000_000)))
    ros.wait_for(lambda: len(setpoints) == len(statuses) == 2, what="the answer of the step at 10 ms")
    assert [stamp_to_ns(m.header.stamp) for m in setpoints] == [0, 10_000_000]
    del setpoints[0], statuses[0]
    tau.publish(wrench(2.0, 0.0, 0.0))  # the 20 ms step's command, before its /clock
    ros.wait_for(lambda: node.health.events["commands_ahead_of_clock"] == 2, what="the command held")
    assert len(setpoints) == 1
    clock.publish(Clock(clock=ns_to_stamp(20_000_000)))
    ros.wait_for(lambda: len(setpoints) == len(statuses) == 2, what="the held command answered")
    assert [stamp_to_ns(m.header.stamp) for m in setpoints] == [10_000_000, 20_000_000]
    assert [stamp_to_ns(m.header.stamp) for m in statuses] == [10_000_000, 20_000_000]
    assert _answered(statuses[1]) == pytest.approx([2.0, 0.0, 0.0])
    # A tick that never comes (the plant paused): answered at the current time after clock_wait.
    tau.publish(wrench(3.0, 0.0, 0.0))
    tau.publish(wrench(4.0, 0.0, 0.0))
    # Setpoints go out before the status: wait for both, or the status may not be in yet.
    ros.wait_for(lambda: len(setpoints) == len(statuses) == 3, timeout=5.0, what="the answer after clock_wait")
    assert stamp_to_ns(setpoints[2].header.stamp) == 20_000_000 and _answered(statuses[2]) == pytest.approx(
        [4.0, 0.0, 0.0]
    )
    assert node.health.events["clock_wait_timeouts"] == 1


def test_bad_wrench_repeats_the_last_setpoints(graph):
    ros, node, tau, clock, setpoints, statuses = graph
    tau.publish(wrench(2.0, -1.0, 0.2))
    ros.wait_for(lambda: len(setpoints) == len(statuses) == 1, what="first setpoints")
    for bad in (wrench(float("nan"), 0, 0), wrench(0, float("inf"), 0), wrench(0, 0, float("-inf"))):
        tau.publish(bad)
    ros.wait_for(lambda: len(setpoints) == len(statuses) == 4, what="answers to the bad wrenches")
    assert node.health.rejected["tau"] == 3
    first = [(t.force_surge_n, t.force_sway_n) for t in setpoints[0].thrusters]
    for msg, status in zip(setpoints[1:], statuses[1:], strict=True):
        assert [(t.force_surge_n, t.force_sway_n) for t in msg.thrusters] == first
        assert status.status == AllocationStatus.STATUS_REJECTED_INPUT
        assert np.isfinite(status.cost) and status.rejected_inputs >= 1


def test_unattainable_tau_goes_into_the_slack(graph):
    ros, node, tau, clock, setpoints, statuses = graph
    tau.publish(wrench(40.0, 0.0, 0.0))
    # Setpoints and status are two topics: either may arrive first.
    ros.wait_for(lambda: setpoints and statuses, what="setpoints and status")
    assert statuses[0].slack_norm > 20.0 and statuses[0].status == AllocationStatus.STATUS_OPTIMAL
    assert _in_regions(setpoints[0]) <= 1e-6


def test_solver_failure_publishes_setpoints_inside_the_regions(graph):
    # Every solve fails on both paths (solver_stubs.py): the least-squares fallback is projected
    # into the regions, and what is published lies in them, as the status says.
    ros, node, tau, clock, setpoints, statuses = graph
    fail_everything(node.allocator)
    for value in ((2.0, 3.0, -1.0), (0.0, 12.0, 0.0), (-8.0, 2.0, 1.5)):
        tau.publish(wrench(*value))
    ros.wait_for(lambda: len(setpoints) == 3 and len(statuses) == 3, what="three answers")
    assert statuses[0].status == AllocationStatus.STATUS_FALLBACK_PROJECTED
    for sp, st in zip(setpoints, statuses, strict=True):
        assert st.status in (AllocationStatus.STATUS_FALLBACK_PROJECTED, AllocationStatus.STATUS_FALLBACK_PREVIOUS)
        assert _in_regions(sp) <= 1e-9
        assert st.max_region_violation_n <= 1e-9
    assert node.health.events["solver_fallbacks"] == 3 and "suboptimal_allocations" not in node.health.events


def test_a_step_not_proven_optimal_is_published_and_counted_as_suboptimal(graph):
    ros, node, tau, clock, setpoints, statuses = graph
    fail_combination(node.allocator, (0, 1, 1), robust_too=False)  # re-solved: still optimal
    tau.publish(wrench(-6.0, 0.0, 0.0))  # astern: the optimum is (0, 1, 1), combination 4
    ros.wait_for(lambda: setpoints and statuses, what="setpoints and status")
    assert statuses[0].status == AllocationStatus.STATUS_OPTIMAL and statuses[0].combination == 4
    assert "re-solved by the robust path: (0, 1, 1)" in statuses[0].status_text
    node.allocator.reset()
    fail_combination(node.allocator, (0, 1, 1), robust_too=True)
    tau.publish(wrench(-6.0, 0.0, 0.0))
    ros.wait_for(lambda: len(setpoints) == 2 and len(statuses) == 2, what="second answer")
    st = statuses[1]
    assert st.status == AllocationStatus.STATUS_SUBOPTIMAL and st.combination != 4
    assert st.status_text.startswith("suboptimal: not solved and not ruled out (0, 1, 1): ")
    assert _in_regions(setpoints[1]) <= 1e-9
    assert node.health.events["suboptimal_allocations"] == 1 and node.health.events["robust_resolves"] == 1


def test_parameters(graph):
    ros, node, tau, clock, setpoints, statuses = graph
    assert node.set_parameters([Parameter("solver", value="daqp")])[0].successful
    assert node.allocator.solver == "daqp"
    for name, value in [
        ("solver", "gurobi"),
        ("q_diag", [1.0, 0.0, 1.0]),
        ("p_diag", [1.0] * 4),
        ("beta", -1.0),
        ("osqp_max_iter", 0),
    ]:
        result = node.set_parameters([Parameter(name, value=value)])[0]
        assert not result.successful and result.reason, name
    assert node.allocator.solver == "daqp"
    tau.publish(wrench(1.0, 1.0, 0.0))
    ros.wait_for(lambda: statuses and statuses[-1].solver == "daqp", what="daqp status")


def test_set_thruster_state_service_takes_a_thruster_out_and_back(graph):
    from marine_msgs.srv import SetThrusterState

    ros, node, tau, clock, setpoints, statuses = graph
    capacities = ros.collect(AllocationCapacity, "/allocation_capacity", ALLOCATION_CAPACITY.qos(10))
    ros.wait_for(lambda: capacities, what="the capacity announced at start (latched)")
    assert not capacities[0].degraded and list(capacities[0].thrusters_in_use) == list(VESSEL.thruster_names)
    client = ros.helper.create_client(SetThrusterState, "/thrust_allocator/set_thruster_state")
    assert client.wait_for_service(timeout_sec=5.0)

    def call(thruster, state, factor=0.0):
        result = client.call(SetThrusterState.Request(thruster=thruster, state=state, factor=factor), timeout_sec=5.0)
        assert result is not None
        return result

    def allocate(x, y, n):
        before = len(setpoints)
        tau.publish(wrench(x, y, n))
        ros.wait_for(lambda: len(setpoints) > before and len(statuses) > before, what="answer")
        return setpoints[-1], statuses[-1]

    sp, st = allocate(0.2, 0.6, 0.1)
    assert abs(sp.thrusters[0].force_n) > 0.01
    done = call("tunnel", "failed")
    assert done.success and list(done.thrusters_in_use) == ["main_port", "main_starboard"]
    sp, st = allocate(0.2, 0.6, 0.1)
    assert sp.thrusters[0].force_n == 0.0
    ros.wait_for(lambda: len(capacities) == 2, what="the capacity without the tunnel")
    out = capacities[-1]
    assert out.degraded and list(out.thrusters_in_use) == ["main_port", "main_starboard"]
    assert out.attainable_max.force.y < capacities[0].attainable_max.force.y
    late = ros.collect(AllocationCapacity, "/allocation_capacity", ALLOCATION_CAPACITY.qos(10))
    ros.wait_for(lambda: late, what="the capacity for a reader that joins later")
    time.sleep(0.3)  # anything older would come with it
    assert len(late) == 1 and late[0] == out  # the one in force, not the history
    for args, why in [
        (("bow", "failed"), "unknown thruster"),
        (("tunnel", "gone"), "one of"),
        (("tunnel", "derated", 1.5), "(0, 1)"),
    ]:
        refused = call(*args)
        assert not refused.success and why in refused.message
    assert call("tunnel", "ok").success
    sp, st = allocate(0.2, 0.6, 0.1)
    assert abs(sp.thrusters[0].force_n) > 0.01
    ros.wait_for(lambda: len(capacities) == 3, what="the capacity back")
    assert not capacities[-1].degraded and list(capacities[-1].thrusters_in_use) == list(VESSEL.thruster_names)
    assert node.health.events["thruster_reconfigurations"] == 2
