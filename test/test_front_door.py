"""The command line refuses bad input before anything starts: a clear message, an exit code, nothing on disk."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest
import yaml

from graph_helpers import ROOT, scenario
from marine_bringup.run.domain import DomainLock

RUN = [sys.executable, str(ROOT / "scripts" / "run_scenario.py")]


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*RUN, *args], capture_output=True, text=True, timeout=120, cwd=ROOT)


def bad_vessel(tmp_path):
    text = (ROOT / "src" / "marine_common" / "config" / "vessels" / "cybership2.yaml").read_text()
    assert "radius: 8.0" in text
    path = tmp_path / "vessel.yaml"
    path.write_text(text.replace("radius: 8.0", "radius: -8.0"))
    return path


def bad_params(tmp_path):
    text = (ROOT / "src" / "ship_controller" / "config" / "ship_controller.yaml").read_text()
    path = tmp_path / "ship_controller.yaml"
    path.write_text(text.replace("    k_c: ", "    k_cc: "))
    return path


CASES = {
    # case: (scenario changes, extra arguments, exit code, words of the message)
    "misspelt scenario key": ({"disturbence": "none"}, [], 2, ["unknown scenario key 'disturbence'", "'disturbance'"]),
    "misspelt reference key": ({"reference": {"type": "ellipse", "ellipse_rat": 0.2}}, [], 2, ["'ellipse_rate'"]),
    "misspelt parameter in a params file": ("params", [], 2, ["unknown ship_controller parameter 'k_cc'", "'k_c'"]),
    "misspelt parameter in --set": ({}, ["--set", "thrust_allocator.solvr=daqp"], 2, ["'solvr'", "'solver'"]),
    "domain id out of range": ({}, ["--domain-id", "300"], 2, ["ROS_DOMAIN_ID 300 is out of range: use 0-232"]),
    "negative sector radius": ("vessel", [], 5, ["start-up refused", "marine_sim", "radius"]),
    "time step out of range": ({"dt": 2.0}, [], 5, ["start-up refused", "marine_sim", "dt: must be <= 1.0"]),
    "box without anti-windup": (
        {},
        ["--set", "ship_controller.anti_windup=false"],
        5,
        ["ship_controller", "force_limits_enabled true needs anti_windup true"],
    ),
}


def make_scenario(tmp_path, changes):
    if changes == "vessel":
        return scenario(tmp_path, duration=1.0, vessel_file=str(bad_vessel(tmp_path)))
    path = scenario(tmp_path, duration=1.0, **({} if changes == "params" else changes))
    if changes == "params":
        data = yaml.safe_load(path.read_text())
        data["nodes"]["ship_controller"]["params_file"] = str(bad_params(tmp_path))
        path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("case", CASES)
def test_bad_input_is_refused_before_anything_starts(tmp_path, case):
    changes, extra, code, words = CASES[case]
    path = make_scenario(tmp_path, changes)
    out = tmp_path / "run"
    done = run_cli(str(path), "--out", str(out), *extra)
    text = done.stdout + done.stderr
    assert done.returncode == code, text
    for word in words:
        assert word in text, (word, text)
    assert not out.exists()  # no run folder, nothing half-written
    assert "Traceback" not in text


def test_a_domain_in_use_is_refused_before_the_run_folder_exists(tmp_path):
    with DomainLock(None) as lock:
        out = tmp_path / "run"
        done = run_cli(str(scenario(tmp_path, duration=1.0)), "--out", str(out), "--domain-id", str(lock.domain_id))
        assert done.returncode == 2, done.stdout + done.stderr
        assert "in use" in done.stderr
        assert not out.exists()
    # The same command once the domain is free again runs (a refused start left nothing in the way).
    done = run_cli(
        str(scenario(tmp_path, duration=1.0)), "--out", str(out), "--domain-id", str(lock.domain_id), "--no-plots"
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert (out / "metrics.json").is_file()


@pytest.mark.skipif(shutil.which("unshare") is None, reason="needs unshare (a private mount namespace)")
def test_a_run_that_cannot_fit_on_its_disk_is_refused_before_anything_starts(tmp_path):
    # A 2 MiB tmpfs in a mount namespace of its own holds the run folder; 100 s need about 38 MB.
    small = tmp_path / "small"
    small.mkdir()
    path = scenario(tmp_path, duration=100.0)
    shell = f'mount -t tmpfs -o size=2m tmpfs "{small}" && "$0" "$1" "$2" --out "$3"'
    command = [sys.executable, str(ROOT / "scripts" / "run_scenario.py"), str(path), str(small / "run")]
    done = subprocess.run(
        ["unshare", "-m", "sh", "-c", shell, *command],
        capture_output=True,
        text=True,
        timeout=120,
    )
    if done.returncode != 5 and "mount" in done.stderr:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip()}")
    text = done.stdout + done.stderr
    assert done.returncode == 5, text
    assert "start-up refused: the run needs about 41.8 MB (25.0 MB of bag for 100 s" in text, text
    assert "MB free" in text and "Traceback" not in text
