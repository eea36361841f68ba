"""Strangers on the loop: a publisher the topic registry does not know, on a topic a loop node takes."""

from __future__ import annotations

import json

import pytest

from graph_helpers import scenario
from marine_bringup.harness.stranger import Stranger
from marine_bringup.run.orchestrator import EXIT_FOREIGN, RunOptions, run_scenario

# Real-time runs: beside the other such tests. How fast a stranger is found (the 1 s goal) is
# measured by scripts/bench_detection.py; these tests assert that it is found, and what follows.
pytestmark = [pytest.mark.graph, pytest.mark.xdist_group("wall_clock_graphs")]
JOIN_AT_S = 1.0  # sim s at which the stranger joins


def run_with_stranger(tmp_path, name: str, topic: str, runtime: str = "composed", **changes):
    """A run the stranger joins at ``JOIN_AT_S``; a run that is not stopped by it should last
    long enough in wall time for it to be found: real time, a few seconds."""
    state: dict = {}

    def join(orch, progress):
        if "stranger" not in state and (progress.get("t") or 0.0) >= JOIN_AT_S:
            state["stranger"] = Stranger(orch.domain_id, name, topic)

    try:
        result = run_scenario(
            RunOptions(
                scenario(tmp_path, duration=changes.pop("duration", 60.0), **changes),
                out_dir=tmp_path / "run",
                quiet=True,
                plots=False,
                on_progress=join,
                runtime=runtime,
            )
        )
    finally:
        if "stranger" in state:
            state["stranger"].close()
    return result, state["stranger"]


@pytest.mark.parametrize(
    ("name", "topic", "seen_by", "runtime"),
    [
        ("intruder", "/tau", "thrust_allocator", "composed"),
        # ROS allows duplicate node names: the stranger takes the controller's.
        ("ship_controller", "/tau", "thrust_allocator", "processes"),
        ("thrust_allocator", "/thruster_setpoints", "marine_sim", "composed"),
    ],
)
def test_a_stranger_on_a_command_topic_stops_the_run(tmp_path, name, topic, seen_by, runtime):
    result, stranger = run_with_stranger(tmp_path, name, topic, runtime)
    assert result.exit_code == EXIT_FOREIGN, result.reason
    assert f"/{name} on {topic}" in result.reason and seen_by in result.reason
    metrics = json.loads((result.out_dir / "metrics.json").read_text())
    report = metrics["foreign_publishers"][seen_by]
    assert f"/{name} on {topic}" in report["publishers"] and report["policy"] == "stop"
    assert report["topics"] == [topic]
    assert ("graph node's name" in report["publishers"]) == (name != "intruder")
    assert report["detected_wall"] > stranger.created_wall  # found after it came, before the run's end
    assert metrics["contaminated_from_s"] >= JOIN_AT_S
    assert metrics["messages_lost"][topic] is None  # the bag's count holds the stranger's messages
    log = (result.out_dir / "logs" / "run_scenario.log").read_text()
    assert f"FAILED (foreign publisher on the loop: /{name} on {topic}" in log


def test_with_warn_the_run_goes_on_and_says_its_results_are_contaminated(tmp_path):
    warn = {"policy": "warn"}
    result, _ = run_with_stranger(tmp_path, "intruder", "/tau", duration=4.0, mode="realtime", foreign_publishers=warn)
    assert result.exit_code == 0, result.reason
    report = result.metrics["foreign_publishers"]["thrust_allocator"]
    assert report["policy"] == "warn" and "/intruder on /tau" in report["publishers"]
    assert JOIN_AT_S <= result.metrics["contaminated_from_s"] < 4.0  # from when it was found, inside the run
    log = (result.out_dir / "logs" / "run_scenario.log").read_text()
    assert "WARNING: foreign publisher on the loop: /intruder on /tau" in log
    assert "completed (contaminated: foreign publishers on the loop)" in log


def test_an_allowed_second_source_is_no_stranger(tmp_path):
    allow = {"allow": ["joystick"]}
    result, _ = run_with_stranger(tmp_path, "joystick", "/tau", duration=4.0, mode="realtime", foreign_publishers=allow)
    assert result.exit_code == 0, result.reason
    metrics = result.metrics
    assert metrics["foreign_publishers"] == {} and metrics["contaminated_from_s"] is None
    # It was on the graph, seen and matched: its wrenches are in the bag, so /tau's loss is not known.
    assert metrics["messages_recorded"]["/tau"] > metrics["messages_published"]["/tau"]
    assert metrics["messages_lost"]["/tau"] is None


def test_a_stranger_already_there_before_the_start_stops_the_run(tmp_path):
    from marine_bringup.run.domain import DomainLock

    with DomainLock(None) as lock:  # a free domain: the stranger joins it before the run takes it
        domain = lock.domain_id
        stranger = Stranger(domain, "intruder", "/tau")
    try:
        options = RunOptions(
            scenario(tmp_path, duration=60.0), out_dir=tmp_path / "run", quiet=True, plots=False, domain_id=domain
        )
        result = run_scenario(options)
    finally:
        stranger.close()
    assert result.exit_code == EXIT_FOREIGN, result.reason
    assert "/intruder on /tau" in result.reason
