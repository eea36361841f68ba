"""The three-node graph through the orchestrator's Python API: lockstep, real time, bags, metrics."""

from __future__ import annotations

import json

import numpy as np
import pytest

from graph_helpers import (
    ROOT,
    assert_counts_consistent,
    loop_messages,
    mcap_summary,
    odom_poses,
    read_with_rosbags,
    scenario,
    stamp_s,
)
from marine_bringup.analysis.bag import LOOP_TOPICS, TOPICS
from marine_bringup.run.orchestrator import RunOptions, run_scenario

pytestmark = pytest.mark.graph


@pytest.fixture(scope="module")
def lockstep_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("lockstep")
    result = run_scenario(RunOptions(scenario(tmp, duration=40.0), out_dir=tmp / "run", quiet=True))
    return result


def test_lockstep_run_completes_with_bag_metrics_and_figures(lockstep_run):
    result = lockstep_run
    assert result.exit_code == 0, result.reason
    out = result.out_dir
    metrics = json.loads((out / "metrics.json").read_text())
    for key in (
        "windows",
        "real_time_factor",
        "messages_recorded",
        "messages_published",
        "combination_usage",
        "thrusters",
        "max_slack",
        "allocation_solve_time_us",
        "rejected_inputs",
    ):
        assert key in metrics, key
    assert (out / "bag" / "metadata.yaml").is_file()
    assert {p.name for p in (out / "plots").glob("*.png")} >= {
        "fig04_trajectory.png",
        "fig05_function_approximation.png",
        "fig06_velocities.png",
        "fig07_control_forces.png",
        "fig10_combination.png",
        "fig11_thruster1_tunnel.png",
        "fig12_thruster2_main_port.png",
        "fig13_thruster3_main_starboard.png",
    }
    assert (out / "scenario.yaml").is_file() and (out / "params" / "marine_sim.run.yaml").is_file()
    assert metrics["run"]["runtime"] == "composed"  # the default
    log = (out / "logs" / "graph.log").read_text()  # one process: every node's log lines in one file
    for node in ("marine_sim", "ship_controller", "thrust_allocator", "recorder"):
        assert f"[{node}]" in log, node


def test_bag_is_read_back_by_rosbags_with_the_convergence_trend(lockstep_run):
    messages = read_with_rosbags(lockstep_run.out_dir / "bag")
    assert set(LOOP_TOPICS) <= set(messages)
    states = messages["/controller_state"]
    t = np.array([stamp_s(m) for _, m in states])
    err = np.array([np.hypot(m.eta_error[0], m.eta_error[1]) for _, m in states])
    assert err[0] == pytest.approx(2.0, abs=1e-6)  # eta0 = [0, 0, pi/3] against eta_d(0) = [0, 2, 0]
    late = err[t >= 30.0]
    assert np.sqrt(np.mean(late**2)) < 0.02  # converged to the ellipse within 30 s
    # One message per step on every loop topic; lockstep steps are 10 ms apart.
    steps = round(40.0 / 0.01)
    assert len(messages["/odom"]) == steps + 1
    assert len(messages["/tau"]) == len(messages["/thruster_setpoints"]) == len(messages["/controller_state"])
    assert np.all(np.diff(t) == pytest.approx(0.01))


def test_nothing_lost_and_an_independent_reader_agrees(lockstep_run):
    metrics = json.loads((lockstep_run.out_dir / "metrics.json").read_text())
    assert_counts_consistent(metrics)
    counts = mcap_summary(lockstep_run.out_dir / "bag")
    for topic in LOOP_TOPICS:
        assert counts[topic] == metrics["messages_recorded"][topic] == metrics["messages_published"][topic]
    assert metrics["setpoint_region_violation_max_n"] <= 1e-6
    assert metrics["rejected_inputs"] == {"marine_sim": 0, "ship_controller": 0, "thrust_allocator": 0, "guidance": 0}
    for conn_topic, msgtype in TOPICS.items():
        assert conn_topic in counts, (conn_topic, msgtype)


def test_composed_and_processes_runs_are_bit_identical(tmp_path, lockstep_run):
    # Lockstep is deterministic whatever the process layout: the same run in one process per node
    # gives the same figures, the same message counts and the same trajectory, bit for bit.
    again = run_scenario(
        RunOptions(
            scenario(tmp_path, duration=40.0), out_dir=tmp_path / "run", quiet=True, plots=False, runtime="processes"
        )
    )
    assert again.exit_code == 0, again.reason
    assert again.killed == []  # every process stopped on its own, within the stop budget
    first = json.loads((lockstep_run.out_dir / "metrics.json").read_text())
    second = json.loads((again.out_dir / "metrics.json").read_text())
    assert second["run"]["runtime"] == "processes"
    assert first["windows"] == second["windows"]
    loop = set(LOOP_TOPICS)  # /diagnostics comes once a wall second: its count is not the run's
    assert {t: n for t, n in first["messages_recorded"].items() if t in loop} == {
        t: n for t, n in second["messages_recorded"].items() if t in loop
    }
    assert first["messages_published"] == second["messages_published"]
    for log in ("marine_sim", "ship_controller", "thrust_allocator", "recorder"):
        assert (again.out_dir / "logs" / f"{log}.log").stat().st_size > 0

    np.testing.assert_array_equal(odom_poses(lockstep_run.out_dir / "bag"), odom_poses(again.out_dir / "bag"))

    first, second = (loop_messages(run.out_dir / "bag") for run in (lockstep_run, again))
    for topic in LOOP_TOPICS:
        assert first[topic] == second[topic], topic


def test_realtime_mode_keeps_pace_and_converges(tmp_path):
    # Paced at real time, 15 s (the cores alone are 0.076 m off at 15 s). At twice real time a slow
    # hour of this 2-core machine, with the suite's other worker busy, left the loop too little of
    # each 5 ms step: the pace held (RTF 2.0) but commands came late, 0.52 and 0.78 m off at 20 s.
    result = run_scenario(
        RunOptions(
            scenario(tmp_path, name="realtime", duration=15.0, mode="realtime"),
            out_dir=tmp_path / "run",
            overrides={"marine_sim": {"real_time_factor": 1.0}},
            quiet=True,
            plots=False,
        )
    )
    assert result.exit_code == 0, result.reason
    metrics = result.metrics
    assert metrics["real_time_factor"] == pytest.approx(1.0, abs=0.05)
    windows = metrics["windows"]
    assert windows[0]["t1"] == pytest.approx(15.0, abs=0.02)
    messages = read_with_rosbags(result.out_dir / "bag")
    states = messages["/controller_state"]
    err = np.array([np.hypot(m.eta_error[0], m.eta_error[1]) for _, m in states])
    # Converging: the cores alone are 0.076 m off at 15 s (2 m at the start). Under a loaded suite
    # late commands slow the approach (0.44 m on a clean clone); an uncontrolled ship stays ~2 m off.
    assert err[-1] < 0.5 * err[0] and err[-1] < err[len(err) // 2]


def test_anti_windup_state_stays_zero_while_no_limit_binds(tmp_path):
    # Started on the ellipse at its own speed, the ship never needs more than its thrust limits:
    # the allocator reports a slack (the finite weight Q) but no limit-caused shortfall, so the
    # anti-windup state is never driven and stays exactly zero through the graph.
    path = scenario(tmp_path, duration=10.0, initial_pose=[0.0, 2.0, 0.0], initial_velocity=[0.3, 0.0, 0.0])
    result = run_scenario(RunOptions(path, out_dir=tmp_path / "run", quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    messages = read_with_rosbags(result.out_dir / "bag")
    status = messages["/allocation_status"]
    assert max(abs(m.slack.force.x) + abs(m.slack.force.y) for _, m in status) > 1e-4
    assert all(
        (m.limit_shortfall.force.x, m.limit_shortfall.force.y, m.limit_shortfall.torque.z) == (0, 0, 0)
        for _, m in status
    )
    states = messages["/controller_state"]
    assert sum(m.limit_shortfall_known for _, m in states) >= len(states) - 1  # every step but the first
    assert max(float(np.abs(m.anti_windup_state).max()) for _, m in states) == 0.0
    metrics = json.loads((result.out_dir / "metrics.json").read_text())
    assert metrics["limit_binding_fraction"] == 0.0 and metrics["limit_binding_last_s"] is None
    assert metrics["windows"][0]["max_position_error_m"] < 0.01


def test_the_six_thruster_vessel_runs_through_the_graph_with_the_controller_unchanged(tmp_path):
    six = ROOT / "config" / "scenarios" / "six_thrusters_ellipse.yaml"
    result = run_scenario(RunOptions(six, out_dir=tmp_path / "run", duration=5.0, quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    metrics = result.metrics
    assert len(metrics["thrusters"]) == 6
    assert metrics["setpoint_region_violation_max_n"] <= 1e-6
    assert_counts_consistent(metrics)
    assert set(metrics["combination_usage"]) <= {str(n) for n in range(1, 17)}


def test_visualization_markers_decode_from_the_bag_and_sit_on_the_vessel(lockstep_run):
    # Decoded with the mcap library's own ROS 2 decoder (not rosbags): the hull every 0.5 s of sim
    # time with its bow half a hull length ahead of the /odom position, one thrust arrow per thruster,
    # and the controller's reference path once a second.
    import math

    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    from marine_common.drawing import HULL_LENGTH_M

    (mcap_file,) = sorted((lockstep_run.out_dir / "bag").glob("*.mcap"))
    hulls, arrows, paths, odom = {}, {}, [], {}
    with open(mcap_file, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _, channel, _, msg in reader.iter_decoded_messages(topics=["/visualization", "/odom"]):
            if channel.topic == "/odom":
                p, q = msg.pose.pose.position, msg.pose.pose.orientation
                odom[(msg.header.stamp.sec, msg.header.stamp.nanosec)] = (p.x, p.y, 2.0 * math.atan2(q.z, q.w))
                continue
            for m in msg.markers:
                key = (m.header.stamp.sec, m.header.stamp.nanosec)
                assert m.header.frame_id == "world_ned"
                if m.ns == "hull":
                    hulls[key] = m
                elif m.ns == "thrust":
                    arrows.setdefault(key, []).append(m)
                elif m.ns == "reference":
                    paths.append(m)
    assert 79 <= len(hulls) <= 81  # 40 s at 2 Hz (and t = 0)
    assert 39 <= len(paths) <= 41 and all(len(p.points) == 120 for p in paths)
    assert all(len(a) == 3 for a in arrows.values())
    for key, hull in list(hulls.items())[::10]:
        x, y, psi = odom[key]
        bow = hull.points[0]
        assert bow.x == pytest.approx(x + 0.5 * HULL_LENGTH_M * math.cos(psi), abs=1e-9)
        assert bow.y == pytest.approx(y + 0.5 * HULL_LENGTH_M * math.sin(psi), abs=1e-9)


def test_with_thruster_dynamics_the_plant_applies_what_the_allocator_planned(tmp_path):
    # paper_ellipse_actuators.yaml for 5 s: the plant's /applied_wrench of each step, read back with
    # rosbags, equals the tau_achieved the allocator's status planned for that step.
    actuators = ROOT / "config" / "scenarios" / "paper_ellipse_actuators.yaml"
    result = run_scenario(RunOptions(actuators, out_dir=tmp_path / "run", duration=5.0, quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    messages = read_with_rosbags(result.out_dir / "bag")
    planned = {stamp_s(m): m.tau_achieved for _, m in messages["/allocation_status"]}
    gaps = []
    for _, m in messages["/applied_wrench"]:
        p = planned.get(stamp_s(m))
        if p is not None:
            gaps.append(
                max(
                    abs(m.wrench.force.x - p.force.x),
                    abs(m.wrench.force.y - p.force.y),
                    abs(m.wrench.torque.z - p.torque.z),
                )
            )
    assert len(gaps) > 450 and max(gaps[1:]) <= 1e-6
    # The thrusters lag: the first step's force is at most the force rate's 0.067 N per thruster.
    first = messages["/applied_wrench"][0][1].wrench
    assert abs(first.force.x) <= 2 * 6.67 * 0.01 + 1e-9
    assert result.metrics["applied_minus_planned"]["max"] <= 1e-6
    assert result.metrics["allocation_statuses"] == {"optimal": len(messages["/allocation_status"])}
