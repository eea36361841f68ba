"""A bag cut short (recorder killed by -9, full disk) is read as far as it goes, reported and rewritten."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from graph_helpers import ROOT, kill_at, mcap_summary, read_with_rosbags, scenario, stamp_s
from marine_bringup.analysis.bag_recovery import recover
from marine_bringup.run.orchestrator import EXIT_NODE_FAILED, RunOptions, run_scenario

pytestmark = pytest.mark.graph


@pytest.fixture(scope="module")
def cut_run(tmp_path_factory):
    """A 20 s run whose MCAP file is cut to half its size and whose metadata.yaml is gone."""
    tmp = tmp_path_factory.mktemp("cut")
    result = run_scenario(RunOptions(scenario(tmp, duration=20.0), out_dir=tmp / "run", quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    bag = result.out_dir / "bag"
    states = read_with_rosbags(bag)["/controller_state"]
    errors = np.array([(stamp_s(m), math.hypot(m.eta_error[0], m.eta_error[1])) for _, m in states])
    (mcap,) = bag.glob("*.mcap")
    whole = mcap.read_bytes()
    mcap.write_bytes(whole[: len(whole) // 2])
    (bag / "metadata.yaml").unlink()
    (result.out_dir / "metrics.json").unlink()
    return result.out_dir, json.loads(json.dumps(result.metrics)), errors


def test_plot_run_on_a_cut_bag_reports_the_part_recovered(cut_run):
    run_dir, before, errors = cut_run
    done = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "plot_run.py"), str(run_dir / "bag")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "was not closed" in done.stdout and "recovered" in done.stdout
    metrics = json.loads((run_dir / "metrics.json").read_text())
    bag = metrics["bag"]
    assert bag["closed"] is False and bag["bytes_read"] <= bag["size"]
    whole = sum(before["messages_recorded"].values())
    assert 0.3 * whole < bag["recovered_messages"] < 0.6 * whole  # about half, up to the last whole chunk
    assert metrics["messages_lost"] is None  # the nodes' last counts were cut off too
    first = metrics["windows"][0]
    assert first["t0"] == 0.0 and 5.0 < first["t1"] < 15.0  # tracking up to where the bag ends
    # the same as the whole run's over the span recovered (read from the whole bag before the cut)
    span = errors[errors[:, 0] <= first["t1"] + 1e-9, 1]
    assert first["rms_position_error_m"] == pytest.approx(math.sqrt(np.mean(span**2)), rel=0.02)
    assert len(list((run_dir / "plots").glob("fig*.png"))) >= 8


def test_reindex_writes_a_closed_bag_of_what_was_recovered(cut_run, tmp_path):
    run_dir, _, _ = cut_run
    fixed = tmp_path / "fixed"
    done = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "plot_run.py"), str(run_dir / "bag"), "--reindex", str(fixed)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    recovery = recover(run_dir / "bag")
    counts = mcap_summary(fixed)  # closed: the mcap library's indexed reader takes it
    assert sum(counts.values()) == len(recovery.messages)
    messages = read_with_rosbags(fixed)  # and rosbags reads it through metadata.yaml
    assert len(messages["/odom"]) == counts["/odom"] > 100
    assert recover(fixed).closed


def test_recorder_killed_mid_run_leaves_metrics_of_what_it_wrote(tmp_path):
    kill_recorder, killed = kill_at("recorder", 5.0, written=tmp_path / "run" / "bag")
    result = run_scenario(
        RunOptions(
            scenario(tmp_path, duration=30.0),
            out_dir=tmp_path / "run",
            quiet=True,
            plots=False,
            on_progress=kill_recorder,
            runtime="processes",
        )
    )
    assert killed and result.exit_code == EXIT_NODE_FAILED and result.failed_node == "recorder"
    metrics = json.loads((result.out_dir / "metrics.json").read_text())
    assert metrics["bag"]["closed"] is False and metrics["bag"]["recovered_messages"] > 0
    assert metrics["windows"] and metrics["run"]["exit_code"] == EXIT_NODE_FAILED
