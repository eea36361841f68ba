"""Run a scenario through the real graph: three node processes and a recorder.

``run_scenario(RunOptions(...))`` is the Python API; ``scripts/run_scenario.py``
is its command line. A run:

1. makes the run folder (bag/, logs/, params/, plots/, scenario copy);
2. takes a ROS_DOMAIN_ID of its own (a lock file per id, so that parallel
   runs never share one) and localhost-only discovery unless told otherwise;
3. starts the recorder and the nodes from their installed executables with
   ``--ros-args --params-file ...``, each in its own process group;
4. waits until every node is up with its topics on the graph and the
   recorder has matched every publisher, then calls /marine_sim/start;
5. follows progress (sim time, real-time factor, position error) and
   watches the children: a dead child or a stalled clock ends the run with
   a non-zero exit naming the node;
6. stops the nodes, then the recorder (which drains and closes the bag), all
   within 5 s, on completion, on failure and on SIGINT/SIGTERM;
7. reads the bag back, writes metrics.json and the figures.
"""

from __future__ import annotations

import ctypes
import fcntl
import json
import math
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Any

from marine_bringup.scenario import EXECUTABLES, NODES, Scenario, load_scenario, params_yaml

# Exit codes; a signal SIG ends the run with 128 + SIG (130 for SIGINT, 143 for SIGTERM).
EXIT_OK, EXIT_NODE_FAILED, EXIT_STALLED, EXIT_STARTUP = 0, 3, 4, 5

# Topic -> (publishing nodes, subscribing nodes) that must be on the graph before time starts.
GRAPH = {
    "/clock": ({"marine_sim"}, {"ship_controller", "thrust_allocator", "recorder"}),
    "/odom": ({"marine_sim"}, {"ship_controller", "recorder"}),
    "/applied_wrench": ({"marine_sim"}, {"recorder"}),
    "/tau": ({"ship_controller"}, {"thrust_allocator", "recorder"}),
    "/controller_state": ({"ship_controller"}, {"recorder"}),
    "/allocation_status": ({"thrust_allocator"}, {"ship_controller", "recorder"}),
    "/thruster_setpoints": ({"thrust_allocator"}, {"marine_sim", "recorder"}),
}
DOMAIN_RANGE = range(101, 201)


@dataclass
class RunOptions:
    scenario: Path
    out_dir: Path | None = None
    mode: str | None = None  # overrides the scenario's
    duration: float | None = None  # overrides the scenario's (s)
    domain_id: int | None = None
    localhost_only: bool = True
    overrides: dict[str, dict[str, Any]] = field(default_factory=dict)  # node -> extra parameters
    startup_timeout: float = 60.0  # wall s
    stall_timeout: float = 20.0  # wall s without sim-time progress
    fault_grace: float = 1.5  # wall s of recording after a node died (the plant's fallback)
    plots: bool = True
    quiet: bool = False
    on_progress: Callable[[Orchestrator, dict], None] | None = None  # called from the monitor loop


@dataclass
class RunResult:
    out_dir: Path
    exit_code: int
    reason: str
    failed_node: str | None
    metrics: dict[str, Any] | None


class DomainLock:
    """Exclusive use of one ROS_DOMAIN_ID on this machine, through a lock file per id."""

    def __init__(self, wanted: int | None, pool: range = DOMAIN_RANGE) -> None:
        self.domain_id: int | None = None
        self._file = None
        candidates = [wanted] if wanted is not None else random.sample(list(pool), len(pool))
        for domain in candidates:
            handle = open(Path(tempfile.gettempdir()) / f"marine-ros-domain-{domain}.lock", "w")
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                handle.close()
                continue
            self.domain_id, self._file = domain, handle
            return
        raise RuntimeError(
            f"ROS_DOMAIN_ID {wanted} is in use by another run" if wanted is not None else "no free ROS_DOMAIN_ID"
        )

    def release(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None


def _die_with_parent() -> None:
    """In the child: get SIGTERM if the orchestrator dies (Linux), and a process group of its own."""
    os.setsid()
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def executable(package: str, name: str) -> Path:
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        path = Path(get_package_prefix(package)) / "lib" / package / name
    except PackageNotFoundError:
        raise RuntimeError(
            f"package {package} is not installed in this environment: run scripts/bootstrap.sh and "
            "source scripts/env.sh"
        ) from None
    if not os.access(path, os.X_OK):
        raise RuntimeError(f"{path} is missing or not executable: rebuild with colcon build")
    return path


class Child:
    def __init__(self, name: str, argv: list[str], env: dict[str, str], log_path: Path, pipe_stdout: bool) -> None:
        self.name = name
        self.log_path = log_path
        self._log = open(log_path, "w", encoding="utf-8")
        self.proc = subprocess.Popen(
            argv,
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE if pipe_stdout else self._log,
            stderr=self._log,
            preexec_fn=_die_with_parent,
            text=True,
            bufsize=1,
        )

    def alive(self) -> bool:
        return self.proc.poll() is None

    def stop(self, sig: int = signal.SIGINT) -> None:
        if self.alive():
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                pass

    def wait(self, timeout: float) -> bool:
        try:
            self.proc.wait(timeout=max(timeout, 0.0))
            return True
        except subprocess.TimeoutExpired:
            return False

    def close(self) -> None:
        self._log.close()


class Orchestrator:
    def __init__(self, options: RunOptions) -> None:
        self.options = options
        self.scenario: Scenario = load_scenario(options.scenario)
        if options.mode is not None:
            self.scenario.mode = options.mode
        if options.duration is not None:
            if not (math.isfinite(options.duration) and options.duration > 0):
                raise ValueError("duration must be positive")
            self.scenario.duration = float(options.duration)
        stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
        self.out_dir = Path(options.out_dir) if options.out_dir else Path("runs") / f"{self.scenario.name}-{stamp}"
        self.children: dict[str, Child] = {}
        self.progress: dict[str, Any] = {}
        self.events: list[dict] = []
        self.recorder_closed: dict | None = None
        self._stop_signal: int | None = None
        self._lock: DomainLock | None = None
        self.domain_id: int | None = None
        self._reader: threading.Thread | None = None

    # --- output ---------------------------------------------------------------
    def say(self, text: str) -> None:
        if not self.options.quiet:
            print(f"[run_scenario] {text}", flush=True)

    def _prepare(self) -> dict[str, list[Path]]:
        if self.out_dir.exists() and any(self.out_dir.iterdir()):
            raise RuntimeError(f"{self.out_dir} exists and is not empty")
        for sub in ("logs", "params", "plots"):
            (self.out_dir / sub).mkdir(parents=True, exist_ok=True)
        if self.scenario.path is not None:
            shutil.copy(self.scenario.path, self.out_dir / "scenario.yaml")
        files: dict[str, list[Path]] = {}
        from ament_index_python.packages import get_package_share_directory

        for node in NODES:
            base = self.scenario.params_files.get(node) or (
                Path(get_package_share_directory(node)) / "config" / f"{node}.yaml"
            )
            copied = self.out_dir / "params" / f"{node}.yaml"
            shutil.copy(base, copied)
            values = self.scenario.node_overrides(node)
            values.update(self.options.overrides.get(node, {}))
            if node == "marine_sim":
                values.update(mode=self.scenario.mode, duration=self.scenario.duration, autostart=False)
            run_file = self.out_dir / "params" / f"{node}.run.yaml"
            run_file.write_text(
                "# Set by the scenario and the orchestrator; applied after "
                + copied.name
                + "\n"
                + params_yaml(node, values),
                encoding="utf-8",
            )
            files[node] = [copied, run_file]
        return files

    # --- children -------------------------------------------------------------
    def _env(self) -> dict[str, str]:
        env = dict(os.environ)
        env["ROS_DOMAIN_ID"] = str(self._lock.domain_id)
        if self.options.localhost_only:
            env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        env["PYTHONUNBUFFERED"] = "1"
        env["RCUTILS_COLORIZED_OUTPUT"] = "0"
        return env

    def _start_children(self, files: dict[str, list[Path]]) -> None:
        env = self._env()
        recorder = [
            str(executable("marine_bringup", "recorder")),
            "--ros-args",
            "-p",
            f"output:={(self.out_dir / 'bag').resolve()}",
            "-p",
            "progress_period:=0.5",
        ]
        self.children["recorder"] = Child("recorder", recorder, env, self.out_dir / "logs" / "recorder.log", True)
        self._reader = threading.Thread(target=self._read_recorder, daemon=True)
        self._reader.start()
        for node in NODES:
            argv = [str(executable(node, EXECUTABLES[node])), "--ros-args"]
            for f in files[node]:
                argv += ["--params-file", str(f.resolve())]
            self.children[node] = Child(node, argv, env, self.out_dir / "logs" / f"{node}.log", False)

    def _read_recorder(self) -> None:
        stream = self.children["recorder"].proc.stdout
        for line in stream:
            try:
                event = json.loads(line)
            except json.JSONDecodeError:
                continue
            self.events.append(event)
            if event.get("event") == "progress":
                self.progress = event
            elif event.get("event") == "closed":
                self.recorder_closed = event

    def _dead_child(self) -> str | None:
        for name, child in self.children.items():
            if not child.alive():
                return name
        return None

    # --- graph ----------------------------------------------------------------
    def _wait_graph(self, deadline: float) -> str | None:
        """None when the graph is complete; else what is missing at the deadline."""
        import rclpy
        from rclpy.context import Context

        # The domain goes to rclpy.init; the discovery range is only read from the environment.
        if self.options.localhost_only:
            os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        context = Context()
        rclpy.init(
            context=context,
            domain_id=self._lock.domain_id,
            signal_handler_options=rclpy.signals.SignalHandlerOptions.NO,
        )
        missing = "the graph"
        try:
            node = rclpy.create_node("run_scenario", context=context, start_parameter_services=False)
            try:
                while time.monotonic() < deadline and self._stop_signal is None:
                    dead = self._dead_child()
                    if dead is not None:
                        return f"{dead} exited during start-up"
                    missing = self._graph_missing(node)
                    if missing is None and any(e.get("event") == "ready" for e in self.events):
                        time.sleep(0.3)  # let the last matches settle on every side
                        return self._call_start(node, context, deadline)
                    if missing is None:
                        missing = "the recorder's matches"
                    time.sleep(0.1)
                return f"start-up timed out waiting for {missing}"
            finally:
                node.destroy_node()
        finally:
            rclpy.try_shutdown(context=context)

    @staticmethod
    def _graph_missing(node) -> str | None:
        names = set(node.get_node_names())
        for wanted in (*NODES, "recorder"):
            if wanted not in names:
                return f"node {wanted}"
        for topic, (pubs, subs) in GRAPH.items():
            have_pubs = {i.node_name for i in node.get_publishers_info_by_topic(topic)}
            have_subs = {i.node_name for i in node.get_subscriptions_info_by_topic(topic)}
            if not pubs <= have_pubs:
                return f"publishers of {topic}: {sorted(pubs - have_pubs)}"
            if not subs <= have_subs:
                return f"subscribers of {topic}: {sorted(subs - have_subs)}"
        return None

    def _call_start(self, node, context, deadline: float) -> str | None:
        import rclpy
        from std_srvs.srv import Trigger

        client = node.create_client(Trigger, "/marine_sim/start")
        if not client.wait_for_service(timeout_sec=max(1.0, deadline - time.monotonic())):
            return "the /marine_sim/start service did not appear"
        future = client.call_async(Trigger.Request())
        executor = rclpy.executors.SingleThreadedExecutor(context=context)
        executor.add_node(node)
        executor.spin_until_future_complete(future, timeout_sec=10.0)
        if not future.done() or not future.result().success:
            return f"/marine_sim/start failed: {future.result().message if future.done() else 'no answer'}"
        self.say(f"time started ({future.result().message}); domain {self._lock.domain_id}")
        return None

    # --- monitoring -----------------------------------------------------------
    def _show(self, started: float, final: bool = False) -> None:
        p = self.progress
        t = p.get("t") or 0.0
        wall = time.monotonic() - started
        err = p.get("position_error")
        line = (
            f"t = {t:7.2f} / {self.scenario.duration:.1f} s   RTF {t / wall if wall > 0 else 0:5.2f}   "
            f"position error {err * 1000 if err is not None else float('nan'):9.2f} mm"
        )
        if self.options.quiet:
            return
        if sys.stdout.isatty():
            print("\r" + line, end="\n" if final else "", flush=True)
        else:
            print(f"[run_scenario] {line}", flush=True)

    def _monitor(self, started: float) -> tuple[int, str, str | None]:
        last_t, last_change = -1.0, time.monotonic()
        last_shown = 0.0
        while True:
            if self._stop_signal is not None:
                return 128 + self._stop_signal, f"{signal.Signals(self._stop_signal).name} received", None
            dead = self._dead_child()
            if dead is not None:
                code = self.children[dead].proc.returncode
                return EXIT_NODE_FAILED, f"{dead} exited with code {code} during the run", dead
            t = self.progress.get("t") or 0.0
            now = time.monotonic()
            if t > last_t:
                last_t, last_change = t, now
            elif now - last_change > self.options.stall_timeout:
                return EXIT_STALLED, f"sim time stalled at {t:.3f} s for {self.options.stall_timeout:.0f} s", None
            if t >= self.scenario.duration - 1e-6:
                self._show(started, final=sys.stdout.isatty())
                return EXIT_OK, "completed", None
            if self.options.on_progress is not None:
                self.options.on_progress(self, self.progress)
            interval = 0.5 if sys.stdout.isatty() else 10.0
            if now - last_shown >= interval and self.progress:
                self._show(started)
                last_shown = now
            time.sleep(0.05)

    # --- stopping ---------------------------------------------------------------
    def _stop_all(self) -> None:
        """Nodes first (time stops), then the recorder (drain, close); everything reaped within 5 s."""
        deadline = time.monotonic() + 5.0
        nodes = [c for n, c in self.children.items() if n != "recorder"]
        for child in nodes:
            child.stop(signal.SIGINT)
        for child in nodes:
            if not child.wait(deadline - 2.0 - time.monotonic()):
                child.stop(signal.SIGKILL)
                child.wait(0.5)
        recorder = self.children.get("recorder")
        if recorder is not None:
            recorder.stop(signal.SIGINT)
            if not recorder.wait(deadline - time.monotonic() - 0.3):
                self.say("recorder did not close in time: killed (the bag may be incomplete)")
                recorder.stop(signal.SIGKILL)
                recorder.wait(0.3)
            if self._reader is not None:
                self._reader.join(timeout=1.0)
        for child in self.children.values():
            child.close()

    def _on_signal(self, signum: int, _frame: Any) -> None:
        self._stop_signal = signum

    # --- the run --------------------------------------------------------------
    def run(self) -> RunResult:
        previous = {}
        if threading.current_thread() is threading.main_thread():
            previous = {s: signal.signal(s, self._on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        failed_node = None
        try:
            files = self._prepare()
            self._lock = DomainLock(self.options.domain_id)
            self.domain_id = self._lock.domain_id
            self.say(
                f"{self.scenario.name}: {self.scenario.duration:.1f} s, {self.scenario.mode}, output {self.out_dir}"
            )
            self._start_children(files)
            problem = self._wait_graph(time.monotonic() + self.options.startup_timeout)
            if problem is not None:
                code, reason = (
                    (128 + self._stop_signal, "interrupted during start-up")
                    if self._stop_signal
                    else (EXIT_STARTUP, problem)
                )
                dead = self._dead_child()
                failed_node = dead
            else:
                started = time.monotonic()
                code, reason, failed_node = self._monitor(started)
                if failed_node is not None and failed_node != "marine_sim":
                    # Keep recording while the plant falls back to zero thrust.
                    end = time.monotonic() + self.options.fault_grace
                    while time.monotonic() < end and self.children["marine_sim"].alive():
                        time.sleep(0.05)
        except Exception:
            self._stop_all()
            raise
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
        self._stop_all()
        if self._lock is not None:
            self._lock.release()
        if code == EXIT_OK:
            self.say(f"completed: {self.out_dir}")
        else:
            self.say(
                f"FAILED ({reason})"
                + (f"; see {self.out_dir / 'logs' / (failed_node + '.log')}" if failed_node else "")
            )
        metrics = None
        if (self.out_dir / "bag" / "metadata.yaml").is_file():
            from marine_bringup.report import write_report

            metrics = write_report(self.out_dir, self, code, reason, plots=self.options.plots)
        return RunResult(self.out_dir, code, reason, failed_node, metrics)


def run_scenario(options: RunOptions) -> RunResult:
    return Orchestrator(options).run()
