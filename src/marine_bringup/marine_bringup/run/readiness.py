"""Waiting until the graph is complete on its domain, then starting time (/marine_sim/start)."""

from __future__ import annotations

import os
import time
from collections.abc import Callable

from marine_common.ros.conversions import status_values
from marine_common.ros.graph_nodes import GUIDANCE, LOOP_NODES, RECORDER
from marine_common.ros.health import MATCHED_KEY, WORKERS_READY_KEY
from marine_common.ros.topics import DIAGNOSTICS, TOPICS

ORCHESTRATOR_NODE = "run_scenario"


def missing_on_graph(node) -> str | None:
    """What is not yet on the graph (a node, a publisher, a subscriber), or None."""
    names = set(node.get_node_names())
    for wanted in (*LOOP_NODES, RECORDER, GUIDANCE):
        if wanted not in names:
            return f"node {wanted}"
    for topic in TOPICS:
        have_pubs = {i.node_name for i in node.get_publishers_info_by_topic(topic.name)}
        have_subs = {i.node_name for i in node.get_subscriptions_info_by_topic(topic.name)}
        if not topic.optional and (missing := set(topic.publishers) - have_pubs):
            return f"publishers of {topic.name}: {sorted(missing)}"
        if missing := {*topic.subscribers, RECORDER} - have_subs:
            return f"subscribers of {topic.name}: {sorted(missing)}"
    return None


def _missing(
    node, said: dict[str, dict[str, bool]], recorder_ready: Callable[[], bool], with_workers: tuple[str, ...]
) -> str | None:
    """What the start still waits for (None: nothing): the graph, the recorder's matches, the loop
    nodes whose own topics have not all matched, or the nodes of ``with_workers`` whose worker
    processes are not ready (a process that starts beside the running loop slows it)."""
    missing = missing_on_graph(node)
    if missing is None and not recorder_ready():
        missing = "the recorder's matches"
    if missing is None and (waiting := [n for n in LOOP_NODES if not said[MATCHED_KEY].get(n)]):
        missing = f"the loop topics of {', '.join(waiting)} to match"
    if missing is None and (waiting := [n for n in with_workers if not said[WORKERS_READY_KEY].get(n)]):
        missing = f"the worker processes of {', '.join(waiting)}"
    return missing


def start_when_ready(
    domain_id: int,
    localhost_only: bool,
    deadline: float,
    problem: Callable[[], str | None],
    recorder_ready: Callable[[], bool],
    with_workers: tuple[str, ...] = (),
) -> tuple[str | None, str]:
    """Wait for the whole graph, the recorder's matches, each graph node's own matches (its
    /diagnostics say ``endpoints_matched``, marine_common/ros/matching.py) and the workers of the
    nodes ``with_workers`` (``workers_ready``), then call /marine_sim/start.

    ``problem()`` names a reason to give up early (a dead child, a signal). Returns
    (None, the start service's message) or (what went wrong, "").
    """
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    # The domain goes to rclpy.init; the discovery range is only read from the environment.
    if localhost_only:
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    context = Context()
    rclpy.init(context=context, domain_id=domain_id, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    missing = "the graph"
    try:
        node = rclpy.create_node(ORCHESTRATOR_NODE, context=context, start_parameter_services=False)
        said: dict[str, dict[str, bool]] = {MATCHED_KEY: {}, WORKERS_READY_KEY: {}}
        node.create_subscription(DiagnosticArray, DIAGNOSTICS.name, lambda m: _take_said(m, said), DIAGNOSTICS.qos())
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        try:
            while time.monotonic() < deadline:
                if (reason := problem()) is not None:
                    return reason, ""
                missing = _missing(node, said, recorder_ready, with_workers)
                if missing is None:
                    return _call_start(node, executor, deadline)
                executor.spin_once(timeout_sec=0.05)
            return f"start-up timed out waiting for {missing}", ""
        finally:
            executor.shutdown(timeout_sec=1.0)
            node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


def _take_said(msg, said: dict[str, dict[str, bool]]) -> None:
    """Each node's readiness keys (``MATCHED_KEY``, ``WORKERS_READY_KEY``) from its /diagnostics."""
    for status in msg.status:
        node, values = status_values(status)
        for key, by_node in said.items():
            if key in values:
                by_node[node] = values[key] == "true"


def _call_start(node, executor, deadline: float) -> tuple[str | None, str]:
    from std_srvs.srv import Trigger

    client = node.create_client(Trigger, "/marine_sim/start")
    if not client.wait_for_service(timeout_sec=max(1.0, deadline - time.monotonic())):
        return "the /marine_sim/start service did not appear", ""
    future = client.call_async(Trigger.Request())
    executor.spin_until_future_complete(future, timeout_sec=10.0)
    if not future.done() or not future.result().success:
        return f"/marine_sim/start failed: {future.result().message if future.done() else 'no answer'}", ""
    return None, future.result().message
