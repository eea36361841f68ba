"""The graph across two hosts: the plant on one, controller, allocator and recorder on the other.

The two hosts are network namespaces that the test makes and removes, joined by
a veth pair whose addresses exist only inside them; each host has its own
/dev/shm, so Fast DDS cannot take its shared-memory path between them and
every message crosses the veth. Discovery is what a user sets on two machines:
localhost-only automatic discovery plus ROS_STATIC_PEERS naming the two
addresses (no multicast leaves a host). Needs root (namespaces, mounts);
skipped otherwise, with the reason.
"""

from __future__ import annotations

import json
import os
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from graph_helpers import ROOT, loop_messages, odom_poses, scenario, stamp_s
from marine_bringup.analysis.bag import LOOP_TOPICS
from marine_bringup.run.orchestrator import RunOptions, run_scenario

# One worker runs this file and the other one of this group in turn (scripts/run_tests.sh: --dist
# loadgroup): the kill -9 and stop-time bounds are wall-clock, and the two-host runs load both cores.
pytestmark = [pytest.mark.graph, pytest.mark.xdist_group("wall_clock_graphs")]

RUN_TIMEOUT_S = 120.0
DURATION_S = 5.0
REAL_TIME_FACTOR = 1.0
# Started on the ellipse at its speed: no transient, whose saturated, switching thrust makes
# real-time runs on one host differ from each other by centimetres.
ON_ELLIPSE = {"initial_pose": [0.0, 2.0, 0.0], "initial_velocity": [0.3, 0.0, 0.0]}


def _missing() -> str | None:
    if os.geteuid() != 0:
        return "network namespaces need root"
    for tool in ("ip", "unshare", "mount"):
        if shutil.which(tool) is None:
            return f"{tool} is not installed"
    return None


def _ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True, timeout=10)


@dataclass
class Hosts:
    plant: str  # namespace of the plant's host
    control: str  # namespace of the controller, allocator and recorder (and the orchestrator)
    plant_address: str
    control_address: str
    plant_link: str  # the plant host's end of the veth

    def on(self, namespace: str) -> list[str]:
        """argv prefix that runs a command on that host, with a /dev/shm of its own."""
        return [
            "ip",
            "netns",
            "exec",
            namespace,
            "unshare",
            "--mount",
            "--propagation",
            "private",
            "sh",
            "-c",
            'mount -t tmpfs tmpfs /dev/shm && exec "$@"',
            "sh",
        ]

    def link_bytes(self) -> tuple[int, int]:
        """(received, sent) bytes on the plant host's end of the veth."""
        out = subprocess.run(
            ["ip", "-n", self.plant, "-j", "-s", "link", "show", self.plant_link],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        stats = json.loads(out)[0]["stats64"]
        return stats["rx"]["bytes"], stats["tx"]["bytes"]


@pytest.fixture(scope="module")
def hosts():
    why = _missing()
    if why is not None:
        pytest.skip(f"two-host test: {why}")
    tag = f"{os.getpid() % 100000}"
    plant, control = f"marine-plant-{tag}", f"marine-ctrl-{tag}"
    subnet = f"10.231.{os.getpid() % 250}"
    made: list[str] = []
    try:
        for ns in (plant, control):
            _ip("netns", "add", ns)
            made.append(ns)
        _ip("link", "add", f"mp{tag}", "type", "veth", "peer", "name", f"mc{tag}")
        _ip("link", "set", f"mp{tag}", "netns", plant)
        _ip("link", "set", f"mc{tag}", "netns", control)
        for ns, link, host in ((plant, f"mp{tag}", 1), (control, f"mc{tag}", 2)):
            _ip("-n", ns, "addr", "add", f"{subnet}.{host}/24", "dev", link)
            _ip("-n", ns, "link", "set", link, "up")
            _ip("-n", ns, "link", "set", "lo", "up")
    except (subprocess.CalledProcessError, OSError) as exc:
        for ns in made:
            subprocess.run(["ip", "netns", "delete", ns], capture_output=True)
        detail = exc.stderr.strip() if isinstance(exc, subprocess.CalledProcessError) else str(exc)
        pytest.skip(f"two-host test: cannot make network namespaces here ({detail})")
    try:
        yield Hosts(plant, control, f"{subnet}.1", f"{subnet}.2", f"mp{tag}")
    finally:
        for ns in made:  # removing a namespace removes its end of the veth, and so the pair
            subprocess.run(["ip", "netns", "delete", ns], capture_output=True)
        listed = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
        assert plant not in listed and control not in listed


def run_across(hosts: Hosts, scenario_file: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    """The orchestrator on the control host, the plant started on the plant host (--prefix)."""
    env = dict(os.environ)
    env["ROS_STATIC_PEERS"] = f"{hosts.plant_address};{hosts.control_address}"
    argv = [
        *hosts.on(hosts.control),
        sys.executable,
        str(ROOT / "scripts" / "run_scenario.py"),
        str(scenario_file),
        "--runtime",
        "processes",
        "--no-plots",
        "--out",
        str(out),
        "--prefix",
        "marine_sim=" + shlex.join(hosts.on(hosts.plant)),
        *extra,
    ]
    return subprocess.run(argv, env=env, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)


@pytest.fixture(scope="module")
def one_host(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("one_host")
    result = run_scenario(
        RunOptions(
            scenario(tmp, duration=DURATION_S, **ON_ELLIPSE),
            out_dir=tmp / "run",
            runtime="processes",
            quiet=True,
            plots=False,
        )
    )
    assert result.exit_code == 0, result.reason
    return result.out_dir


def test_lockstep_across_two_hosts_is_bit_identical_to_one_host(hosts, one_host, tmp_path):
    rx0, tx0 = hosts.link_bytes()
    done = run_across(hosts, scenario(tmp_path, duration=DURATION_S, **ON_ELLIPSE), tmp_path / "run")
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    rx1, tx1 = hosts.link_bytes()
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    steps = round(DURATION_S / 0.01)
    assert metrics["messages_recorded"]["/odom"] == steps + 1
    assert all(metrics["messages_lost"][t] == 0 for t in LOOP_TOPICS)
    # Every step crossed the veth both ways: the plant's /clock, /odom and /applied_wrench out to
    # the controller and the recorder, the setpoints back (a few hundred bytes each).
    assert tx1 - tx0 > steps * 3 * 200 and rx1 - rx0 > steps * 200
    logs = tmp_path / "run" / "logs"
    assert "lockstep degraded" not in (logs / "marine_sim.log").read_text()
    first, second = loop_messages(one_host / "bag"), loop_messages(tmp_path / "run" / "bag")
    for topic in LOOP_TOPICS:
        assert first[topic] == second[topic], topic


def test_real_time_across_two_hosts_follows_the_same_trajectory(hosts, one_host, tmp_path):
    done = run_across(
        hosts,
        scenario(tmp_path, name="realtime", duration=DURATION_S, mode="realtime", **ON_ELLIPSE),
        tmp_path / "run",
        "--set",
        f"marine_sim.real_time_factor={REAL_TIME_FACTOR}",
    )
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["real_time_factor"] == pytest.approx(REAL_TIME_FACTOR, abs=0.1)
    assert all(metrics["messages_lost"][t] == 0 for t in LOOP_TOPICS)
    lockstep, paced = odom_poses(one_host / "bag"), odom_poses(tmp_path / "run" / "bag")
    n = min(len(lockstep), len(paced))
    assert n >= 0.95 * (DURATION_S / 0.01)
    np.testing.assert_array_equal(lockstep[:n, 0], paced[:n, 0])  # the same steps
    # In real time the plant steps on the latest command it has, so a late answer moves the path:
    # measured against the lockstep run, 1-2 mm over these 5 s on a quiet machine (one host or
    # two), 34 mm with the test suite's other worker loading both cores (at 2x real time; once
    # 0.41 m, so the run is paced at 1x). The ellipse's semi-axes are metres; 5 cm says "the same
    # trajectory", not "the same timing".
    apart = np.max(np.hypot(*(lockstep[:n, 1:3] - paced[:n, 1:3]).T))
    assert apart < 0.05, f"{apart:.3f} m apart; commands {command_lateness(tmp_path / 'run' / 'bag')}"


def command_lateness(bag: Path) -> str:
    """When the first thruster command reached the recorder and how late they came (sim s)."""
    from marine_bringup.analysis.bag import read_bag

    setpoints = read_bag(bag, ("/thruster_setpoints",)).get("/thruster_setpoints", [])
    if not setpoints:
        return "none recorded"
    late = [t_ns / 1e9 - stamp_s(m) for t_ns, m in setpoints]
    return f"first at {setpoints[0][0] / 1e9:.2f} s, up to {max(late):.3f} s late, {len(setpoints)} in all"
