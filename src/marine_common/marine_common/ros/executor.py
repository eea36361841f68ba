"""A single-threaded executor with a cached wait set and direct dispatch.

Why: in a lockstep loop every step is a chain of wake-ups across three
processes, and rclpy's ``SingleThreadedExecutor`` rebuilds its wait set from
every entity of every node and wraps each callback in a Task on each wake-up
(hundreds of microseconds in Python per wake-up on this class of machine; see
``scripts/bench_loop.py``). This executor keeps the entity lists and the
``WaitSet`` until the nodes' entities change, then takes and calls ready
entities in place: subscriptions, timers, services, clients' responses,
guard conditions and simple waitables (QoS event handlers). It does not run
coroutine callbacks or callback-group exclusion across threads; nodes in this
project use plain synchronous callbacks, and ``SingleThreadedExecutor`` stays
available through the nodes' ``executor`` parameter.

It uses rclpy's wait-set binding (``rclpy.impl.implementation_singleton``),
the same one rclpy's executors use; it is tied to the rclpy of ROS 2 Jazzy.
"""

from __future__ import annotations

import inspect
from typing import Any

from rclpy.exceptions import InvalidHandle
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy


class LeanExecutor(Executor):
    """Single-threaded executor for synchronous callbacks (see module docstring)."""

    def __init__(self, *, context: Any = None) -> None:
        super().__init__(context=context)
        self._key: tuple | None = None
        self._wait_set: Any = None

    def _refresh(self) -> None:
        nodes = self.get_nodes()
        subs = [s for n in nodes for s in n.subscriptions]
        timers = [t for n in nodes for t in n.timers]
        services = [s for n in nodes for s in n.services]
        clients = [c for n in nodes for c in n.clients]
        guards = [g for n in nodes for g in n.guards] + [self._guard, self._sigint_gc]
        waitables = [w for n in nodes for w in n.waitables]
        key = tuple(tuple(map(id, group)) for group in (subs, timers, services, clients, guards, waitables))
        if key == self._key:
            return
        events = None
        for waitable in waitables:
            counts = waitable.get_num_entities()
            events = counts if events is None else events + counts
        self._wait_set = _rclpy.WaitSet(
            len(subs) + (events.num_subscriptions if events else 0),
            len(guards) + (events.num_guard_conditions if events else 0),
            len(timers) + (events.num_timers if events else 0),
            len(clients) + (events.num_clients if events else 0),
            len(services) + (events.num_services if events else 0),
            events.num_events if events else 0,
            self._context.handle,
        )
        self._subs = subs
        self._timers = timers
        self._services = services
        self._clients = clients
        self._guards = guards
        self._waitables = waitables
        self._sub_of = {s.handle.pointer: s for s in subs}
        self._timer_of = {t.handle.pointer: t for t in timers}
        self._service_of = {s.handle.pointer: s for s in services}
        self._client_of = {c.handle.pointer: c for c in clients}
        self._guard_of = {g.handle.pointer: g for g in guards}
        self._key = key

    def spin_once(self, timeout_sec: float | None = None) -> None:
        """Wait up to ``timeout_sec`` (None: forever) and run every ready callback once."""
        try:
            self._spin_once(timeout_sec)
        except InvalidHandle:
            # An entity was destroyed between refresh and wait: rebuild next time.
            self._key = None

    def _spin_once(self, timeout_sec: float | None) -> None:
        self._refresh()
        ws = self._wait_set
        ws.clear_entities()
        for s in self._subs:
            ws.add_subscription(s.handle)
        for t in self._timers:
            ws.add_timer(t.handle)
        for s in self._services:
            ws.add_service(s.handle)
        for c in self._clients:
            ws.add_client(c.handle)
        for g in self._guards:
            ws.add_guard_condition(g.handle)
        for w in self._waitables:
            w.add_to_wait_set(ws)
        ws.wait(-1 if timeout_sec is None or timeout_sec < 0 else int(timeout_sec * 1e9))
        if self._is_shutdown or not self._context.ok():
            raise ExternalShutdownException()

        for ptr in ws.get_ready_entities("timer"):
            timer = self._timer_of[ptr]
            # rcl reports cancelled timers as ready; check as rclpy does.
            if timer.handle.is_timer_ready():
                timer.handle.call_timer()
                timer.callback()
        for ptr in ws.get_ready_entities("subscription"):
            sub = self._sub_of[ptr]
            taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is not None:
                if sub._callback_type is sub.CallbackType.MessageOnly:
                    sub.callback(taken[0])
                else:
                    sub.callback(*taken)
        for ptr in ws.get_ready_entities("service"):
            srv = self._service_of[ptr]
            request, header = srv.handle.service_take_request(srv.srv_type.Request)
            if header is not None:
                srv.send_response(srv.callback(request, srv.srv_type.Response()), header)
        for ptr in ws.get_ready_entities("client"):
            client = self._client_of[ptr]
            header, response = client.handle.take_response(client.srv_type.Response)
            if header is not None:
                try:
                    future = client.get_pending_request(header.request_id.sequence_number)
                except KeyError:
                    continue  # the request was cancelled
                # No executor on the future: its done-callbacks run right here (this
                # executor runs no Tasks), which is what Client.call() waits for.
                future.set_result(response)
        for ptr in ws.get_ready_entities("guard_condition"):
            guard = self._guard_of.get(ptr)
            if guard is not None and guard.callback is not None:
                guard.callback()
        for waitable in self._waitables:
            if waitable.is_ready(ws):
                coroutine = waitable.execute(waitable.take_data())
                if inspect.iscoroutine(coroutine):
                    try:
                        coroutine.send(None)
                    except StopIteration:
                        pass
                    else:
                        coroutine.close()

    def spin(self) -> None:
        while self._context.ok() and not self._is_shutdown:
            self.spin_once()


def make_executor(kind: str, *, context: Any = None) -> Executor:
    """``lean`` (default, see :class:`LeanExecutor`) or ``single_threaded`` (rclpy's)."""
    if kind == "lean":
        return LeanExecutor(context=context)
    if kind == "single_threaded":
        return SingleThreadedExecutor(context=context)
    raise ValueError(f"unknown executor {kind!r} (lean, single_threaded)")
