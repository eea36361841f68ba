"""Run a scenario through the real graph: the three nodes and a recorder, composed or in processes.

``run_scenario(RunOptions(...))`` is the Python API; ``scripts/run_scenario.py``
is its command line. A run:

1. takes a ROS_DOMAIN_ID of its own (``domain.py``) and localhost-only
   discovery unless told otherwise; released on every way out;
2. makes the run folder with each node's parameter files (``run_folder.py``);
3. starts the graph (``processes.py``): one composed process, or one process
   per node and the recorder;
4. waits until every node is up with its topics and the recorder has matched
   every publisher, then calls /marine_sim/start (``readiness.py``);
5. follows progress and watches the processes: a dead one or a stalled clock
   ends the run with a non-zero exit naming it (``monitor.py``);
6. stops the nodes, then the recorder (which drains and closes the bag), on
   completion, on failure and on SIGINT/SIGTERM (a user's stop: "stopped",
   exit 128 + signal, metrics for the part that ran, figures left to
   ``scripts/plot_run.py``);
7. reads the bag back and writes metrics.json and the figures (``report.py``).
"""

from __future__ import annotations

import math
import os
import secrets
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Any

from marine_bringup.analysis.report import RunRecord, write_report
from marine_bringup.consequence.config import LOCKSTEP_CPU_SHARE, ConsequenceConfig
from marine_bringup.run import processes
from marine_bringup.run.domain import DomainLock
from marine_bringup.run.monitor import Outcome, ProgressLine, RecorderEvents, to_console, watch
from marine_bringup.run.preflight import StartupRefusedError, build_cores, node_values
from marine_bringup.run.readiness import start_when_ready
from marine_bringup.run.run_folder import NoRoomError, RunFolder, check_free, check_space, prepare
from marine_bringup.scenarios.scenario import (
    SETTABLE_NODES,
    Scenario,
    ScenarioError,
    check_node_parameters,
    load_scenario,
)
from marine_common.ros.executor import EXECUTORS
from marine_common.ros.graph_nodes import ALLOCATOR, CONSEQUENCE, RECORDER
from marine_common.ros.runtime import stop_signals
from marine_operator.live_view.config import LiveViewConfig
from marine_operator.live_view.server import LOOPBACK, parse_address, url_host

# Exit codes; a signal SIG ends the run with 128 + SIG (129 for SIGHUP, 130 for SIGINT, 143 for SIGTERM).
EXIT_OK, EXIT_NODE_FAILED, EXIT_STALLED, EXIT_STARTUP, EXIT_RECORDING, EXIT_FOREIGN = 0, 3, 4, 5, 6, 7
DEFAULT_RUNTIME = "composed"  # measured: see docs/results.md, "How fast"
# The run's Fast DDS participant profile: announcements every 0.25 s, so that a stranger on the
# run's domain is discovered, and found (publisher_watch.py), within a second.
DDS_PROFILE_VARIABLE = "FASTRTPS_DEFAULT_PROFILES_FILE"
VIEW_STOP_BUDGET_S = 1.0  # wall s for the live view to stop its server before it is killed


def dds_profile() -> Path:
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory("marine_bringup")) / "config" / "fastdds_graph.xml"


@dataclass
class RunOptions:
    scenario: Path
    out_dir: Path | None = None
    mode: str | None = None  # overrides the scenario's
    duration: float | None = None  # overrides the scenario's (s)
    domain_id: int | None = None
    localhost_only: bool = True
    runtime: str = DEFAULT_RUNTIME  # composed or processes
    executor: str = "events"  # events or single_threaded
    overrides: dict[str, dict[str, Any]] = field(default_factory=dict)  # node -> extra parameters
    prefixes: dict[str, list[str]] = field(default_factory=dict)  # process -> argv before its command
    startup_timeout: float = 60.0  # wall s
    stall_timeout: float = 20.0  # wall s without sim-time progress
    fault_grace: float = 1.5  # wall s of recording after a node died (the plant's fallback)
    plots: bool = True
    quiet: bool = False
    on_progress: Callable[[Orchestrator, dict], None] | None = None  # called from the monitor loop
    foxglove: str | None = None  # "[HOST:]PORT" of a Foxglove live view of the run (live_view node)
    pilot: bool = False  # the live view takes a pilot (docs/pilot.md): loopback only, a token per run
    console_port: int | None = None  # with pilot: the console page's port (None: the live view's default)
    consequence: bool = False  # run the online consequence analysis beside the graph (docs/consequence.md)
    scheduler: str = (
        ConsequenceConfig.scheduler
    )  # with consequence: a Dask scheduler for its dynamic runs (tcp://HOST:PORT); "" local


@dataclass
class RunResult:
    out_dir: Path
    exit_code: int
    reason: str
    failed_node: str | None
    metrics: dict[str, Any] | None
    killed: list[str] = field(default_factory=list)  # processes that did not stop within the stop budget


def pilot_address(address: tuple[str, int] | None, console_port: int) -> tuple[str, int]:
    """The live view's address for a pilot (the default one when none is given); ValueError for a
    host that is not loopback, or a console port outside 1-65535."""
    if not 0 < console_port <= 65535:
        raise ValueError(f"--console-port: expected 1-65535, got {console_port}")
    host, port = address if address is not None else parse_address("")
    if host not in LOOPBACK:
        raise ValueError(
            f"--pilot: the live view must listen on loopback, not {host} (Foxglove's protocol has no "
            "authentication; use an SSH tunnel for a remote pilot, docs/pilot.md)"
        )
    return host, port


class Orchestrator:
    """One run (see the module docstring); ``children``, ``domain_id`` and ``progress`` are for observers."""

    def __init__(self, options: RunOptions) -> None:
        self.options = options
        if options.runtime not in processes.RUNTIMES:
            raise ValueError(f"runtime must be one of {', '.join(processes.RUNTIMES)}, got {options.runtime!r}")
        processes.check_prefixes(options.runtime, options.prefixes)
        if options.executor not in EXECUTORS:
            raise ValueError(f"executor must be one of {', '.join(EXECUTORS)}, got {options.executor!r}")
        self.scenario: Scenario = load_scenario(options.scenario)
        for node, values in options.overrides.items():
            if node not in SETTABLE_NODES:
                raise ScenarioError(f"parameter override for unknown node {node!r} ({', '.join(SETTABLE_NODES)})")
            check_node_parameters(node, values, "parameter override (--set)")
        if options.mode is not None:
            self.scenario.mode = options.mode
        if options.duration is not None:
            if not (math.isfinite(options.duration) and options.duration > 0):
                raise ValueError("duration must be positive")
            self.scenario.duration = float(options.duration)
        stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
        self.out_dir = Path(options.out_dir) if options.out_dir else Path("runs") / f"{self.scenario.name}-{stamp}"
        self.children: dict[str, processes.Child] = {}
        self.killed: list[str] = []  # processes that had to be killed at the stop
        self.recorder = RecorderEvents()
        self.domain_id: int | None = None
        self._stop_signal: int | None = None
        self._log: Any = None  # logs/run_scenario.log of the run folder, once it exists
        self.view: processes.Child | None = None  # the live view's process (--foxglove)
        self.view_address: tuple[str, int] | None = None
        if options.foxglove is not None:
            self.view_address = parse_address(options.foxglove)
        self.pilot_token = ""
        self.console_port = LiveViewConfig.console_port if options.console_port is None else options.console_port
        if options.pilot:
            self.view_address = pilot_address(self.view_address, self.console_port)
            self.pilot_token = secrets.token_urlsafe(16)

    @property
    def console_url(self) -> str:
        """The console page's address with the view's port and the run's token (in the fragment, which
        the browser never sends to a server)."""
        host, port = self.view_address or parse_address("")
        return f"http://{url_host(host)}:{self.console_port}/?ws={port}#token={self.pilot_token}"

    @property
    def progress(self) -> dict[str, Any]:
        return self.recorder.progress

    def say(self, text: str) -> None:
        """A line for the user: on the console (unless quiet) and, once the run folder exists, in
        its ``logs/run_scenario.log``."""
        if not self.options.quiet:
            to_console(f"[run_scenario] {text}")
        if self._log is not None:
            self._log.write(f"{datetime.now().isoformat(timespec='milliseconds')} {text}\n")
            self._log.flush()

    def _env(self) -> dict[str, str]:
        env = dict(os.environ)
        env["ROS_DOMAIN_ID"] = str(self.domain_id)
        if self.options.localhost_only:
            env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        env.setdefault(DDS_PROFILE_VARIABLE, str(dds_profile()))  # a user's own profile rules, if set
        env["PYTHONUNBUFFERED"] = "1"
        env["RCUTILS_COLORIZED_OUTPUT"] = "0"
        return env

    def _dead_child(self) -> tuple[str, int] | None:
        for name, child in self.children.items():
            if not child.alive():
                return name, child.proc.returncode
        return None

    def _on_signal(self, signum: int, _frame: Any) -> None:
        if self._stop_signal is None:
            self._stop_signal = signum

    # --- the run --------------------------------------------------------------
    def run(self) -> RunResult:
        previous = {}
        if threading.current_thread() is threading.main_thread():
            previous = {s: signal.signal(s, self._on_signal) for s in stop_signals()}
        try:
            try:
                build_cores(self.scenario, self.options.overrides)
            except StartupRefusedError as exc:
                # Nothing exists yet: no run folder, no lock, no process.
                self.say(f"FAILED (start-up refused: {exc}); nothing was started")
                return RunResult(self.out_dir, EXIT_STARTUP, f"start-up refused: {exc}", exc.node, None)
            check_free(self.out_dir)
            try:
                check_space(self.out_dir, self.scenario.duration, self.scenario.dt)
            except NoRoomError as exc:
                self.say(f"FAILED (start-up refused: {exc}); nothing was started")
                return RunResult(self.out_dir, EXIT_STARTUP, f"start-up refused: {exc}", None, None)
            with DomainLock(self.options.domain_id) as lock:
                self.domain_id = lock.domain_id
                folder, outcome = self._run_graph()
            return self._finish(folder, outcome)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
            if self._log is not None:
                self._log.close()
                self._log = None

    def _run_graph(self) -> tuple[RunFolder, Outcome]:
        o = self.options
        view = None if self.view_address is None else {"host": self.view_address[0], "port": self.view_address[1]}
        if view is not None and self.pilot_token:
            view.update(accept_pilot=True, pilot_token=self.pilot_token, console_port=self.console_port)
        recorder = {"progress_period": 0.2, **o.overrides.get(RECORDER, {})}
        folder, files = prepare(self.out_dir, self.scenario, o.overrides, recorder, view, self._consequence())
        self._log = open(folder.log("run_scenario"), "a", encoding="utf-8")
        self.say(
            f"{self.scenario.name}: {self.scenario.duration:.1f} s, {self.scenario.mode}, {o.runtime}, "
            f"output {self.out_dir}"
        )
        try:
            if self.view_address is not None:
                self._start_view(folder, files)
            self.children = processes.start_graph(o.runtime, folder, files, self._env(), o.executor, o.prefixes)
            holder = next(iter(self.children.values()))
            self.recorder.follow(holder.proc.stdout)
            outcome = self._start_and_watch()
        finally:
            killed = processes.stop_graph(self.children, lambda: self.recorder.finals)
            self.recorder.join(timeout=1.0)
            for child in self.children.values():
                child.close()
            killed += self._stop_view()
        self.killed = killed
        if killed:
            self.say(f"killed after the stop budget: {', '.join(killed)} (the bag may be incomplete)")
        return folder, outcome

    def _consequence(self) -> dict[str, Any] | None:
        """The consequence analysis's parameters (None: not asked for): the allocator's vessel, the
        scenario's limits, the scheduler, then the run's own settings of it."""
        o = self.options
        if not o.consequence:
            return None
        vessel = node_values(self.scenario, ALLOCATOR, o.overrides).get("vessel_file", ConsequenceConfig.vessel_file)
        values = {"vessel_file": vessel, **(self.scenario.raw.get("limits") or {})}
        if self.scenario.mode == "lockstep":
            values["cpu_share"] = LOCKSTEP_CPU_SHARE  # the loop runs flat out beside the workers
        if o.scheduler:
            values["scheduler"] = o.scheduler
        return {**values, **o.overrides.get(CONSEQUENCE, {})}

    def _start_view(self, folder: RunFolder, files: dict) -> None:
        host, port = self.view_address
        if host not in LOOPBACK:
            self.say(f"WARNING: the Foxglove live view listens on {host}: anyone who can reach it sees the run")
        self.view = processes.start_live_view(folder, files, self._env(), idle=not self.pilot_token)
        self.say(f"Foxglove live view: ws://{host}:{port} (Foxglove: Open connection, Foxglove WebSocket)")
        if self.pilot_token:
            self.say(f'pilot: call /pilot/take_command with {{"token": "{self.pilot_token}"}} to take command')
            self.say(f"console: {self.console_url}")

    def _view_failed(self) -> str | None:
        """Why the live view's process is gone before the run's end, or None."""
        if self.view is None or self.view.alive():
            return None
        return f"the live view exited with code {self.view.proc.returncode}; see {self.view.log_path}"

    def _stop_view(self) -> list[str]:
        if self.view is None:
            return []
        if (failed := self._view_failed()) is not None:
            self.say(f"WARNING: {failed} (the run went on without it)")
        killed = processes.stop_child(self.view, VIEW_STOP_BUDGET_S)
        self.view.close()
        return [self.view.name] if killed else []

    def _start_and_watch(self) -> Outcome:
        o = self.options

        def problem() -> str | None:
            if self._stop_signal is not None:
                return "interrupted during start-up"
            if (foreign := self.recorder.foreign_stop()) is not None:
                return foreign
            dead = self._dead_child()
            if dead is None and (failed := self._view_failed()) is not None:
                return failed + ", during start-up"
            return f"{dead[0]} exited with code {dead[1]} during start-up" if dead else None

        trouble, message = start_when_ready(
            self.domain_id,
            o.localhost_only,
            time.monotonic() + o.startup_timeout,
            problem,
            lambda: self.recorder.ready,
            (CONSEQUENCE,) if o.consequence else (),
        )
        if trouble is not None:
            if self._stop_signal is not None:
                return Outcome("signal", f"{signal.Signals(self._stop_signal).name} received during start-up")
            if (foreign := self.recorder.foreign_stop()) is not None:
                return Outcome("foreign_publisher", foreign + ", during start-up")
            dead = self._dead_child()
            return Outcome("startup", trouble, dead[0] if dead else None)
        self.say(f"time started ({message}); domain {self.domain_id}")
        on_progress = (lambda p: o.on_progress(self, p)) if o.on_progress is not None else None
        outcome = watch(
            self.recorder,
            self.scenario.duration,
            o.stall_timeout,
            lambda: self._stop_signal,
            self._dead_child,
            ProgressLine(self.scenario.duration, o.quiet),
            on_progress,
            self.say,
        )
        sim = self.children.get("marine_sim")
        if outcome.kind == "node_failed" and sim is not None and outcome.failed != "marine_sim":
            # Keep recording while the plant falls back to zero thrust.
            end = time.monotonic() + o.fault_grace
            while time.monotonic() < end and sim.alive() and self._stop_signal is None:
                time.sleep(0.05)
        return outcome

    def _finish(self, folder: RunFolder, outcome: Outcome) -> RunResult:
        code = {
            "completed": EXIT_OK,
            "node_failed": EXIT_NODE_FAILED,
            "stalled": EXIT_STALLED,
            "startup": EXIT_STARTUP,
            "recording_failed": EXIT_RECORDING,
            "foreign_publisher": EXIT_FOREIGN,
        }.get(outcome.kind)
        if outcome.kind == "signal":
            code = 128 + (self._stop_signal or signal.SIGINT)
            self.say(f"stopped ({outcome.reason}) at t = {self.recorder.sim_time:.2f} s")
        elif code == EXIT_OK:
            contaminated = " (contaminated: foreign publishers on the loop)" if self.recorder.foreign else ""
            alarms = self.recorder.alarms_text()
            alarmed = f", WITH ALARMS: {alarms}" if alarms else ""
            self.say(f"completed{contaminated}{alarmed}: {self.out_dir}")
        else:
            where = folder.log(outcome.failed) if outcome.failed else None
            self.say(f"FAILED ({outcome.reason})" + (f"; see {where}" if where else ""))
            if outcome.failed and where and where.is_file() and not self.options.quiet:
                tail = where.read_text(encoding="utf-8", errors="replace").strip().splitlines()[-5:]
                for text in tail:
                    to_console(f"[run_scenario]   {text}")
        metrics = None
        if any(folder.bag.glob("*.mcap")):  # closed or not: a damaged bag is read as far as it goes
            record = RunRecord(
                scenario=self.scenario.name,
                mode=self.scenario.mode,
                duration_s=self.scenario.duration,
                runtime=self.options.runtime,
                executor=self.options.executor,
                domain_id=self.domain_id,
                exit_code=code,
                result=outcome.reason,
                recorder_closed=self.recorder.closed,
            )
            stopped = outcome.kind == "signal"
            try:
                metrics = write_report(folder.root, record, plots=self.options.plots and not stopped, quick=stopped)
            except Exception as exc:  # a report that cannot be made must not hide how the run ended
                self.say(f"report failed ({type(exc).__name__}: {exc}); the run's exit code stands")
            if stopped:
                self.say(f"figures and full metrics: scripts/plot_run.py {folder.bag}")
        return RunResult(self.out_dir, code, outcome.reason, outcome.failed, metrics, self.killed)


def run_scenario(options: RunOptions) -> RunResult:
    return Orchestrator(options).run()


__all__ = [
    "EXIT_FOREIGN",
    "EXIT_NODE_FAILED",
    "EXIT_OK",
    "EXIT_RECORDING",
    "EXIT_STALLED",
    "EXIT_STARTUP",
    "RunOptions",
    "RunResult",
    "run_scenario",
]
