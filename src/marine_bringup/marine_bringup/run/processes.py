"""Starting and stopping the graph's processes: one per node, or one composed container.

``processes`` runtime: each node and the recorder from its installed
executable, in a process (and process group) of its own; a node that dies
takes nothing else down. ``composed`` runtime: one ``graph_container``
process holding the three nodes and the recorder on one executor (see
``container.py``). In both, the recorder's JSON events arrive on the stdout
of the process that holds it.
"""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

from marine_bringup.run.run_folder import RunFolder
from marine_common.ros.graph_nodes import CONSEQUENCE, GUIDANCE, LIVE_VIEW, LOOP_NODES, NODES, RECORDER

RUNTIMES = ("composed", "processes")
COMPOSED = "graph"  # name of the composed container's process
BRINGUP = "marine_bringup"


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
    """One process of the graph, with its log file."""

    def __init__(
        self, name: str, argv: list[str], env: dict[str, str], log_path: Path, pipe_stdout: bool, idle: bool = False
    ) -> None:
        self.name = name
        self.log_path = log_path
        self._log = open(log_path, "w", encoding="utf-8")
        self.proc = subprocess.Popen(
            argv,
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE if pipe_stdout else self._log,
            stderr=self._log,
            preexec_fn=(lambda: (_die_with_parent(), _idle_priority())) if idle else _die_with_parent,
            text=True,
            bufsize=1,
        )

    def alive(self) -> bool:
        return self.proc.poll() is None

    def signal(self, sig: int = signal.SIGINT) -> None:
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
        if self.proc.stdout is not None:
            self.proc.stdout.close()
        self._log.close()


def _params_args(files: list[Path]) -> list[str]:
    return [a for f in files for a in ("--params-file", str(f))]


def _node_argv(name: str, files: list[Path]) -> list[str]:
    node = NODES[name]
    return [str(executable(node.package, node.executable)), "--ros-args", *_params_args(files)]


def start_graph(
    runtime: str,
    folder: RunFolder,
    files: dict[str, list[Path]],
    env: dict[str, str],
    executor: str,
    prefixes: dict[str, list[str]] | None = None,
) -> dict[str, Child]:
    """Start the graph; returns {process name: child}, the one holding the recorder first.

    ``prefixes``: {process name: argv put before its command}, as a launch file's ``prefix``
    (e.g. ``ip netns exec HOST`` to start a node in another network namespace); the caller
    checks them first (:func:`check_prefixes`)."""
    prefixes = prefixes or {}

    def start(name: str, argv: list[str], pipe_stdout: bool) -> Child:
        return Child(name, prefixes.get(name, []) + argv, env, folder.log(name), pipe_stdout)

    if runtime == "composed":
        argv = [
            str(executable(BRINGUP, "graph_container")),
            "--executor",
            executor,
            RECORDER + ":" + ",".join(str(f) for f in files[RECORDER]),
        ]
        argv += [node + ":" + ",".join(str(f) for f in files[node]) for node in LOOP_NODES]
        children = {COMPOSED: start(COMPOSED, argv, True)}
    elif runtime == "processes":
        children = {RECORDER: start(RECORDER, _node_argv(RECORDER, files[RECORDER]), True)}
        for node in LOOP_NODES:
            argv = _node_argv(node, files[node])
            argv += ["-p", f"executor:={executor}"]
            children[node] = start(node, argv, False)
    else:
        raise ValueError(f"unknown runtime {runtime!r} ({', '.join(RUNTIMES)})")
    # Off the loop, in a process of its own in either runtime: its work never delays a step.
    children[GUIDANCE] = start(GUIDANCE, _node_argv(GUIDANCE, files[GUIDANCE]), False)
    if CONSEQUENCE in files:
        # At the idle CPU priority, which its worker processes inherit: the loop never waits for them.
        argv = prefixes.get(CONSEQUENCE, []) + _node_argv(CONSEQUENCE, files[CONSEQUENCE])
        children[CONSEQUENCE] = Child(CONSEQUENCE, argv, env, folder.log(CONSEQUENCE), False, idle=True)
    return children


def _idle_priority() -> None:
    """In the child: Linux's SCHED_IDLE, the lowest CPU priority (any other task preempts it at once);
    where it is refused, niceness 19."""
    try:
        os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
    except (AttributeError, OSError):
        os.nice(19)


def start_live_view(folder: RunFolder, files: dict[str, list[Path]], env: dict[str, str], idle: bool = True) -> Child:
    """The live view (``--foxglove``): a process of its own in either runtime, so that its sending
    never shares the graph's executor or interpreter, at the idle CPU priority: on a busy machine it
    gets what the graph leaves (its readers then lose messages to it), never the other way round.
    With a pilot (``idle`` false) at the normal priority: the idle one would starve the pilot's path."""
    return Child(LIVE_VIEW, _node_argv(LIVE_VIEW, files[LIVE_VIEW]), env, folder.log(LIVE_VIEW), False, idle=idle)


def stop_child(child: Child, budget_s: float) -> bool:
    """SIGTERM, then SIGKILL at ``budget_s``; True if it had to be killed."""
    child.signal(signal.SIGTERM)
    if child.wait(budget_s):
        return False
    child.signal(signal.SIGKILL)
    child.wait(0.3)
    return True


def check_prefixes(runtime: str, prefixes: dict[str, list[str]]) -> None:
    """Raise ValueError naming a prefixed process that ``runtime`` does not start."""
    unknown = set(prefixes) - set(process_names(runtime))
    if unknown:
        raise ValueError(
            f"command prefix for {', '.join(sorted(unknown))}: the {runtime} runtime starts "
            f"{', '.join(process_names(runtime))}"
        )


def process_names(runtime: str) -> tuple[str, ...]:
    """The processes a runtime starts."""
    if runtime == "composed":
        return (COMPOSED, GUIDANCE)
    if runtime != "processes":
        raise ValueError(f"unknown runtime {runtime!r} ({', '.join(RUNTIMES)})")
    return (RECORDER, *LOOP_NODES, GUIDANCE)


def stop_graph(children: dict[str, Child], finals: Callable[[], set[str]], budget_s: float = 1.5) -> list[str]:
    """Stop the graph in ``budget_s``; returns the names of the processes that had to be killed.

    SIGTERM the nodes first (time stops; each publishes its final counts and stays); once the
    recorder has written the final counts of every node still running (``finals()``, from its
    events), or at 0.4 of the budget, a second SIGTERM releases them (``runtime.released``);
    then the recorder (drain, close). SIGKILL what is left at its deadline (0.6 of the budget for
    the nodes, the whole for the recorder). SIGTERM rather than SIGINT: OSQP takes SIGINT for
    itself while it solves."""
    start = time.monotonic()
    killed = []
    recorder = children.get(RECORDER)
    nodes = [c for n, c in children.items() if n != RECORDER]
    for child in nodes:
        child.signal(signal.SIGTERM)
    if recorder is not None:
        release_at = start + 0.4 * budget_s
        while time.monotonic() < release_at and any(c.alive() and c.name not in finals() for c in nodes):
            time.sleep(0.005)
        for child in nodes:
            child.signal(signal.SIGTERM)
    node_deadline = start + (0.6 if recorder is not None else 1.0) * budget_s
    for child in nodes:
        if not child.wait(node_deadline - time.monotonic()):
            child.signal(signal.SIGKILL)
            child.wait(0.3)
            killed.append(child.name)
    if recorder is not None and stop_child(recorder, start + budget_s - time.monotonic()):
        killed.append(recorder.name)
    return killed
