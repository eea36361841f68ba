"""From the graph's messages to what the view server sends, off the graph's executor.

``ViewFeed`` forwards each message as it came and, at most once per tick,
draws the vessel from the latest /odom and /thruster_setpoints (decoded
here, not in the subscriber). ``LivePump`` is the live run's side: a
thread of its own that, every 1/``rate_hz`` wall seconds, takes what the
readers hold and sends it; no executor callback does any of it.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable

import numpy as np

from marine_common.ros.cdr import decoder
from marine_common.ros.conversions import odometry_to_state, stamp_to_ns
from marine_common.ros.topics import CLOCK, CONSEQUENCE, CONTROLLER_STATE, GUIDANCE, ODOM, THRUSTER_SETPOINTS
from marine_operator.live_view.console_channels import (
    CONSOLE_CONSEQUENCE,
    CONSOLE_GUIDANCE,
    CONSOLE_STATE,
    consequence_json,
    guidance_json,
    state_json,
)
from marine_operator.live_view.server import ViewServer


class ViewFeed:
    """Forward every message; draw the vessel from the latest pose and thrusts."""

    def __init__(self, server: ViewServer) -> None:
        self.server = server
        self._names = server.scene.names
        # The registry's decoders (ValueError on bytes that do not decode) of the topics the view reads;
        # with the console, also those it transcodes to JSON.
        read = (CLOCK, ODOM, THRUSTER_SETPOINTS) + ((GUIDANCE, CONTROLLER_STATE, CONSEQUENCE) if server.console else ())
        self.decode = {t.name: decoder(t) for t in read}
        self._state: tuple[bytes, int] | None = None  # the latest /controller_state and its log time
        self._odom: bytes | None = None
        self._setpoints: bytes | None = None
        self._forces: np.ndarray | None = None
        self.undecodable = 0  # /odom or /thruster_setpoints bytes that did not decode (not drawn)

    def warm_up(self, samples: dict[str, bytes]) -> None:
        """Decode one message of each topic the view reads (``samples``: topic -> CDR, for each of
        ``decode``'s topics) and build a scene,
        before the run's time starts: the codec's first use of a type generates its code, a cost the
        first tick of the run must not pay."""
        for topic, data in samples.items():
            self.decode[topic](data)
        self.server.scene.scene(0, np.zeros((len(self._names), 2)))

    def take(self, topic: str, data: bytes, log_ns: int) -> None:
        self.server.forward(topic, data, log_ns)
        if topic == ODOM.name:
            self._odom = data
        elif topic == THRUSTER_SETPOINTS.name:
            self._setpoints = data
        elif self.server.console:
            if topic == GUIDANCE.name:
                self._transcode(CONSOLE_GUIDANCE, guidance_json, topic, data, log_ns)
            elif topic == CONTROLLER_STATE.name:
                self._state = (data, log_ns)
            elif topic == CONSEQUENCE.name:
                self._transcode(CONSOLE_CONSEQUENCE, consequence_json, topic, data, log_ns)

    def _transcode(self, channel: str, to_json, topic: str, data: bytes, log_ns: int) -> None:
        try:
            payload = json.dumps(to_json(self.decode[topic](data)), allow_nan=False).encode()
        except ValueError:  # undecodable bytes, or a non-finite value JSON cannot carry
            self.undecodable += 1
            return
        self.server.forward(channel, payload, log_ns)

    def forget(self) -> None:
        """Nothing drawn yet (a playback's seek)."""
        self._odom = self._setpoints = None
        self._forces = None
        self._state = None

    def draw_latest(self) -> None:
        """The transform and scene of the latest /odom since the last call, if any; the console's
        state of the latest /controller_state."""
        if self._state is not None:
            (data, log_ns), self._state = self._state, None
            self._transcode(CONSOLE_STATE, state_json, CONTROLLER_STATE.name, data, log_ns)
        if self._setpoints is not None:
            try:
                self._forces = self._thrusts(self.decode[THRUSTER_SETPOINTS.name](self._setpoints))
            except ValueError:
                self.undecodable += 1
            self._setpoints = None
        if self._odom is None:
            return
        data, self._odom = self._odom, None
        try:
            msg = self.decode[ODOM.name](data)
            eta, _ = odometry_to_state(msg)
        except ValueError:
            self.undecodable += 1
            return
        self.server.draw(stamp_to_ns(msg.header.stamp), eta, self._forces)

    def _thrusts(self, msg) -> np.ndarray:
        """(h, 2) [u_x, u_y] (N) in the vessel's thruster order; a thruster not in the message: zero."""
        by_name = {t.name: (t.force_surge_n, t.force_sway_n) for t in msg.thrusters}
        return np.array([by_name.get(name, (0.0, 0.0)) for name in self._names], dtype=float).reshape(-1, 2)


class LivePump:
    """Every 1/rate_hz wall s, in a thread of its own: take what each topic's reader holds, send it,
    draw the vessel, send the time.

    ``sources`` are (topic, take) pairs; ``take()`` returns the next message's bytes or None when
    the reader is empty (``live_view`` node: an rclpy subscription no executor spins). Taking in
    batches, not per message, keeps the cost of a fast lockstep run to the taking itself; what a
    reader cannot hold between two ticks is lost to the view, never waited for.
    """

    def __init__(self, feed: ViewFeed, sources: list[tuple[str, Callable[[], bytes | None]]], rate_hz: float) -> None:
        self.feed = feed
        self.period_s = 1.0 / rate_hz
        self._clock = [take for topic, take in sources if topic == CLOCK.name]
        self._others = [(topic, take) for topic, take in sources if topic != CLOCK.name]
        self.sent = 0
        self.ticks = 0
        self._now_ns = 0  # sim time of the last /clock (ns)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="live_view", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _run(self) -> None:
        next_at = time.monotonic()
        while not self._stop.is_set():
            self.send_taken()
            next_at = max(next_at + self.period_s, time.monotonic())  # a late tick does not bunch the next
            self._stop.wait(max(0.0, next_at - time.monotonic()))

    def send_taken(self) -> None:
        """One tick. /clock first: the other topics' messages of the tick are logged at its latest time."""
        feed = self.feed
        for take in self._clock:
            taken = []
            while (data := take()) is not None:
                taken.append(data)
            if taken:  # decoded once a tick: the tick's messages are logged at the time of its latest
                self._now_ns = self._clock_or_now(taken[-1])
            for data in taken:
                feed.take(CLOCK.name, data, self._now_ns)
            self.sent += len(taken)
        for topic, take in self._others:
            while (data := take()) is not None:
                feed.take(topic, data, self._now_ns)
                self.sent += 1
        feed.draw_latest()
        feed.server.tick(self._now_ns)
        self.ticks += 1

    def _clock_or_now(self, data: bytes) -> int:
        try:
            return stamp_to_ns(self.feed.decode[CLOCK.name](data).clock)
        except ValueError:
            return self._now_ns

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)
