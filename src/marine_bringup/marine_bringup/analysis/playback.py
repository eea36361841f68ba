"""A recorded bag served to Foxglove with playback, pause and seek (the SDK's playback control).

The bag is read whole as it was written (CDR per message, ``bag_recovery``
also for a bag cut short: what its file holds up to the cut). A thread of
its own sends, every 1/``rate_hz`` wall seconds, the messages up to the
playback cursor, which moves at ``speed`` times the wall clock while
playing, and draws the vessel from them as a live run does
(``feed.ViewFeed``). A seek puts the cursor at the asked time, sends the
latched topics in force there and the /odom and /thruster_setpoints of
that time, and draws the vessel there.
"""

from __future__ import annotations

import bisect
import threading
import time
from pathlib import Path

from foxglove.websocket import PlaybackCommand, PlaybackControlRequest, PlaybackState, PlaybackStatus

from marine_bringup.analysis.bag_recovery import Recovery, recover
from marine_common.ros.topics import ODOM, THRUSTER_SETPOINTS
from marine_operator.live_view.config import LiveViewConfig
from marine_operator.live_view.feed import ViewFeed
from marine_operator.live_view.server import ViewServer, served_topic
from marine_operator.live_view.vessel_scene import VesselScene


class BagMessages:
    """Every message of a bag, (log time ns, topic, CDR) in log-time order, and its topics."""

    def __init__(self, bag_dir: str | Path) -> None:
        self.recovery: Recovery = recover(bag_dir)
        self.topics = [served_topic(name, kind) for name, kind in dict(self.recovery.topics.values()).items()]
        names = self.recovery.topics
        self.messages = sorted(((t, names[c][0], data) for c, t, data in self.recovery.messages), key=lambda m: m[0])
        self.times = [m[0] for m in self.messages]
        if not self.messages:
            raise ValueError(f"{bag_dir}: no messages to play")

    @property
    def range_ns(self) -> tuple[int, int]:
        return self.times[0], self.times[-1]


class BagPlayback:
    """The playback state (cursor, speed, playing) and the thread that sends."""

    def __init__(
        self, bag: BagMessages, scene: VesselScene, host: str, port: int, rate_hz: float, backlog: int
    ) -> None:
        self.bag = bag
        self.period_s = 1.0 / rate_hz
        self._lock = threading.Lock()
        self.cursor_ns = bag.range_ns[0]
        self._next = 0  # index of the first message not yet sent
        self.speed = 1.0
        self.playing = False
        self._seek_to: int | None = None
        self.server = ViewServer(
            bag.topics,
            scene,
            host,
            port,
            backlog,
            name="marine bag playback",
            playback_range_ns=bag.range_ns,
            on_playback=self.control,
        )
        self.feed = ViewFeed(self.server)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="bag_playback", daemon=True)

    def start(self) -> None:
        self._seek_to = self.cursor_ns  # the first frame: the vessel at the bag's start
        self._thread.start()

    def control(self, request: PlaybackControlRequest) -> PlaybackState:
        """A client's request (the SDK's thread): the state it leads to, at once; the thread does the work."""
        with self._lock:
            self.playing = request.playback_command == PlaybackCommand.Play
            if request.playback_speed > 0:
                self.speed = float(request.playback_speed)
            if request.seek_time is not None:
                self._seek_to = min(max(int(request.seek_time), self.bag.range_ns[0]), self.bag.range_ns[1])
                self.cursor_ns = self._seek_to
            return self._state(request.request_id, request.seek_time is not None)

    def _state(self, request_id: str | None, did_seek: bool) -> PlaybackState:
        if self.cursor_ns >= self.bag.range_ns[1] and not did_seek:
            status = PlaybackStatus.Ended
        else:
            status = PlaybackStatus.Playing if self.playing else PlaybackStatus.Paused
        return PlaybackState(status, self.cursor_ns, self.speed, did_seek, request_id)

    def _run(self) -> None:
        last = time.monotonic()
        while not self._stop.wait(self.period_s):
            now = time.monotonic()
            with self._lock:
                seek, self._seek_to = self._seek_to, None
                if seek is None and self.playing:
                    self.cursor_ns = min(self.cursor_ns + int((now - last) * self.speed * 1e9), self.bag.range_ns[1])
                cursor, ended = self.cursor_ns, self.playing and self.cursor_ns >= self.bag.range_ns[1]
                if ended:
                    self.playing = False
            last = now
            if seek is not None:
                self._seek(seek)
            else:
                self._send_until(cursor)
            self.feed.draw_latest()
            self.server.tick(cursor)
            if ended:
                self.server.server.broadcast_playback_state(self._state(None, False))

    def _send_until(self, cursor_ns: int) -> None:
        end = bisect.bisect_right(self.bag.times, cursor_ns)
        for log_ns, topic, data in self.bag.messages[self._next : end]:
            self.feed.take(topic, data, log_ns)
        self._next = max(self._next, end)

    def _seek(self, cursor_ns: int) -> None:
        """What is in force at ``cursor_ns``: the latched topics' latest, then /odom and setpoints of then."""
        end = bisect.bisect_right(self.bag.times, cursor_ns)
        self.server.clear_latched()
        self.feed.forget()
        latched = {t.name: t.latched for t in self.bag.topics if t.latched}
        wanted = dict(latched, **{ODOM.name: 1, THRUSTER_SETPOINTS.name: 1})
        found: dict[str, list] = {name: [] for name in wanted}
        for log_ns, topic, data in reversed(self.bag.messages[:end]):
            if topic in found and len(found[topic]) < wanted[topic]:
                found[topic].append((log_ns, topic, data))
                if all(len(found[n]) == wanted[n] for n in wanted):
                    break
        for log_ns, topic, data in sorted((m for kept in found.values() for m in kept), key=lambda m: m[0]):
            self.feed.take(topic, data, log_ns)
        self._next = end

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)
        self.server.stop()


def serve_bag(bag_dir: Path, host: str, port: int, stop: threading.Event, say) -> None:
    """Serve a run's bag until ``stop`` is set; the vessel drawn is the run's (its params/), else the default."""
    from marine_bringup.analysis.report import effective_config
    from marine_common.vessel import load_vessel_file
    from marine_operator.live_view.server import LOOPBACK

    bag = BagMessages(bag_dir)
    vessel = load_vessel_file(effective_config(Path(bag_dir).parent, "marine_sim").vessel_file)
    config = LiveViewConfig()
    if host not in LOOPBACK:
        say(f"WARNING: the bag playback listens on {host}: anyone who can reach it sees the run")
    playback = BagPlayback(
        bag,
        VesselScene(vessel.thruster_names, vessel.positions_m),
        host,
        port,
        config.view_rate_hz,
        config.message_backlog,
    )
    playback.start()
    start, end = bag.range_ns
    say(f"{bag.recovery.summary()}; t = {start / 1e9:.2f}-{end / 1e9:.2f} s")
    say(
        f"Foxglove bag playback on ws://{host}:{playback.server.port} (paused; play, pause and seek in Foxglove); "
        "Ctrl-C to stop"
    )
    try:
        stop.wait()
    finally:
        playback.stop()
