"""Process entry points shared by the nodes: init, spin, clean exit.

One process runs one node (``run_node``, the console scripts) or several on
one executor (``run_nodes``, the composed graph). In both:

* SIGINT and SIGTERM stop the spin loop; each node's ``drain(executor)`` (if
  any, e.g. the recorder taking what is queued) and ``on_shutdown`` (final
  /diagnostics) then run, and the process exits 0. A second signal releases
  a node that still waits for its final counts to be taken (:func:`released`).
* An invalid configuration exits 2 with the reasons in the log.
* A :class:`NodeFatalError` raised in a callback (e.g. the plant diverged)
  exits 1 with the reason in the log.
"""

from __future__ import annotations

import gc
import os
import signal
import sys
from collections.abc import Callable, Sequence
from typing import Protocol, runtime_checkable

import rclpy
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future

from marine_common.ros.executor import is_events_executor, make_executor
from marine_common.ros.parameters import ConfigurationError

EXIT_OK, EXIT_FATAL, EXIT_CONFIG = 0, 1, 2
# Wall seconds of one spin slice: bounds how long a signal waits to be acted on.
SPIN_SLICE_S = 0.1

NodeFactory = Callable[[], Node]  # makes the node (after rclpy.init)


@runtime_checkable
class StopsCleanly(Protocol):
    """A node with something to do at shutdown (the graph's nodes: their final /diagnostics)."""

    def on_shutdown(self) -> None: ...


@runtime_checkable
class KeepsData(Protocol):
    """A node that keeps what the others publish (the recorder): it takes what is still queued
    before they stop and after their final counts, then closes."""

    def drain(self, executor: Executor) -> None: ...


_stop_signals: list[int] = []  # the stop signals this process received, in order
_keeper_here: list[bool] = [False]  # a node of this process keeps data (drain): the recorder, composed


def stop_signals() -> list[int]:
    """The signals that stop a process of the graph: SIGINT, SIGTERM, and SIGHUP (a closed terminal)
    unless it was ignored at start (``nohup``): then it stays ignored."""
    stops = [signal.SIGINT, signal.SIGTERM]
    if signal.getsignal(signal.SIGHUP) is not signal.SIG_IGN:
        stops.append(signal.SIGHUP)
    return stops


def released() -> bool:
    """True when a node need not wait for its final counts to be acknowledged: a second stop signal
    came (the orchestrator, once the recorder has them, or a user in a hurry), or the recorder runs
    in this process and takes them after (composed: nothing leaves the process before it has)."""
    return len(_stop_signals) > 1 or _keeper_here[0]


def wall_timer(node: Node, period_s: float, callback: Callable[[], None]):
    """A timer of ``node`` on the steady wall clock, not the node's (sim) clock: the waits, watchdogs
    and reports that must run whatever sim time does (s of wall time)."""
    from rclpy.clock import Clock, ClockType

    return node.create_timer(period_s, callback, clock=Clock(clock_type=ClockType.STEADY_TIME))


class NodeFatalError(RuntimeError):
    """The node cannot go on; the process exits non-zero with this reason."""


def spin_until_stopped(executor: Executor, stop: Callable[[], bool], stopped: Future) -> None:
    """Spin in slices until ``stop()`` or rclpy shuts down (see ``executor.py`` for why slices).

    With the EventsExecutor each slice is one ``spin_until_future_complete(stopped)``,
    which runs every callback that comes in without returning to Python in
    between (``spin_once`` returns after each). It ends a slice only when its
    queue is empty at the timeout, which a lockstep loop never lets happen:
    completing ``stopped`` (:func:`request_stop`) ends it at once.
    """
    events = is_events_executor(executor)
    try:
        while not stop() and rclpy.ok(context=executor.context):
            if events:
                executor.spin_until_future_complete(stopped, timeout_sec=SPIN_SLICE_S)
            else:  # its spin_until_future_complete adds a done callback to ``stopped`` per call
                executor.spin_once(timeout_sec=SPIN_SLICE_S)
    except ExternalShutdownException:
        pass


def request_stop(executor: Executor | None, stopped: Future) -> None:
    """Complete ``stopped`` from inside ``executor``'s spin; safe to call from a signal handler.

    The handler must not complete the future itself: it may interrupt the
    main thread inside one of that future's methods, holding its lock. A task
    queued on the EventsExecutor (a C++ queue, not locked while Python runs)
    completes it between two callbacks instead. The SingleThreadedExecutor's
    task list is guarded by a Python lock that the handler could meet held;
    its slices end at their timeout anyway, so it is left to notice the flag.
    """
    if executor is not None and is_events_executor(executor) and not stopped.done():
        executor.create_task(lambda: stopped.done() or stopped.set_result(True))


def run_nodes(
    factories: Sequence[tuple[str, NodeFactory]],
    name: str,
    args: list[str] | None = None,
    executor_kind: str | None = None,
) -> int:
    """Create each node with its factory and spin them all on one executor until a signal or a fatal error.

    ``executor_kind`` None: the first node's ``executor`` parameter.
    """
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop = _stop_signals
    stop.clear()
    _keeper_here[0] = False
    stopped = Future()
    executor: list[Executor] = []  # the one executor, once made: the signal handler stops it

    def on_signal(signum: int, _frame: object) -> None:
        stop.append(signum)
        request_stop(executor[0] if executor else None, stopped)

    previous = {s: signal.signal(s, on_signal) for s in stop_signals()}
    logger = get_logger(name)
    nodes: list[Node] = []
    try:
        if not _create_nodes(factories, nodes, logger):
            return EXIT_CONFIG
        executor.append(make_executor(executor_kind or nodes[0].get_parameter("executor").value))
        return _spin(executor[0], nodes, stop, stopped, logger)
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _create_nodes(factories: Sequence[tuple[str, NodeFactory]], nodes: list[Node], logger) -> bool:
    """Each node into ``nodes``; False (logged, and said on stderr) when one refuses its configuration."""
    for node_name, factory in factories:
        try:
            nodes.append(factory())
        except ConfigurationError as exc:
            logger.error(f"{node_name} not started: {exc}")
            print(f"{node_name}: not started: {exc}", file=sys.stderr, flush=True)
            return False
    return True


def _spin(executor: Executor, nodes: list[Node], stop: list[int], stopped: Future, logger) -> int:
    """Spin ``nodes`` on ``executor`` until a signal or a fatal error, then shut them down; the exit code."""
    code = EXIT_OK
    for node in nodes:
        executor.add_node(node)
    # What start-up made (modules, vessels, solvers) stays: out of the collector's sight, so that a
    # full collection inside a step walks only what the run makes.
    gc.collect()
    gc.freeze()
    try:
        spin_until_stopped(executor, lambda: bool(stop), stopped)
    except NodeFatalError as exc:
        logger.fatal(f"stopping: {exc}")
        code = EXIT_FATAL
    if stop:
        logger.info(f"{signal.Signals(stop[0]).name} received, shutting down")
    shut_down(executor, nodes)
    executor.shutdown(timeout_sec=1.0)
    return code


def shut_down(executor: Executor, nodes: list[Node]) -> None:
    """The shutdown order: the nodes that make data stop first, off the executor (a composed loop
    stops stepping); those that keep data take what is queued (callbacks already queued may still
    publish); then the makers say their final counts; then the keepers take those and close."""
    keepers = [n for n in nodes if isinstance(n, KeepsData)]
    makers = [n for n in nodes if n not in keepers]
    _keeper_here[0] = bool(keepers)
    for node in makers:
        executor.remove_node(node)
    if makers:  # alone in its process, a keeper drains once: the others' counts came before the signal
        for node in keepers:
            node.drain(executor)
    for node in makers:
        _stop_cleanly(node)
    for node in keepers:
        node.drain(executor)
        _stop_cleanly(node)


def _stop_cleanly(node: Node) -> None:
    if isinstance(node, StopsCleanly):
        node.on_shutdown()


def run_node(factory: NodeFactory, name: str, args: list[str] | None = None) -> int:
    """One node in this process (see :func:`run_nodes`)."""
    return run_nodes([(name, factory)], name, args)


def exit_now(code: int) -> None:
    """End the process once the nodes are shut down: flush, then skip the interpreter's teardown
    of numpy, the solvers and rclpy (a few tenths of a second that a stop budget cannot spare)."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except OSError:  # a reader that is gone (the orchestrator killed) or a console hung up
            pass
    os._exit(code)


def main_exit(factory: NodeFactory, name: str) -> None:
    """Console-script entry point: run the node, exit with its code."""
    exit_now(run_node(factory, name, sys.argv))
