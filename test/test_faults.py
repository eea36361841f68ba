"""Faults in the running graph: killed nodes, signals to the orchestrator, fuzzed inputs, parallel runs."""

from __future__ import annotations

import json
import math
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from graph_helpers import ROOT, assert_counts_consistent, kill_at, mcap_summary, read_with_rosbags, scenario, stamp_s
from marine_bringup.analysis.bag import LOOP_TOPICS
from marine_bringup.analysis.report import compute_metrics
from marine_bringup.run.orchestrator import EXIT_NODE_FAILED, RunOptions, run_scenario

# One worker runs this file and the other one of this group in turn (scripts/run_tests.sh: --dist
# loadgroup): the kill -9 and stop-time bounds are wall-clock, and the two-host runs load both cores.
pytestmark = [pytest.mark.graph, pytest.mark.xdist_group("wall_clock_graphs")]
FAST_FALLBACK = {"marine_sim": {"lockstep_timeout": 0.3}}


@pytest.mark.parametrize("victim", ["ship_controller", "thrust_allocator"])
def test_kill_9_of_a_node_mid_run(tmp_path, victim):
    output = {"ship_controller": "/tau", "thrust_allocator": "/thruster_setpoints"}[victim]
    kill_at_3s, killed = kill_at(victim, 3.0, heard_on=output)
    result = run_scenario(
        RunOptions(
            scenario(tmp_path, duration=30.0, nodes=FAST_FALLBACK),
            out_dir=tmp_path / "run",
            quiet=True,
            plots=False,
            on_progress=kill_at_3s,
            # The plant needs about 1 s of wall time to run past command_timeout after the kill (0.3 s
            # of lockstep wait, then over 0.5 s of sim time at 10 ms per degraded step); in loaded
            # suite runs it has stalled 0.7-1 s right after a peer's kill -9 (cause not found).
            fault_grace=4.0,
            runtime="processes",  # fault isolation: one process per node
        )
    )
    assert killed
    assert result.exit_code == EXIT_NODE_FAILED
    assert result.failed_node == victim and victim in result.reason
    bag = result.out_dir / "bag"
    counts = mcap_summary(bag)  # closed, with its summary
    messages = read_with_rosbags(bag)
    assert counts["/odom"] == len(messages["/odom"]) > 300  # everything up to the fault and beyond
    last_command = max(stamp_s(m) for _, m in messages["/thruster_setpoints"])
    # Killed mid-send, the allocator's last setpoints can reach the plant and not the recorder:
    # the plant's last command is then one step (0.01 s) later than the bag's.
    after = [m for _, m in messages["/applied_wrench"] if stamp_s(m) > last_command + 0.01 + 0.5 + 1e-6]
    assert after, "the plant did not run past command_timeout after the fault"
    assert all(m.wrench.force.x == m.wrench.force.y == m.wrench.torque.z == 0.0 for m in after)
    log = (result.out_dir / "logs" / "marine_sim.log").read_text()
    assert "zero thrust" in log
    # The killed node's last counts predate what it published after them: its losses are not known.
    lost = result.metrics["messages_lost"]
    assert lost[output] is None and lost["/odom"] == 0


def started_run(
    tmp_path, runtime: str, *options: str, out: Path | None = None, duration: float = 100.0, **popen
) -> tuple[subprocess.Popen, Path]:
    """A paper run (``duration`` s, more command-line ``options``) by the orchestrator's command into
    ``out`` (default tmp_path/run), once its time has started; its run folder."""
    out = out or tmp_path / "run"
    argv = [sys.executable, str(ROOT / "scripts" / "run_scenario.py"), str(scenario(tmp_path, duration=duration))]
    proc = subprocess.Popen(
        [*argv, "--out", str(out), "--runtime", runtime, *options],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        **popen,
    )
    for line in proc.stdout:
        if "time started" in line:
            break
    return proc, out


@pytest.mark.parametrize("runtime", ["composed", "processes"])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_signal_to_the_orchestrator_at_a_random_moment(tmp_path, sig, runtime):
    proc, out = started_run(tmp_path, runtime)
    time.sleep(random.uniform(0.2, 3.0))
    proc.send_signal(sig)
    sent = time.monotonic()
    output, _ = proc.communicate(timeout=60)
    exited = time.monotonic() - sent
    assert proc.returncode == 128 + sig
    # Every child is gone once the orchestrator is (it reaps them before it reports).
    leftover = subprocess.run(["pgrep", "-af", str(out)], capture_output=True, text=True).stdout
    assert not leftover, f"children still running {exited:.1f} s after {sig.name}:\n{leftover}"
    # A user's stop: said as such, with the bag closed and the metrics of the part that ran. Its 2 s
    # goal is measured by scripts/bench_stop.py; here a hang is caught by communicate's timeout, and
    # no child had to be killed at the stop budget.
    assert "killed after the stop budget" not in output, output
    assert "stopped" in output and "FAILED" not in output, output
    assert "killed after the stop budget" not in output, output  # each process stopped on its own
    bag = out / "bag"
    counts = mcap_summary(bag)
    messages = read_with_rosbags(bag)
    assert counts["/odom"] == len(messages["/odom"]) > 10
    metrics = json.loads((out / "metrics.json").read_text())
    assert_counts_consistent(metrics)
    assert metrics["run"]["exit_code"] == 128 + sig
    # The stopped run's windows come from the controller's running sums; they are the windows of
    # the bag, which the full report computes from every /odom and /controller_state.
    assert "partial" in metrics
    full, _ = compute_metrics(bag, out)
    assert [(w["t0"], w["t1"]) for w in metrics["windows"]] == [(w["t0"], w["t1"]) for w in full["windows"]]
    for got, want in zip(metrics["windows"], full["windows"], strict=True):
        for key in ("rms_position_error_m", "max_position_error_m", "rms_heading_error_deg"):
            assert got[key] == pytest.approx(want[key], rel=1e-9, abs=1e-12), key
    assert metrics["final_position_error_m"] == pytest.approx(full["final_position_error_m"], rel=1e-9)


def test_a_hang_up_ignored_at_start_stays_ignored(tmp_path):
    """Started under nohup (SIGHUP ignored), a closed terminal does not stop the run."""
    proc, out = started_run(tmp_path, "composed", preexec_fn=lambda: signal.signal(signal.SIGHUP, signal.SIG_IGN))
    proc.send_signal(signal.SIGHUP)
    time.sleep(1.5)
    assert proc.poll() is None, "the run stopped on an ignored SIGHUP"
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGINT
    assert "SIGINT received" in (out / "logs" / "run_scenario.log").read_text()


@pytest.mark.parametrize("runtime", ["composed", "processes"])
def test_the_bag_is_closed_when_the_orchestrator_is_killed(tmp_path, runtime):
    """kill -9 of the orchestrator: the graph goes with it (its parent's death signal), and the
    recorder, whose event pipe is now broken, still closes the bag: both readers read it."""
    proc, out = started_run(tmp_path, runtime)
    time.sleep(1.5)
    proc.kill()
    proc.wait(timeout=10)
    deadline = time.monotonic() + 10.0
    while subprocess.run(["pgrep", "-f", str(out)], capture_output=True).stdout and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not subprocess.run(["pgrep", "-af", str(out)], capture_output=True, text=True).stdout
    bag = out / "bag"
    counts = mcap_summary(bag)  # mcap's indexed reader: the summary is written
    messages = read_with_rosbags(bag)  # rosbags: metadata.yaml is written
    assert counts["/odom"] == len(messages["/odom"]) > 10
    recorder_log = (out / "logs" / ("recorder.log" if runtime == "processes" else "graph.log")).read_text()
    assert "bag closed" in recorder_log and "Traceback" not in recorder_log


def test_a_recorder_stalled_at_the_stop_still_records_every_nodes_final_counts(tmp_path):
    """A recorder that takes nothing for 0.4 s as the nodes stop (a loaded machine): the nodes stay
    until it has written their final counts, so every loss is known. Without the release a node
    left 0.3 s after its final counts, and with it the sample: every count was "not known"."""
    proc, out = started_run(tmp_path, "processes")
    time.sleep(1.0)
    recorder = subprocess.run(["pgrep", "-f", f"recorder .*{out}"], capture_output=True, text=True).stdout.split()
    assert len(recorder) == 1, recorder
    os.kill(int(recorder[0]), signal.SIGSTOP)
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    time.sleep(0.4)
    os.kill(int(recorder[0]), signal.SIGCONT)
    output, _ = proc.communicate(timeout=60)
    exited = time.monotonic() - sent
    assert proc.returncode == 128 + signal.SIGINT, f"exit {proc.returncode} {exited:.2f} s after SIGINT"
    assert "killed after the stop budget" not in output, output
    assert_counts_consistent(json.loads((out / "metrics.json").read_text()))


class Fuzzer:
    """Publishes malformed and extreme messages into a running graph from a context of its own."""

    def __init__(self, domain_id: int) -> None:
        from geometry_msgs.msg import Wrench
        from nav_msgs.msg import Odometry

        from marine_bringup.harness.stranger import join_domain
        from marine_common.ros.qos import control_qos
        from marine_msgs.msg import ThrusterSetpoints

        self.context, self.node = join_domain(domain_id, "fuzzer")
        self.pubs = {
            "/odom": self.node.create_publisher(Odometry, "/odom", control_qos()),
            "/tau": self.node.create_publisher(Wrench, "/tau", control_qos()),
            "/thruster_setpoints": self.node.create_publisher(ThrusterSetpoints, "/thruster_setpoints", control_qos()),
        }
        self.sent = {"/odom": 0, "/tau": 0, "/tau_extreme": 0, "/thruster_setpoints": 0}

    def odometry(self, rng):
        from nav_msgs.msg import Odometry

        m = Odometry()
        m.pose.pose.orientation.w = 1.0
        kind = rng.integers(5)
        if kind == 0:
            m.pose.pose.position.x = float("nan")
        elif kind == 1:
            m.twist.twist.linear.y = float("inf")
        elif kind == 2:
            m.pose.pose.orientation.w = 0.0  # zero quaternion
        elif kind == 3:
            m.pose.pose.orientation.z = float("nan")
        # kind 4 (and all kinds): stamp 0, i.e. time going backwards for a running controller
        if kind == 4:
            m.pose.pose.position.x = 1e6
        return m

    def wrench(self, rng):
        from geometry_msgs.msg import Wrench

        m = Wrench()
        extreme = rng.integers(4) == 0
        values = (
            rng.choice([float("nan"), float("inf"), -float("inf")], size=3)
            if not extreme
            else (rng.choice([-1.0, 1.0], size=3) * 10.0 ** rng.uniform(3, 8, size=3))
        )
        if not extreme:
            values[rng.integers(3)] = float(rng.choice([float("nan"), float("inf")]))
        m.force.x, m.force.y, m.torque.z = (float(v) for v in values)
        return m, bool(extreme)

    def setpoints(self, rng, now_ns):
        from marine_common.ros.conversions import ns_to_stamp
        from marine_msgs.msg import ThrusterSetpoint, ThrusterSetpoints

        names = ["tunnel", "main_port", "main_starboard"]
        m = ThrusterSetpoints()
        kind = rng.integers(4)
        if kind == 0:
            names = names[:2]
        elif kind == 1:
            names = [*names[:2], "ghost"]
        m.thrusters = [ThrusterSetpoint(name=n, force_surge_n=1.0) for n in names]
        if kind == 2:
            m.thrusters[1].force_sway_n = float("nan")
        m.header.stamp = ns_to_stamp(now_ns + (10**12 if kind == 3 else 0))
        return m

    def run(self, count: int, now_ns) -> None:
        # Each topic has its graph subscriber and the recorder: wait for both matches, or the
        # first messages would go to nobody (volatile durability).
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline and any(p.get_subscription_count() < 2 for p in self.pubs.values()):
            time.sleep(0.01)
        rng = np.random.default_rng(42)
        for _ in range(count):
            topic = ("/odom", "/tau", "/thruster_setpoints")[int(rng.integers(3))]
            if topic == "/odom":
                self.pubs[topic].publish(self.odometry(rng))
                self.sent["/odom"] += 1
            elif topic == "/tau":
                msg, extreme = self.wrench(rng)
                self.pubs[topic].publish(msg)
                self.sent["/tau_extreme" if extreme else "/tau"] += 1
            else:
                self.pubs[topic].publish(self.setpoints(rng, now_ns()))
                self.sent["/thruster_setpoints"] += 1
            time.sleep(0.002)

    def close(self) -> None:
        from marine_bringup.harness.stranger import leave

        for pub in self.pubs.values():
            pub.wait_for_all_acked()
        leave(self.context, self.node)


def test_fuzzed_inputs_are_rejected_counted_and_contained(tmp_path):
    count = 1500
    state: dict = {}

    def fuzz(orch, progress):
        t = progress.get("t") or 0.0
        if "thread" not in state and t >= 2.0:
            fuzzer = Fuzzer(orch.domain_id)
            state["fuzzer"] = fuzzer
            state["thread"] = threading.Thread(
                target=fuzzer.run, args=(count, lambda: int((orch.progress.get("t") or 0.0) * 1e9)), daemon=True
            )
            state["thread"].start()

    # The fuzzer needs about 3.5 wall s for its 1500 messages (2 ms apart); the graph must still be
    # running when the last one arrives, or it is never seen: 90 s of sim time last 6 s or more even
    # at a real-time factor of 15 (30 s did not at the factor of 9 this machine reaches at times).
    result = run_scenario(
        RunOptions(
            # The fuzzer is a stranger on three loop topics: the run goes on (warn), marked contaminated.
            scenario(tmp_path, duration=90.0, foreign_publishers={"policy": "warn"}),
            out_dir=tmp_path / "run",
            quiet=True,
            plots=False,
            on_progress=fuzz,
            stall_timeout=60.0,
        )
    )
    state["thread"].join(timeout=60)
    state["fuzzer"].close()
    sent = state["fuzzer"].sent
    assert sum(sent.values()) == count
    assert result.exit_code == 0, result.reason  # nobody died
    metrics = result.metrics
    seen = {node: report["publishers"] for node, report in metrics["foreign_publishers"].items()}
    assert seen == {
        "ship_controller": "/fuzzer on /odom",
        "thrust_allocator": "/fuzzer on /tau",
        "marine_sim": "/fuzzer on /thruster_setpoints",
    }
    assert metrics["contaminated_from_s"] >= 2.0
    diagnostics = metrics["rejected_inputs"]
    assert diagnostics["ship_controller"] == sent["/odom"]
    assert diagnostics["thrust_allocator"] == sent["/tau"]
    assert diagnostics["marine_sim"] == sent["/thruster_setpoints"]
    messages = read_with_rosbags(result.out_dir / "bag")
    # Outputs of the graph stay finite and inside the thrust regions.
    # The bag's /tau also holds the fuzzer's wrenches: check the controller's commands via its state.
    states = messages["/controller_state"]
    assert all(
        np.all(np.isfinite([m.tau_commanded.force.x, m.tau_commanded.force.y, m.tau_commanded.torque.z]))
        for _, m in states
    )
    statuses = [m for _, m in messages["/allocation_status"]]
    assert all(math.isfinite(s.cost) and s.max_region_violation_n <= 1e-6 for s in statuses)
    assert metrics["setpoint_region_violation_max_n"] <= 1e-6
    applied = [(m.wrench.force.x, m.wrench.force.y, m.wrench.torque.z) for _, m in messages["/applied_wrench"]]
    assert np.all(np.isfinite(applied)) and np.max(np.abs(applied)) < 40.0
    # The bag holds the graph's own messages plus the fuzzer's.
    recorded, published = metrics["messages_recorded"], metrics["messages_published"]
    assert recorded["/odom"] == published["/odom"] + sent["/odom"]
    assert recorded["/tau"] == published["/tau"] + sent["/tau"] + sent["/tau_extreme"]
    assert recorded["/thruster_setpoints"] == published["/thruster_setpoints"] + sent["/thruster_setpoints"]


def test_two_runs_at_once_do_not_see_each_other(tmp_path):
    results = {}

    def run(name):
        folder = tmp_path / name
        folder.mkdir()
        results[name] = run_scenario(
            RunOptions(scenario(folder, name=name, duration=8.0), out_dir=folder / "run", quiet=True, plots=False)
        )

    threads = [threading.Thread(target=run, args=(n,)) for n in ("first", "second")]
    for th in threads:
        th.start()
    for th in threads:
        th.join(timeout=300)
    assert set(results) == {"first", "second"}
    for name, result in results.items():
        assert result.exit_code == 0, (name, result.reason)
        assert_counts_consistent(result.metrics)
        recorded = result.metrics["messages_recorded"]
        assert recorded["/odom"] == round(8.0 / 0.01) + 1  # its own steps only
        assert all(recorded[t] > 0 for t in LOOP_TOPICS)
    assert results["first"].metrics["run"]["domain_id"] != results["second"].metrics["run"]["domain_id"]


@pytest.fixture
def small_disk(tmp_path):
    """A 24 MiB tmpfs at tmp_path/disk, unmounted after the test (needs root; skipped otherwise)."""
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=24m", "tmpfs", str(disk)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.decode().strip()}")
    yield disk
    subprocess.run(["umount", "-l", str(disk)], check=False)


@pytest.mark.parametrize("runtime", ["composed", "processes"])
def test_a_disk_that_fills_mid_run_stops_the_recording_and_nothing_else(tmp_path, small_disk, runtime):
    """The run passes preflight (30 s need 7.5 MB of bag and the 16.8 MB reserve), then something
    else fills the disk: the recorder closes the bag while the reserve is left, the orchestrator
    stops the graph cleanly and exits 6, and every file it leaves is whole."""
    import shutil

    from marine_bringup.nodes.recorder_config import RecorderConfig

    proc, out = started_run(tmp_path, runtime, out=small_disk / "run", duration=30.0)
    room = shutil.disk_usage(small_disk).free - RecorderConfig.reserve_bytes - 1_000_000
    (small_disk / "filler").write_bytes(b"\0" * max(room, 0))  # another program takes the room
    output, _ = proc.communicate(timeout=120)
    assert proc.returncode == 6, output
    assert "FAILED (recording stopped at t = " in output and "killed after the stop budget" not in output, output
    bag = out / "bag"
    counts = mcap_summary(bag)
    messages = read_with_rosbags(bag)
    assert counts["/odom"] == len(messages["/odom"]) > 10
    metrics = json.loads((out / "metrics.json").read_text())  # whole, not half written
    assert metrics["run"]["exit_code"] == 6
    log = (out / "logs" / ("recorder.log" if runtime == "processes" else "graph.log")).read_text()
    assert "disk nearly full" in log and "Traceback" not in log
    assert not list(out.rglob("*.tmp"))


def fill_up(path: Path) -> int:
    """Write zeros to ``path`` until the disk is full (ENOSPC); returns the bytes written."""
    chunk, written = b"\0" * (1 << 20), 0
    with path.open("wb", buffering=0) as out:
        while True:
            try:
                written += out.write(chunk)
            except OSError:
                break
        for size in (1 << 16, 1 << 12, 1):  # the last few bytes too
            try:
                while True:
                    written += out.write(chunk[:size])
            except OSError:
                continue
    return written


@pytest.mark.parametrize("runtime", ["composed", "processes"])
def test_a_disk_filled_at_once_stops_the_recording_at_the_write_that_fails(tmp_path, small_disk, runtime):
    """Another program fills the disk to its last byte between two of the recorder's free-space checks
    (here never: once every 1000 s). The recorder's next write fails with ENOSPC; it lets go of its
    ballast, closes the bag and tells the orchestrator, which stops the graph cleanly and exits 6."""
    options = ("--set", "recorder.space_check_period=1000")
    proc, out = started_run(tmp_path, runtime, *options, out=small_disk / "run", duration=30.0)
    assert (out / "bag.ballast").stat().st_size == 4 * 1024 * 1024  # the reserve's ballast, held
    fill_up(small_disk / "filler")
    output, _ = proc.communicate(timeout=120)
    assert proc.returncode == 6, output
    assert "FAILED (recording stopped at t = " in output and "a write failed: ENOSPC" in output, output
    assert "Traceback" not in output and "killed after the stop budget" not in output, output
    assert not (out / "bag.ballast").exists()
    bag = out / "bag"
    if "--reindex" in output:  # the console says when the bag needs recovering
        from marine_bringup.analysis.bag_recovery import reindex

        (small_disk / "filler").unlink()
        reindex(bag, tmp_path / "recovered")
        bag = tmp_path / "recovered"
    counts = mcap_summary(bag)  # mcap's indexed reader
    messages = read_with_rosbags(bag)
    assert counts["/odom"] == len(messages["/odom"]) > 10
    metrics = json.loads((out / "metrics.json").read_text())  # whole, not half written
    assert metrics["run"]["exit_code"] == 6
    log = (out / "logs" / ("recorder.log" if runtime == "processes" else "graph.log")).read_text()
    assert "a write failed: ENOSPC" in log and "Traceback" not in log
    assert not list(out.rglob("*.tmp"))
