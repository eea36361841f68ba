"""Following a run: the recorder's events, progress on the console, dead children, stalls."""

from __future__ import annotations

import json
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import IO, Any


def to_console(text: str, end: str = "\n") -> None:
    """Print ``text``; a console that is gone (EIO after a hang-up, EPIPE) is not an error: the
    run goes on and its log file has it all."""
    try:
        print(text, end=end, flush=True)
    except OSError:
        pass


@dataclass
class RecorderEvents:
    """The recorder's JSON lines (``ready``, ``progress``, ``final``, ``closed``), read on a thread of
    their own."""

    events: list[dict] = field(default_factory=list)
    progress: dict[str, Any] = field(default_factory=dict)
    finals: set[str] = field(default_factory=set)  # nodes whose final counts the recorder has written
    recording_stopped: dict | None = None  # the disk's reserve was reached: the bag is closed
    foreign: dict[str, dict] = field(default_factory=dict)  # node -> its last report of strangers
    alarms: dict[str, dict[str, str]] = field(default_factory=dict)  # node -> its alarms in force
    alarms_raised: list[tuple[str, str, float, str]] = field(default_factory=list)  # (node, kind, sim s, text)
    closed: dict | None = None
    _thread: threading.Thread | None = None

    def follow(self, stream: IO[str]) -> None:
        self._thread = threading.Thread(target=self._read, args=(stream,), daemon=True)
        self._thread.start()

    def _read(self, stream: IO[str]) -> None:
        try:
            for line in stream:
                try:
                    event = json.loads(line)
                except json.JSONDecodeError:
                    continue
                if isinstance(event, dict):
                    self._take(event)
        except (OSError, ValueError):
            pass  # the stream was closed under us

    def _take(self, event: dict) -> None:
        """One event of the stream, kept, and where its kind says, noted."""
        self.events.append(event)
        kind = event.get("event")
        if kind == "progress":
            self.progress = event
        elif kind == "recording_stopped":
            self.recording_stopped = event
        elif kind == "foreign_publishers":
            self.foreign[str(event.get("node"))] = event
        elif kind == "alarms":
            self._take_alarms(event)
        elif kind == "final":
            self.finals.add(str(event.get("node")))
        elif kind == "closed":
            self.closed = event

    def _take_alarms(self, event: dict) -> None:
        node, alarms = str(event.get("node")), event.get("alarms") or {}
        before = self.alarms.get(node, {})
        for kind, text in alarms.items():
            if kind not in before:
                self.alarms_raised.append((node, kind, float(event.get("t") or 0.0), str(text)))
        self.alarms[node] = dict(alarms)

    def alarms_text(self) -> str | None:
        """The alarms raised during the run, one phrase each (None: none was)."""
        if not self.alarms_raised:
            return None
        return "; ".join(
            f"{kind.replace('_', ' ')} ({node}, from t = {t:.2f} s)" for node, kind, t, _ in self.alarms_raised
        )

    @property
    def ready(self) -> bool:
        return any(e.get("event") == "ready" for e in self.events)

    def foreign_stop(self) -> str | None:
        """Why the run must end now: a node with the policy ``stop`` saw a stranger on its inputs."""
        stops = [e for e in self.foreign.values() if e.get("policy") == "stop"]
        if not stops:
            return None
        return "foreign publisher on the loop: " + "; ".join(foreign_text(e) for e in stops)

    @property
    def sim_time(self) -> float:
        return self.progress.get("t") or 0.0

    def join(self, timeout: float) -> None:
        if self._thread is not None:
            self._thread.join(timeout=timeout)


class ProgressLine:
    """One line of progress: rewritten in place on a terminal, every 10 s into a log otherwise."""

    def __init__(self, duration_s: float, quiet: bool) -> None:
        self.duration_s = duration_s
        self.quiet = quiet
        self._tty = sys.stdout.isatty()
        self._last = 0.0

    def show(self, progress: dict[str, Any], wall_s: float, final: bool = False) -> None:
        if self.quiet or not progress:
            return
        now = time.monotonic()
        if not final and now - self._last < (0.5 if self._tty else 10.0):
            return
        self._last = now
        t = progress.get("t") or 0.0
        err = progress.get("position_error")
        line = (
            f"t = {t:7.2f} / {self.duration_s:.1f} s   RTF {t / wall_s if wall_s > 0 else 0:5.2f}   "
            f"position error {err * 1000 if err is not None else float('nan'):9.2f} mm"
        )
        if self._tty:
            to_console("\r" + line, end="\n" if final else "")
        else:
            to_console(f"[run_scenario] {line}")


def stopped_text(event: dict) -> str:
    """The recorder's ``recording_stopped`` event in words: when, why, what was kept, the bag's state."""
    reason = event.get("reason") or "the disk came down to its reserve"
    bag = "" if event.get("closed", True) else "; the bag was not closed: recover it with plot_run.py --reindex"
    return (
        f"recording stopped at t = {event.get('t', 0.0):.2f} s: {reason} "
        f"({event.get('free_bytes', 0) / 1e6:.1f} MB free); {event.get('kept')} messages kept{bag}"
    )


def foreign_text(event: dict) -> str:
    """One node's report of strangers, for the user."""
    since = event.get("since_s")
    when = f" from t = {since:.2f} s" if isinstance(since, (int, float)) else ""
    return f"{event.get('publishers')} (seen by {event.get('node')}{when})"


@dataclass
class Outcome:
    kind: str  # "completed", "signal", "node_failed", "stalled", "recording_failed", "foreign_publisher"
    reason: str
    failed: str | None = None


@dataclass
class Told:
    """What the console was told during a run: strangers (policy warn) and alarms, each once."""

    foreign: dict[str, str] = field(default_factory=dict)  # node -> the strangers told
    alarms: int = 0  # alarms raised and told

    def tell(self, events: RecorderEvents, warn: Callable[[str], None]) -> None:
        for node, event in list(events.foreign.items()):
            if self.foreign.get(node) != event.get("publishers"):
                self.foreign[node] = event.get("publishers")
                warn(
                    f"WARNING: foreign publisher on the loop: {foreign_text(event)}; the run goes on "
                    "(policy warn), its results contaminated"
                )
        for node, _kind, t, text in events.alarms_raised[self.alarms :]:
            warn(f"ALARM at t = {t:.2f} s from {node}: {text}")
        self.alarms = len(events.alarms_raised)


def watch(
    events: RecorderEvents,
    duration_s: float,
    stall_timeout_s: float,
    stop_signal: Callable[[], int | None],
    dead_child: Callable[[], tuple[str, int] | None],
    line: ProgressLine,
    on_progress: Callable[[dict], None] | None = None,
    warn: Callable[[str], None] = to_console,
) -> Outcome:
    """Until the run completes, a child dies, sim time stalls, a signal arrives or a stranger is
    seen on the loop by a node whose policy is ``stop`` (one whose policy is ``warn``: ``warn``
    is told, once per report, and the run goes on)."""
    import signal

    started = time.monotonic()
    last_t, last_change = -1.0, started
    told = Told()
    while True:
        if (sig := stop_signal()) is not None:
            return Outcome("signal", f"{signal.Signals(sig).name} received")
        if (foreign := events.foreign_stop()) is not None:
            return Outcome("foreign_publisher", foreign)
        told.tell(events, warn)
        if (stopped := events.recording_stopped) is not None:
            return Outcome("recording_failed", stopped_text(stopped))
        if (dead := dead_child()) is not None:
            return Outcome("node_failed", f"{dead[0]} exited with code {dead[1]} during the run", dead[0])
        t = events.sim_time
        now = time.monotonic()
        if t > last_t:
            last_t, last_change = t, now
        elif now - last_change > stall_timeout_s:
            return Outcome("stalled", f"sim time stalled at {t:.3f} s for {stall_timeout_s:.0f} s")
        if t >= duration_s - 1e-6:
            line.show(events.progress, now - started, final=True)
            return Outcome("completed", "completed")
        if on_progress is not None:
            on_progress(events.progress)
        line.show(events.progress, now - started)
        time.sleep(0.02)
