"""The consequence analysis beside the graph (docs/consequence.md): snapshots, /consequence,
/diagnostics, and scripts/consequence.py redoing the node's every verdict from the bag."""

import subprocess
import sys

import numpy as np
import pytest

from graph_helpers import ROOT, read_with_rosbags, stamp_s, variant
from marine_bringup.consequence.config import ConsequenceConfig
from marine_bringup.run.orchestrator import RunOptions, run_scenario
from marine_common.ros.conversions import status_values

DURATION_S = 40.0


@pytest.fixture(scope="module")
def consequence_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("consequence")
    path = variant(tmp, "station_keeping_current.yaml", DURATION_S, {"mode": "realtime"}, name="consequence")
    result = run_scenario(
        RunOptions(
            path,
            out_dir=tmp / "run",
            quiet=True,
            plots=False,
            consequence=True,
            overrides={"marine_sim": {"real_time_factor": 2.0}, "consequence_analysis": {"horizon_s": 30.0}},
        )
    )
    assert result.exit_code == 0, result.reason
    return result, read_with_rosbags(result.out_dir / "bag")


def test_every_loop_node_snapshots_each_cut_of_the_grid(consequence_run):
    _, messages = consequence_run
    plant = [stamp_s(m) for _, m in messages["/snapshot/marine_sim"]]
    assert plant == pytest.approx([0.0, 10.0, 20.0, 30.0])  # the plant's last step is 39.99 s
    for node in ("ship_controller", "thrust_allocator"):
        stamps = [stamp_s(m) for _, m in messages[f"/snapshot/{node}"]]
        assert len(set(stamps)) == len(stamps) and set(plant) <= set(stamps), (node, stamps)


def test_the_analysis_says_each_cases_margin_and_a_verdict_from_the_fast_time_runs(consequence_run):
    result, messages = consequence_run
    analyses = [m for _, m in messages["/consequence"]]
    # one a second, from two load windows on (the load estimate's two filters)
    assert len(analyses) >= DURATION_S - 2 * ConsequenceConfig.load_window_s - 2
    last = analyses[-1]
    assert [c.name for c in last.cases] == ["tunnel", "main_port", "main_starboard"]
    assert last.load_has_direction and np.all(np.isfinite(last.load))
    verdicts = [m for m in analyses if m.dynamic_state == "verdict"]
    assert verdicts, [m.dynamic_state for m in analyses]
    assert all(c.dynamic_known and c.verdict in ("ok", "warning", "alarm") for c in verdicts[-1].cases)
    # each run had its own failure: a main propeller out moves the ship more than the tunnel out
    peaks = {c.name: c.peak_position_m for c in verdicts[-1].cases}
    assert peaks["main_port"] > peaks["tunnel"] and peaks["main_starboard"] > peaks["tunnel"], peaks
    # Cybership II cannot make an astern load's sway and moment exactly with a main propeller out:
    # a static failure (/diagnostics ERROR, the run's alarm) while the fast-time runs hold the ship.
    assert last.static_alarm and last.static_worst in ("main_port", "main_starboard")
    statuses = [s for _, d in messages["/diagnostics"] for s in d.status if s.hardware_id == "consequence_analysis"]
    assert any(s.level == 2 and "alarm.consequence_static" in status_values(s)[1] for s in statuses)
    # its /diagnostics say its workers are ready (the key the orchestrator waits for before time starts)
    running = [
        status_values(s)[1]
        for _, d in messages["/diagnostics"]
        if stamp_s(d) > 0.0
        for s in d.status
        if s.hardware_id == "consequence_analysis"
    ]
    assert running and all(v["workers_ready"] == "true" for v in running)


def test_scripts_consequence_redoes_the_nodes_verdicts_to_the_digit(consequence_run):
    result, _ = consequence_run
    done = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "consequence.py"), str(result.out_dir)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert " =" in done.stdout and "analysed by the node" in done.stdout
