import math

import numpy as np
import pytest
import yaml

from marine_bringup.analysis.metrics import approximation_error, tracking_errors, window_metrics
from marine_bringup.scenarios.scenario import ScenarioError, load_scenario, params_yaml, parse_scenario
from marine_common.frames import wrap_angle

PAPER = "config/scenarios/paper_ellipse.yaml"


def test_paper_scenario_maps_onto_the_nodes():
    s = load_scenario(PAPER)
    assert (s.name, s.duration, s.dt, s.mode) == ("paper_ellipse", 200.0, 0.01, "lockstep")
    sim = s.node_overrides("marine_sim")
    assert sim["initial_pose"] == pytest.approx([0.0, 0.0, math.pi / 3])
    assert sim["disturbance"] == "paper" and sim["dt"] == 0.01
    assert s.node_overrides("ship_controller")["reference"] == "ellipse"
    assert all(s.params_files[n].is_file() for n in ("marine_sim", "ship_controller", "thrust_allocator"))
    text = params_yaml("marine_sim", sim)
    assert yaml.safe_load(text)["/**"]["ros__parameters"]["dt"] == 0.01


@pytest.mark.parametrize(
    "data, message",
    [
        ({"dt": 0.01}, "duration"),
        ({"duration": -1.0}, "positive"),
        ({"duration": 5.0, "mode": "warp"}, "lockstep or realtime"),
        ({"duration": 5.0, "disturbance": "storm"}, "disturbance"),
        ({"duration": 5.0, "initial_pose": [0, 0]}, "3 numbers"),
        ({"duration": 5.0, "reference": {"type": "spiral"}}, "reference"),
        ({"duration": 5.0, "nodes": {"autopilot": {}}}, "may only name"),
        ({"duration": 5.0, "nodes": {"marine_sim": {"params_file": "missing.yaml"}}}, "no file"),
        ({"duration": 5.0, "foreign_publishers": {"policy": "ignore"}}, "stop or warn"),
        ({"duration": 5.0, "foreign_publishers": {"allow": "joystick"}}, "list of node names"),
        ({"duration": 5.0, "foreign_publishers": {"alow": ["joystick"]}}, "did you mean 'allow'"),
    ],
)
def test_invalid_scenarios_are_refused(data, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(data)


def test_the_foreign_publisher_policy_and_allow_list_reach_every_loop_node():
    s = parse_scenario({"duration": 5.0, "foreign_publishers": {"policy": "warn", "allow": ["joystick"]}})
    for node in ("marine_sim", "ship_controller", "thrust_allocator"):
        overrides = s.node_overrides(node)
        assert overrides["foreign_publisher_policy"] == "warn"
        assert overrides["foreign_publisher_allow"] == ["joystick"]
    # an empty list stays out of the parameter files (ROS reads `[]` as not set)
    s = parse_scenario({"duration": 5.0, "foreign_publishers": {"allow": []}})
    assert "foreign_publisher_allow" not in s.node_overrides("thrust_allocator")


def test_constant_disturbance_and_actuators():
    s = parse_scenario({"duration": 5.0, "disturbance": [0.1, 0.0, -0.2], "actuators": "vessel"})
    sim = s.node_overrides("marine_sim")
    assert sim["disturbance"] == "constant" and sim["disturbance_constant"] == [0.1, 0.0, -0.2]
    # the vessel file's dynamics, for the plant and the allocator alike
    assert sim["actuator_dynamics"] is True and s.node_overrides("thrust_allocator")["actuator_dynamics"] is True
    assert parse_scenario({"duration": 5.0}).node_overrides("marine_sim")["actuator_dynamics"] is False
    with pytest.raises(ScenarioError, match=r"'actuators' must be none \(ideal thrusters\) or vessel"):
        parse_scenario({"duration": 5.0, "actuators": {"time_constant": 0.2}})


def test_tracking_windows():
    t = np.round(np.arange(0, 120.01, 0.01), 2)
    eta_d = np.column_stack([np.sin(t), np.cos(t), 3.1 * np.ones_like(t)])
    eta = eta_d.copy()
    eta[:, 0] += np.where(t < 30, 1.0, 0.001)
    eta[:, 2] = np.array([wrap_angle(v) for v in eta_d[:, 2] + 0.2])  # wraps across pi
    arrays = {"odom_t": t, "eta": eta, "state_t": t, "state_eta_d": eta_d}
    tt, pos, head = tracking_errors(arrays)
    windows = window_metrics(tt, pos, head)
    assert [(w["t0"], w["t1"]) for w in windows] == [(0, 30), (30, 60), (60, 120), (100, 120)]
    assert windows[0]["rms_position_error_m"] == pytest.approx(1.0, rel=1e-3)
    assert windows[3]["rms_position_error_m"] == pytest.approx(0.001)
    assert windows[3]["rms_heading_error_deg"] == pytest.approx(math.degrees(0.2))


def test_approximation_error():
    t = np.linspace(0, 100, 1001)
    f = np.column_stack([np.sin(t), np.cos(t), np.ones_like(t)])
    out = approximation_error(t, f * 1.01, f)
    assert out["relative_rms_error"] == pytest.approx(0.01)


def test_parameter_sets_from_the_command_line():
    from marine_bringup.scenarios.scenario import parse_parameter_sets

    sets = parse_parameter_sets(
        ["ship_controller.anti_windup=false", "ship_controller.k_c=[20, 20, 20]", "thrust_allocator.solver=daqp"]
    )
    assert sets == {
        "ship_controller": {"anti_windup": False, "k_c": [20, 20, 20]},
        "thrust_allocator": {"solver": "daqp"},
    }
    for bad in (
        "anti_windup=false",
        "ship_controller.anti_windup",
        "nowhere.x=1",
        "ship_controller.=1",
        "ship_controller.k=[1",
    ):
        with pytest.raises(ScenarioError, match="--set"):
            parse_parameter_sets([bad])


def test_settling_times():
    from marine_bringup.analysis.metrics import settling_times

    t = np.arange(0.0, 10.0, 1.0)
    error = np.array([2.0, 0.5, 0.02, 0.005, 0.02, 0.004, 0.0005, 0.0004, 0.002, 0.0001])
    # Inside 10 mm from t = 5 s on (the last excursion is at 4 s); inside 1 mm only from 9 s.
    assert settling_times(t, error) == {"10mm": 5.0, "1mm": 9.0}
    assert settling_times(t, np.full(10, 0.5)) == {"10mm": None, "1mm": None}
    assert settling_times(t, np.zeros(10)) == {"10mm": 0.0, "1mm": 0.0}
