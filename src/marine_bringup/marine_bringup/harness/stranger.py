"""A stranger on the loop: a node of its own context publishing one message on a graph topic at a
fixed wall rate, as an intruder would (``test/test_strangers.py``, ``scripts/stranger_effect.py``)."""

from __future__ import annotations

import threading
import time
from typing import Any


def join_domain(domain_id: int, name: str) -> tuple[Any, Any]:
    """(a context of its own on domain ``domain_id``, a node ``name`` in it): a visitor to a running
    graph from the test's or the script's process. ``leave`` ends both."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, domain_id=domain_id, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    return context, rclpy.create_node(name, context=context)


def leave(context: Any, node: Any) -> None:
    import rclpy

    node.destroy_node()
    rclpy.try_shutdown(context=context)


class Stranger:
    """Joins domain ``domain_id`` as node ``name`` and publishes ``msg`` (the topic's type; default:
    an empty one) on ``topic`` every ``1 / rate_hz`` wall s until :meth:`close`."""

    def __init__(self, domain_id: int, name: str, topic: str, msg: Any = None, rate_hz: float = 200.0) -> None:
        from marine_common.ros.topics import BY_NAME

        self.context, self.node = join_domain(domain_id, name)
        entry = BY_NAME[topic]
        self.publisher = self.node.create_publisher(entry.msg_class(), topic, entry.qos())
        self.created_wall = time.time()  # Unix s: on the graph from here
        self.sent = 0
        self._msg = msg if msg is not None else entry.msg_class()()
        self._period_s = 1.0 / rate_hz
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._publish, daemon=True)
        self._thread.start()

    def _publish(self) -> None:
        while not self._stop.wait(self._period_s):
            self.publisher.publish(self._msg)
            self.sent += 1

    def close(self) -> None:
        """Stop publishing and leave the graph."""
        self._stop.set()
        self._thread.join(timeout=5)
        leave(self.context, self.node)
