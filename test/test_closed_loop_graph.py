"""The fast-time closed loop (``run/closed_loop.py``) is the lockstep graph: the same poses, to the bit.

Each case runs the scenario through the graph (three nodes, real DDS, a bag)
and through the loop from t = 0, and compares every /odom of the bag with
the pose the loop's controller saw at that step: x and y to the bit, the
heading through the same quaternion. The cases cover what the loop carries
beyond the cores: thruster dynamics and their feedback, a failure detected
by the allocator, an announced failure, the scripted pilot and both solvers.
"""

import numpy as np
import pytest

from graph_helpers import graph_poses, variant
from marine_bringup.run.closed_loop import run_closed_loop
from marine_bringup.run.orchestrator import RunOptions, run_scenario
from marine_bringup.scenarios.scenario import load_scenario

CASES = {
    "paper_daqp": ("paper_ellipse.yaml", 12.0, {}, "daqp"),
    "paper_osqp": ("paper_ellipse.yaml", 8.0, {}, "osqp"),
    "current_actuators_detected_failure": (
        "station_keeping_current.yaml",
        12.0,
        {
            "actuators": "vessel",
            "events": [{"t": 4.0, "thruster": "tunnel", "fault": "stuck_zero", "announce": False}],
            "nodes": {"thrust_allocator": {"fault_detection": True}},
        },
        None,
    ),
    "pilot_announced_failure": (
        "pilot_station_keeping_failure.yaml",
        12.0,
        {
            "pilot": [{"t": 2.0, "mode": "auto_position"}],
            "events": [{"t": 6.0, "thruster": "main_port", "fault": "stuck_zero", "announce": True}],
        },
        None,
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_loop_from_zero_equals_the_lockstep_graph_to_the_bit(tmp_path, case):
    base, duration, changes, solver = CASES[case]
    path = variant(tmp_path, base, duration, changes, solver)
    result = run_scenario(RunOptions(path, out_dir=tmp_path / "run", quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    graph = graph_poses(result.out_dir / "bag")
    loop = run_closed_loop(load_scenario(path), duration)
    # The bag has the states of steps 0..n (the last one after the last step); the loop the n it answered.
    assert len(graph) == loop.steps + 1
    assert np.allclose(graph[:-1, 0], np.arange(loop.steps) * 0.01, rtol=0.0, atol=1e-12)
    assert np.array_equal(graph[:-1, 1:], loop.eta), np.abs(graph[:-1, 1:] - loop.eta).max()
    assert np.ptp(loop.eta[:, :2], axis=0).max() > 1e-5  # the ship moved: a comparison of something
