"""An isolated in-process ROS graph: nodes in their own context and domain, one executor thread.

Used by the node tests (through the ``ros`` fixture of the workspace's
conftest.py) and by the benchmarks that drive a node over real DDS. Each
graph takes a ROS_DOMAIN_ID of its own (a lock file per id, so parallel
processes never share one) with localhost-only discovery, spins its nodes on
a thread, and waits for conditions with deadlines instead of fixed sleeps.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Callable
from typing import Any

TEST_DOMAINS = range(201, 231)


class RosGraph:
    """Nodes of one test in their own context and domain, spun by one executor thread."""

    def __init__(self) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.task import Future

        from marine_bringup.run.domain import DomainLock
        from marine_common.ros.executor import make_executor

        # Read by rcl when the context starts (discovery) and by the logger when rclpy first starts one:
        # set here, when a graph is made, not on import.
        os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        os.environ.setdefault("RCUTILS_COLORIZED_OUTPUT", "0")
        self._lock = DomainLock(None, TEST_DOMAINS)
        self.domain_id = self._lock.domain_id
        self.context = Context()
        rclpy.init(
            context=self.context, domain_id=self.domain_id, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO
        )
        self.executor = make_executor(os.environ.get("MARINE_TEST_EXECUTOR", "events"), context=self.context)
        self.nodes: list[Any] = []
        self._errors: list[BaseException] = []
        self._stop = threading.Event()
        self._stopped = Future()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()
        self.helper = self.add(lambda **kw: rclpy.create_node("test_helper", **kw))

    def _spin(self) -> None:
        from marine_common.ros.runtime import spin_until_stopped

        try:
            spin_until_stopped(self.executor, self._stop.is_set, self._stopped)  # close() ends it
        except Exception as exc:
            if not self._stop.is_set():
                self._errors.append(exc)

    def add(self, factory: Callable[..., Any], **kwargs: Any) -> Any:
        """Create a node with ``factory(context=..., **kwargs)`` and spin it."""
        node = factory(context=self.context, **kwargs)
        self.nodes.append(node)
        self.executor.add_node(node)
        self.executor.wake()
        return node

    def check(self) -> None:
        if self._errors:
            raise self._errors[0]

    def wait_for(self, predicate: Callable[[], bool], timeout: float = 10.0, what: str = "condition") -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.check()
            if predicate():
                return
            time.sleep(0.005)
        self.check()
        raise AssertionError(f"timed out after {timeout} s waiting for {what}")

    def collect(self, msg_type: Any, topic: str, qos: Any = None) -> list[Any]:
        """Messages arriving on ``topic`` from now on, appended to the returned list."""
        from marine_common.ros.qos import control_qos

        received: list[Any] = []
        self.helper.create_subscription(msg_type, topic, received.append, qos or control_qos())
        self.executor.wake()
        return received

    def publisher(self, msg_type: Any, topic: str, qos: Any = None) -> Any:
        from marine_common.ros.qos import control_qos

        return self.helper.create_publisher(msg_type, topic, qos or control_qos())

    def wait_matched(self, publisher: Any, count: int = 1, timeout: float = 10.0) -> None:
        self.wait_for(lambda: publisher.get_subscription_count() >= count, timeout, f"{count} match(es)")

    def close(self) -> None:
        import rclpy

        from marine_common.ros.runtime import request_stop

        self._stop.set()
        request_stop(self.executor, self._stopped)
        self.executor.wake()
        self._thread.join(timeout=2.0)
        for node in self.nodes:
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown(timeout_sec=1.0)
        rclpy.try_shutdown(context=self.context)
        self._lock.release()
