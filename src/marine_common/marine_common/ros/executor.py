"""The executor of a node process: rclpy's EventsExecutor, or its SingleThreadedExecutor.

``events`` (default) is ``rclpy.experimental.EventsExecutor``: callbacks are
queued from the middleware's own listeners, so a wake-up costs no wait-set
rebuild in Python. It must be driven in slices with a timeout
(``spin_until_future_complete(future, timeout_sec=...)`` or ``spin_once``) in a
loop, as :func:`marine_common.ros.runtime.spin_until_stopped` does: in rclpy
7.1 (Jazzy) its ``spin()`` polls the clock in C++ while holding the lock of
its event queue, so timers and messages from other processes are never
queued and the loop never returns to Python (a signal is never handled).
``single_threaded`` is rclpy's classic wait-set executor.
"""

from __future__ import annotations

from typing import Any

from rclpy.executors import Executor, SingleThreadedExecutor

EXECUTORS = ("events", "single_threaded")


def make_executor(kind: str, *, context: Any = None) -> Executor:
    """An executor of ``kind`` (one of :data:`EXECUTORS`) on ``context``."""
    if kind == "events":
        from rclpy.experimental import EventsExecutor

        return EventsExecutor(context=context)
    if kind == "single_threaded":
        return SingleThreadedExecutor(context=context)
    raise ValueError(f"unknown executor {kind!r} ({', '.join(EXECUTORS)})")


def is_events_executor(executor: Any) -> bool:
    """True for rclpy's EventsExecutor (a C++ class, not a subclass of rclpy's Executor)."""
    return not isinstance(executor, Executor)
