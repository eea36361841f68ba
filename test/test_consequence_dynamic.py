"""The dynamic consequence check's runs are the graph's future (docs/consequence.md).

A snapshot of the fast-time loop at a cut (the loop being the lockstep graph
to the bit, ``test_closed_loop_graph.py``) is restored into loops built anew
from the snapshot's parameters and run on:
- with no failure and the plant's own environment, it gives the graph's next
  30 s (the bag's /odom) to 1e-6 m and 1e-6 rad, with DAQP and with OSQP;
- with a failure injected at the cut, it gives the graph run whose scenario
  injects that failure at that time, announced and detected alike.
No lockstep wait of these graph runs ran out (the graph was the lockstep graph).
"""

import numpy as np
import pytest

from graph_helpers import graph_poses, variant
from marine_bringup.consequence.dynamic_check import trajectory
from marine_bringup.consequence.failure_cases import FailureCase
from marine_bringup.run.closed_loop import ClosedLoop
from marine_bringup.run.orchestrator import RunOptions, run_scenario
from marine_bringup.run.preflight import build_loops
from marine_bringup.scenarios.scenario import load_scenario

CUT_S = 20.0
AHEAD_S = 30.0
DT = 0.01
TOL = 1e-6  # m and rad


def graph_run(tmp_path, base: str, name: str, solver=None, events=(), nodes=None) -> tuple[np.ndarray, object]:
    changes = {"events": list(events), "nodes": nodes or {}}
    path = variant(tmp_path, base, CUT_S + AHEAD_S, changes, solver, name)
    result = run_scenario(RunOptions(path, out_dir=tmp_path / name, quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    assert "lockstep_timeouts" not in result.metrics["node_events"].get("marine_sim", {})
    return graph_poses(result.out_dir / "bag"), path


def cut_of(path, solver=None) -> dict:
    loop = ClosedLoop(build_loops(load_scenario(path), solver=solver))
    for _ in range(round(CUT_S / DT)):
        loop.step()
    return loop.snapshots()


def assert_same_future(graph: np.ndarray, future) -> None:
    k = round(CUT_S / DT)
    ahead = graph[k : k + len(future.eta)]
    assert np.allclose(ahead[:, 0], CUT_S + np.arange(len(future.eta)) * DT, rtol=0.0, atol=1e-9)
    position = np.abs(ahead[:, 1:3] - future.eta[:, :2]).max()
    heading = np.abs(np.angle(np.exp(1j * (ahead[:, 3] - future.eta[:, 2])))).max()
    assert position <= TOL and heading <= TOL, (position, heading)


@pytest.mark.parametrize(
    ("base", "solver"),
    [
        ("paper_ellipse.yaml", "daqp"),
        ("paper_ellipse.yaml", "osqp"),
        ("station_keeping_current.yaml", "daqp"),
        ("station_keeping_current.yaml", "osqp"),
    ],
)
def test_a_run_from_a_snapshot_is_the_graphs_next_30_s(tmp_path, base, solver):
    graph, path = graph_run(tmp_path, base, "plain", solver)
    future = trajectory(cut_of(path, solver), None, "announced", round(AHEAD_S / DT))
    assert_same_future(graph, future)
    assert np.ptp(future.eta[:, :2], axis=0).max() > 1e-5  # the ship moved: a comparison of something


@pytest.mark.parametrize("detection", ["announced", "detected"])
def test_a_failure_at_the_snapshot_is_the_graph_run_that_injects_it_then(tmp_path, detection):
    base = "station_keeping_current.yaml"
    event = {"t": CUT_S, "thruster": "main_port", "fault": "stuck_zero", "announce": detection == "announced"}
    nodes = {} if detection == "announced" else {"thrust_allocator": {"fault_detection": True}}
    graph, _ = graph_run(tmp_path, base, "failure", events=[event], nodes=nodes)
    unfailed, plain = graph_run(tmp_path, base, "plain", nodes=nodes)
    future = trajectory(cut_of(plain), FailureCase("main_port", ("main_port",)), detection, round(AHEAD_S / DT))
    assert_same_future(graph, future)
    k = round(CUT_S / DT)
    assert np.abs(future.eta[:, :2] - unfailed[k : k + len(future.eta), 1:3]).max() > 1e-4  # the failure mattered
