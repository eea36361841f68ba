"""A thruster failure through the graph: announced, the allocator stops using it at once."""

import numpy as np
import pytest

from graph_helpers import assert_counts_consistent, read_with_rosbags, scenario, stamp_s
from marine_bringup.run.orchestrator import RunOptions, run_scenario

FAULT_T = 3.0


def test_tunnel_failure_is_taken_within_one_step_and_nothing_is_lost(tmp_path):
    path = scenario(
        tmp_path,
        name="tunnel_failure",
        duration=6.0,
        events=[{"t": FAULT_T, "thruster": "tunnel", "fault": "stuck_zero"}],
    )
    result = run_scenario(RunOptions(path, out_dir=tmp_path / "run", quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    messages = read_with_rosbags(result.out_dir / "bag")
    statuses = [(stamp_s(m), m) for _, m in messages["/allocation_status"]]
    setpoints = [(stamp_s(m), m) for _, m in messages["/thruster_setpoints"]]
    # The capacity: whole from the start (announced before the recorder joined: latched), degraded
    # without the tunnel from the step at the event on; the tunnel never used from then.
    capacities = [(stamp_s(m), m) for _, m in messages["/allocation_capacity"]]
    assert [t for t, _ in capacities] == pytest.approx([0.0, FAULT_T])
    (_, whole), (_, out) = capacities
    assert not whole.degraded and "tunnel" in whole.thrusters_in_use
    assert out.degraded and list(out.thrusters_in_use) == ["main_port", "main_starboard"]
    assert out.attainable_max.force.y < whole.attainable_max.force.y
    assert result.metrics["fault_windows"][0]["taken_out_after_s"] == 0.0
    tunnel = [(t, next(th for th in m.thrusters if th.name == "tunnel").force_n) for t, m in setpoints]
    assert max(abs(f) for t, f in tunnel if t < FAULT_T - 1e-6) > 1e-3
    assert all(f == 0.0 for t, f in tunnel if t >= FAULT_T - 1e-6)
    # What the plant applied over each step is what the setpoints give (B U of the status).
    achieved = {round(t, 6): m.tau_achieved for t, m in statuses}
    applied = [(round(stamp_s(m), 6), m.wrench) for _, m in messages["/applied_wrench"]]
    for t, w in applied:
        if t >= FAULT_T and t in achieved:
            a = achieved[t]
            np.testing.assert_allclose(
                [w.force.x, w.force.y, w.torque.z], [a.force.x, a.force.y, a.torque.z], atol=1e-9
            )
    # The run completes with every message in the bag.
    metrics = result.metrics
    assert metrics["messages_lost"] is not None and all(n == 0 for n in metrics["messages_lost"].values())
    assert_counts_consistent(metrics)
    assert metrics["node_events"]["marine_sim"].get("thruster_faults") == 1
    assert metrics["node_events"]["thrust_allocator"].get("thruster_reconfigurations") == 1
    assert metrics["fault_windows"][0]["t_fault_s"] == FAULT_T


def test_an_unannounced_failure_is_detected_from_the_applied_wrench(tmp_path):
    # Not told: the allocator sees the tunnel deliver nothing of what it asks (10 steps in a row).
    steps = 10
    path = scenario(
        tmp_path,
        name="tunnel_failure_detected",
        duration=4.0,
        events=[{"t": FAULT_T, "thruster": "tunnel", "fault": "stuck_zero", "announce": False}],
        nodes={"thrust_allocator": {"fault_detection": True, "fault_detection_steps": steps}},
    )
    result = run_scenario(RunOptions(path, out_dir=tmp_path / "run", quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    window = result.metrics["fault_windows"][0]
    # The tunnel is asked for force at t = 3 s of the paper run, so the earliest possible: the
    # status of the step after the 10th faulty one.
    assert window["taken_out_after_s"] is not None and 0.0 < window["taken_out_after_s"] <= (steps + 1) * 0.01 + 1e-9
    assert result.metrics["node_events"]["thrust_allocator"].get("detected_faults") == 1
    assert all(n == 0 for n in result.metrics["messages_lost"].values())


def test_an_undetected_failure_is_a_plan_not_delivered_and_the_run_says_so(tmp_path):
    # Neither told nor detected: the tunnel gives nothing of its plan. The allocator's delivery check
    # raises an alarm on /diagnostics once the gap has lasted 10 steps; the metrics count it, the
    # summary and the final line name it. The run still completes (exit 0).
    path = scenario(
        tmp_path,
        name="tunnel_failure_undetected",
        duration=4.0,
        events=[{"t": FAULT_T, "thruster": "tunnel", "fault": "stuck_zero", "announce": False}],
    )
    result = run_scenario(RunOptions(path, out_dir=tmp_path / "run", quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    undelivered = result.metrics["plan_not_delivered"]
    assert undelivered["stretches"] == 1 and undelivered["steps"] > 0
    assert undelivered["at_end"].startswith(f"plan not delivered since t = {FAULT_T:.3f} s")
    messages = read_with_rosbags(result.out_dir / "bag")
    errors = [
        s
        for _, m in messages["/diagnostics"]
        for s in m.status
        if s.hardware_id == "thrust_allocator" and s.level == 2  # DiagnosticStatus.ERROR
    ]
    assert errors and "plan not delivered since" in errors[0].message
    assert stamp_s(next(m for _, m in messages["/diagnostics"] if m.status[0].level == 2)) >= FAULT_T + 0.1 - 1e-9
    said = (result.out_dir / "logs" / "run_scenario.log").read_text()
    assert "completed, WITH ALARMS: plan not delivered (thrust_allocator, from t = 3." in said, said
    assert "ALARM at t = 3." in said
    from marine_bringup.analysis.report import summary_table

    assert "PLAN NOT DELIVERED: 1 stretch(es)" in summary_table(result.metrics)
