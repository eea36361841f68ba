"""The recorder's callbacks: each topic's CDR into the bag as received, stamped with the sim time.

The bag time is the last /clock received (what ``use_sim_time`` would make
the node's clock read, without a Time object per message). ``Taken`` holds
what the callbacks learn: counts, the sim time, the wall time of the last
message, the controller's last state for the progress line.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from marine_bringup.nodes.bag_disk import BagOnDisk
from marine_bringup.nodes.status_events import StatusEvents
from marine_common.ros.cdr import decoder
from marine_common.ros.topics import CLOCK, CONTROLLER_STATE, DIAGNOSTICS

Callback = Callable[[bytes], None]


@dataclass
class Taken:
    """What the recorder has taken so far."""

    counts: dict[str, int]  # messages written per topic
    foreign_topics: set[str]  # topics a stranger or an allowed second source was reported on
    now_ns: int = 0  # sim time of the last /clock (ns); 0 before the first
    first_clock: tuple[int, float] | None = None  # (sim ns, wall time) of the first /clock
    last_clock_wall: float = 0.0  # wall time of the last /clock
    last_state: bytes | None = None  # the last /controller_state, for the progress line
    # Wall time of the last message on a topic no stranger publishes on (the drain's quiet time: one
    # that goes on publishing must not keep the drain from ever ending).
    last_message: float = field(default_factory=time.monotonic)


class TopicWriters:
    """Makes each topic's callback; ``on_stop()`` is called when a write fails and recording stops."""

    def __init__(self, bag: BagOnDisk, taken: Taken, status_events: StatusEvents, on_stop: Callable[[], None]):
        self._bag, self._taken, self._status_events, self._on_stop = bag, taken, status_events, on_stop
        self._told_stop = False

    def stopped(self) -> None:
        """Recording stopped: told once, whoever saw it first."""
        if not self._told_stop:
            self._told_stop = True
            self._on_stop()

    def for_topic(self, topic: str, conn: Any) -> Callback:
        """The callback of one topic, writing to its bag connection ``conn``."""
        bag = self._bag

        def write(t_ns: int, data: bytes) -> bool:
            if bag.write(conn, t_ns, data):
                return True
            if bag.stopped is not None:  # this write failed
                self.stopped()
            return False

        if topic == CLOCK.name:
            return self._clock_writer(write)
        on_message = self._message_writer(topic, write)
        return self._diagnostics_writer(on_message) if topic == DIAGNOSTICS.name else on_message

    def _clock_writer(self, write) -> Callback:
        """/clock's callback: the sim time of every later message, and the clock's wall span."""
        decode, topic, taken = decoder(CLOCK), CLOCK.name, self._taken

        def on_clock(data: bytes) -> None:
            c = decode(data).clock
            taken.now_ns = c.sec * 1_000_000_000 + c.nanosec
            if not write(taken.now_ns, data):
                return
            taken.counts[topic] += 1
            taken.last_clock_wall = time.monotonic()
            if topic not in taken.foreign_topics:
                taken.last_message = taken.last_clock_wall
            if taken.first_clock is None:
                taken.first_clock = (taken.now_ns, taken.last_clock_wall)

        return on_clock

    def _message_writer(self, topic: str, write) -> Callback:
        """Any other topic's callback: counted, and the controller's state kept for the progress."""
        taken, keep_last = self._taken, topic == CONTROLLER_STATE.name
        counts, foreign = taken.counts, taken.foreign_topics

        def on_message(data: bytes) -> None:
            if not write(taken.now_ns, data):
                return
            counts[topic] += 1
            if topic not in foreign:
                taken.last_message = time.monotonic()
            if keep_last:
                taken.last_state = data

        return on_message

    def _diagnostics_writer(self, on_message: Callback) -> Callback:
        """/diagnostics' callback: recorded as any message, then its events told (``status_events``)."""
        decode, bag, taken = decoder(DIAGNOSTICS), self._bag, self._taken

        def on_diagnostics(data: bytes) -> None:
            if not bag.recording:
                return
            on_message(data)
            try:
                statuses = decode(data).status
            except ValueError:
                return  # recorded as it came; the report's reader says what it makes of it
            self._status_events.take(statuses, taken.now_ns / 1e9)

        return on_diagnostics
