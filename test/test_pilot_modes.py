"""The pilot's modes through the graph, in lockstep with the scripted pilot and DAQP: joystick force,
auto_heading on a sideways transit, auto_position after it, a jog, and bumpless switches."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from graph_helpers import ROOT, read_with_rosbags, scenario, stamp_s
from marine_bringup.run.orchestrator import RunOptions, run_scenario

pytestmark = pytest.mark.graph

TRANSIT = ROOT / "config" / "scenarios" / "pilot_sideways_transit.yaml"
HIGH_Q = [10000.0, 10000.0, 100000.0]  # slack weights 100x the paper's: the asked force is delivered
STATION = {"type": "station_keeping", "station_target": [0.0, 0.0, 0.0]}
WARNING_M = 3.0 / 70.0  # IMCA M 220's 3 m position warning at Cybership II's 1:70


def run(path, tmp_path):
    result = run_scenario(RunOptions(path, out_dir=tmp_path / "run", quiet=True, plots=False))
    assert result.exit_code == 0, result.reason
    return read_with_rosbags(result.out_dir / "bag")


def states(messages) -> dict[str, np.ndarray]:
    rows = messages["/controller_state"]
    return {
        "t": np.array([stamp_s(m) for _, m in rows]),
        "mode": np.array([m.mode for _, m in rows]),
        "eta": np.array([m.eta for _, m in rows]),
        "error": np.array([m.eta_error for _, m in rows]),
        "setpoint": np.array([m.setpoint for _, m in rows]),
        "tau": np.array([[w.force.x, w.force.y, w.torque.z] for w in (m.tau_commanded for _, m in rows)]),
    }


def wrenches(messages, topic: str, field: str) -> tuple[np.ndarray, np.ndarray]:
    rows = [(stamp_s(m), getattr(m, field)) for _, m in messages[topic]]
    return np.array([t for t, _ in rows]), np.array([[w.force.x, w.force.y, w.torque.z] for _, w in rows])


def assert_bumpless(s: dict[str, np.ndarray]) -> int:
    """Each switch's step change of the command is no larger than the largest in the 1 s before it."""
    switches = np.flatnonzero(s["mode"][1:] != s["mode"][:-1]) + 1
    for i in switches:
        before = np.abs(np.diff(s["tau"][i - 101 : i], axis=0)).max(axis=0)
        at = np.abs(s["tau"][i] - s["tau"][i - 1])
        assert np.all(at <= before), (s["t"][i], at, before)
    return len(switches)


@pytest.mark.parametrize("actuators", ["none", "vessel"])
def test_joystick_asks_half_the_largest_sway_force_and_gets_it(tmp_path, actuators):
    path = scenario(
        tmp_path,
        name=f"joystick_{actuators}",
        duration=41.0,
        initial_pose=[0.0, 0.0, 0.0],
        reference=STATION,
        actuators=actuators,
        pilot=[{"t": 20.0, "mode": "joystick"}, {"t": 20.0, "command": [0.0, 0.5, 0.0]}],
        nodes={"thrust_allocator": {"solver": "daqp", "q_diag": HIGH_Q}},
    )
    messages = run(path, tmp_path)
    capacity = messages["/allocation_capacity"][-1][1]
    y_max, lever = capacity.axis_max.force.y, capacity.axis_max.torque.z / capacity.axis_max.force.y
    assert y_max == pytest.approx(6.399, abs=1e-3) and capacity.axis_min.force.y == pytest.approx(-y_max)
    # The thrusters with dynamics turn first (about 1 s): from 2 s after the switch the force asked is there.
    start = 20.0 if actuators == "none" else 22.0
    for topic, field in (("/allocation_status", "tau_achieved"), ("/applied_wrench", "wrench")):
        t, w = wrenches(messages, topic, field)
        mean = w[(t >= start) & (t < 40.0)].mean(axis=0)
        assert mean[1] == pytest.approx(0.5 * y_max, rel=0.01), topic
        assert abs(mean[0]) < 0.01 * 0.5 * y_max and abs(mean[2]) / lever < 0.01 * 0.5 * y_max, topic
    s = states(messages)
    assert set(s["mode"][s["t"] >= 20.0]) == {"joystick"}
    assert assert_bumpless(s) == 1


@pytest.mark.parametrize("actuators", ["none", "vessel"])
def test_sideways_transit_in_auto_heading_then_auto_position(tmp_path, actuators):
    data = yaml.safe_load(TRANSIT.read_text())
    data["actuators"] = actuators
    path = tmp_path / "transit.yaml"
    path.write_text(yaml.safe_dump(data))
    s = states(run(path, tmp_path))
    t, heading_error = s["t"], s["error"][:, 2]
    in_heading = (t >= 40.0) & (t < 50.0)
    assert set(s["mode"][in_heading]) == {"auto_heading"}
    moved = s["eta"][np.searchsorted(t, 50.0), 1] - s["eta"][np.searchsorted(t, 40.0), 1]
    assert 0.9 < moved < 1.1  # about 1 m to starboard
    assert math.degrees(math.sqrt(np.mean(heading_error[in_heading] ** 2))) <= 0.05
    hold = (t >= 60.0) & (t < 90.0)  # from 10 s after the transit, 30 s
    e = s["error"][hold]
    assert math.sqrt(np.mean(e[:, 0] ** 2 + e[:, 1] ** 2)) <= 1e-3
    assert np.ptp(s["setpoint"][hold], axis=0).max() == 0.0  # held, not jogged
    assert assert_bumpless(s) == 2


def test_a_jog_moves_the_setpoint_and_the_ship_follows(tmp_path):
    path = scenario(
        tmp_path,
        name="jog",
        duration=50.0,
        initial_pose=[0.0, 0.0, 0.0],
        reference=STATION,
        pilot=[
            {"t": 20.0, "mode": "auto_position"},
            {"t": 25.0, "command": [0.4, 0.0, 0.0]},  # 0.4 x jog_speed_m_s 0.05 = 0.02 m/s ahead
            {"t": 35.0, "command": [0.0, 0.0, 0.0]},
        ],
        nodes={"thrust_allocator": {"solver": "daqp"}},
    )
    s = states(run(path, tmp_path))
    t, sp = s["t"], s["setpoint"]
    moved = np.hypot(*(sp[-1, :2] - sp[np.searchsorted(t, 25.0) - 1, :2]))
    assert moved == pytest.approx(0.2, rel=0.02)
    after = t >= 20.0
    assert np.hypot(*(s["eta"][after, :2] - sp[after, :2]).T).max() < WARNING_M
    assert assert_bumpless(s) == 1
