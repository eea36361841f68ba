"""The modes in the control loop, without ROS: requests, stations, the scripted pilot, what each mode
sends and what the network learns while the pilot holds an axis."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from marine_common.notices import RejectedInputError
from ship_controller.allocation_sync import Measurement
from ship_controller.config import ControllerConfig
from ship_controller.control_loop import ControlLoop
from ship_controller.modes import ModeRequestError

LARGEST, SMALLEST = np.array([16.0, 6.4, 7.3]), np.array([-11.0, -6.4, -7.3])
CONFIG = ControllerConfig(hidden_nodes=50, reference="station_keeping", station_target=(0.0, 0.0, 0.0))


def loop_with_forces(**changes) -> ControlLoop:
    loop = ControlLoop(replace(CONFIG, **changes))
    loop.take_axis_forces(LARGEST, SMALLEST)
    return loop


def run(loop: ControlLoop, t0: float, t1: float, eta=(0.1, -0.2, 0.3), nu=(0.01, 0.02, 0.001)):
    """Steps at 100 Hz from t0 to t1 (s) at a fixed measured state; the commands sent (k, 3)."""
    out = []
    for k in range(round(t0 * 100), round(t1 * 100)):
        m = Measurement(k * 10_000_000, np.array(eta), np.array(nu))
        loop.last_odom_ns = m.stamp_ns
        out.append(loop.step(m).step.output.tau.copy())
    return np.array(out)


def test_requests_that_cannot_be_met_are_refused_with_the_reason():
    loop = ControlLoop(CONFIG)
    with pytest.raises(ModeRequestError, match="no odometry"):
        loop.request_mode("auto_position", "bridge")
    run(loop, 0.0, 0.05)
    with pytest.raises(ModeRequestError, match="unknown mode 'sail'"):
        loop.request_mode("sail", "bridge")
    with pytest.raises(ModeRequestError, match="allocation_capacity"):
        loop.request_mode("joystick", "bridge")
    assert loop.pilot_refused == 3 and loop.modes.mode == "auto_track" and loop.modes.station == ""
    loop.request_mode("auto_position", "bridge")
    run(loop, 0.05, 0.1)
    assert loop.modes.mode == "auto_position"


def test_joystick_sends_the_fraction_of_each_axis_force():
    loop = loop_with_forces(pilot_timeout_s=10.0)
    run(loop, 0.0, 1.0)
    loop.request_mode("joystick", "bridge")
    loop.take_pilot(np.array([0.5, -0.25, 1.0]), 1.0, 100.0, "bridge")
    sent = run(loop, 1.0, 6.0)
    np.testing.assert_allclose(sent[-1], [0.5 * 16.0, 0.25 * -6.4, 7.3], atol=1e-12)
    assert not loop.modes.transfer.active


def test_a_second_station_is_ignored_until_it_takes_command():
    loop = loop_with_forces()
    run(loop, 0.0, 0.1)
    loop.request_mode("joystick", "bridge")
    assert loop.take_pilot(np.array([0.0, 0.5, 0.0]), 0.1, 10.0, "wing") == "ignored"
    assert loop.pilot_ignored == 1 and not loop.modes.pilot.fresh(0.1)
    loop.request_mode("joystick", "wing")  # the hand-over
    assert loop.take_pilot(np.array([0.0, 0.5, 0.0]), 0.1, 10.1, "wing") == "used"
    assert loop.take_pilot(np.array([0.0, 0.9, 0.0]), 0.1, 10.2, "bridge") == "ignored"


def test_refused_commands_are_counted_and_change_nothing():
    loop = loop_with_forces()
    run(loop, 0.0, 0.1)
    loop.request_mode("joystick", "bridge")
    loop.take_pilot(np.array([0.0, 0.5, 0.0]), 0.1, 10.0, "bridge")
    for bad in ([math.nan, 0.0, 0.0], [0.0, math.inf, 0.0]):
        with pytest.raises(RejectedInputError):
            loop.take_pilot(np.array(bad), 0.1, 11.0, "bridge")
    assert loop.pilot_refused == 2
    np.testing.assert_array_equal(loop.modes.pilot.target, [0.0, 0.5, 0.0])


def test_the_scripted_pilot_acts_at_its_sim_times():
    loop = loop_with_forces(pilot_events="1.0 mode joystick; 1.5 command 0 0.5 0; 3.0 mode auto_track")
    run(loop, 0.0, 1.0)
    assert loop.modes.mode == "auto_track"
    sent = run(loop, 1.0, 3.0)
    assert loop.modes.mode == "joystick" and loop.modes.station == "script"
    assert sent[-1][1] == pytest.approx(0.5 * 6.4)
    run(loop, 3.0, 3.1)
    assert loop.modes.mode == "auto_track"


def test_held_axes_neither_learn_nor_forget():
    loop = loop_with_forces()
    run(loop, 0.0, 2.0)  # the network learns something on every axis
    w0 = loop.network.weights.copy()
    loop.request_mode("auto_heading", "bridge")
    run(loop, 2.0, 4.0)
    w1 = loop.network.weights.copy()
    np.testing.assert_array_equal(w1[:, :2], w0[:, :2])  # x and y: the pilot's, held
    assert np.any(w1[:, 2] != w0[:, 2])  # the heading: the law's, still learning
    loop.request_mode("joystick", "bridge")
    run(loop, 4.0, 6.0)
    np.testing.assert_array_equal(loop.network.weights, w1)
    loop.request_mode("auto_track", "bridge")
    run(loop, 6.0, 6.5)
    assert np.any(loop.network.weights != w1)


def test_auto_track_is_rejoined_from_where_the_ship_is():
    loop = loop_with_forces()
    run(loop, 0.0, 1.0, eta=(0.0, 0.0, 0.0), nu=(0.0, 0.0, 0.0))
    loop.request_mode("joystick", "bridge")
    run(loop, 1.0, 2.0, eta=(0.5, 0.3, 0.2), nu=(0.0, 0.0, 0.0))
    loop.request_mode("auto_track", "bridge")
    m = Measurement(200 * 10_000_000, np.array([0.5, 0.3, 0.2]), np.zeros(3))
    first = loop.step(m).step
    np.testing.assert_allclose(first.output.eta_error, 0.0, atol=1e-12)  # asked to be where it is
    np.testing.assert_allclose(first.reference.eta, [0.5, 0.3, 0.2], atol=1e-12)
