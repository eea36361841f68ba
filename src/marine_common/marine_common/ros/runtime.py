"""Process entry point shared by the nodes: init, spin, clean exit.

* SIGINT and SIGTERM stop the spin loop; the node's ``drain(executor)`` (if
  any, e.g. the recorder taking what is queued) and ``on_shutdown`` (final
  /diagnostics) then run, and the process exits 0.
* An invalid configuration exits 2 with the reasons in the log.
* A :class:`NodeFatalError` raised in a callback (e.g. the plant diverged)
  exits 1 with the reason in the log.
"""

from __future__ import annotations

import signal
import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from marine_common.ros.executor import make_executor
from marine_common.ros.parameters import ConfigurationError

EXIT_OK, EXIT_FATAL, EXIT_CONFIG = 0, 1, 2


def on_sim_time(kwargs: dict) -> dict:
    """Node keyword arguments with use_sim_time=True unless the caller set it (nodes that follow /clock)."""
    from rclpy.parameter import Parameter

    overrides = list(kwargs.pop("parameter_overrides", None) or [])
    if not any(p.name == "use_sim_time" for p in overrides):
        overrides.append(Parameter("use_sim_time", value=True))
    return {**kwargs, "parameter_overrides": overrides}


class NodeFatalError(RuntimeError):
    """The node cannot go on; the process exits non-zero with this reason."""


def run_node(factory: Callable[[], Node], name: str, args: list[str] | None = None) -> int:
    """Create the node with ``factory`` and spin it until a signal or a fatal error."""
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop: list[int] = []

    def on_signal(signum: int, _frame: object) -> None:
        stop.append(signum)

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    logger = get_logger(name)
    code = EXIT_OK
    node = None
    try:
        try:
            node = factory()
        except ConfigurationError as exc:
            logger.error(f"not started: {exc}")
            return EXIT_CONFIG
        executor = make_executor(node.get_parameter("executor").value)
        executor.add_node(node)
        try:
            # The timeout bounds how long a signal waits to be noticed.
            while not stop and rclpy.ok():
                executor.spin_once(timeout_sec=0.1)
        except NodeFatalError as exc:
            logger.fatal(f"stopping: {exc}")
            code = EXIT_FATAL
        except ExternalShutdownException:
            pass
        if stop:
            logger.info(f"{signal.Signals(stop[0]).name} received, shutting down")
        drain = getattr(node, "drain", None)
        if drain is not None:
            drain(executor)
        on_shutdown = getattr(node, "on_shutdown", None)
        if on_shutdown is not None:
            on_shutdown()
        executor.shutdown(timeout_sec=1.0)
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return code


def main_exit(factory: Callable[[], Node], name: str) -> None:
    """``sys.exit(run_node(...))`` for console-script entry points."""
    sys.exit(run_node(factory, name, sys.argv))
