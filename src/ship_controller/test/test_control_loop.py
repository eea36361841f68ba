"""The controller node's policy without ROS (control_loop.py): inputs refused, the step, live changes."""

from dataclasses import replace

import numpy as np
import pytest

from marine_common.notices import RejectedInputError
from ship_controller.config import ControllerConfig
from ship_controller.control_loop import ControlLoop

ETA, NU = np.array([0.1, 1.9, 0.5]), np.zeros(3)


def loop(**changes) -> ControlLoop:
    return ControlLoop(replace(ControllerConfig(), hidden_nodes=20, **changes))


def test_odometry_whose_stamp_does_not_increase_is_refused():
    c = loop(anti_windup=False, force_limits_enabled=False)
    assert c.take_measurement(10, ETA, NU)[0] is not None
    for stamp in (10, 9):
        with pytest.raises(RejectedInputError, match="time not increasing"):
            c.take_measurement(stamp, ETA, NU)
    assert c.last_odom_ns == 10
    assert c.take_measurement(11, ETA, NU)[0].stamp_ns == 11


def test_a_non_finite_shortfall_is_refused_and_a_finite_one_releases_the_held_measurement():
    c = loop()
    c.step(c.take_measurement(10, ETA, NU)[0])  # a command at 10: the next measurement waits for its status
    assert c.take_measurement(20, ETA, NU) == (None, False)
    with pytest.raises(RejectedInputError, match="non-finite"):
        c.take_status(10, np.array([0.0, np.nan, 0.0]))
    ready, back = c.take_status(10, np.array([0.5, 0.0, 0.0]))
    assert ready.stamp_ns == 20 and not back
    assert c.step(ready).shortfall.tolist() == [0.5, 0.0, 0.0]


def test_a_non_finite_command_resets_the_law_and_sends_zero():
    c = loop(anti_windup=False, force_limits_enabled=False)
    c.step(c.take_measurement(10, ETA, NU)[0])
    c.controller.law.network.weights[:] = np.inf
    done = c.step(c.take_measurement(20, ETA, NU)[0])
    assert done.reset and done.step.output.tau.tolist() == [0.0, 0.0, 0.0]
    assert not c.controller.law.network.weights.any()
    assert not c.step(c.take_measurement(30, ETA, NU)[0]).reset


def test_a_gain_change_is_made_in_place_and_keeps_what_the_law_learned():
    c = loop()
    c.step(c.take_measurement(10, ETA, NU)[0])
    law, network, reference = c.controller.law, c.network, c.controller.reference
    law.anti_windup.zeta = (0.1, 0.2, 0.3)
    weights = network.weights.copy()
    change = c.apply(replace(c.config, k_c=(20.0, 20.0, 20.0), anti_windup_inertia=(30.0, 30.0, 3.0)))
    assert change.changed == {"k_c", "anti_windup_inertia"} and change.notices.infos == []
    assert c.controller.law is law and c.network is network and c.controller.reference is reference
    assert law.k_c.tolist() == [20.0, 20.0, 20.0] and law.anti_windup.inertia.tolist() == [30.0, 30.0, 3.0]
    assert law.anti_windup.zeta == (0.1, 0.2, 0.3) and np.array_equal(network.weights, weights)


def test_a_network_change_rebuilds_the_network_and_the_law_and_says_so():
    c = loop()
    old_law, old_network = c.controller.law, c.network
    change = c.apply(replace(c.config, seed=7))
    assert change.changed == {"seed"} and "network rebuilt" in change.notices.infos[0]
    assert c.network is not old_network and c.network.seed == 7
    assert c.controller.law is not old_law and c.controller.law.network is c.network


def test_a_reference_change_keeps_the_law():
    c = loop()
    law = c.controller.law
    c.apply(replace(c.config, reference="station_keeping"))
    assert c.controller.law is law and type(c.controller.reference).__name__ == "StationKeepingReference"


def test_switching_laws_drops_and_rebuilds_the_network():
    c = loop()
    c.apply(replace(c.config, law="pid"))
    assert c.network is None and c.controller.law.law == "pid"
    c.apply(replace(c.config, law="rbfnn"))
    assert c.network is not None and c.controller.law.network is c.network


def test_a_refused_change_changes_nothing():
    c = loop()
    law, config = c.controller.law, c.config
    with pytest.raises(ValueError, match="force_limits_enabled true needs anti_windup true"):
        c.apply(replace(c.config, anti_windup=False, k_c=(1.0, 1.0, 1.0)))
    assert c.config is config and c.controller.law is law and law.k_c.tolist() == [15.0, 15.0, 15.0]
    assert c.sync.needed


def test_the_wait_for_statuses_follows_anti_windup():
    c = loop()
    c.apply(replace(c.config, anti_windup=False, force_limits_enabled=False))
    assert not c.sync.needed and c.controller.law.anti_windup is None
    c.step(c.take_measurement(10, ETA, NU)[0])
    assert c.take_measurement(20, ETA, NU)[0] is not None  # no status awaited


def test_the_law_uses_the_loops_network_and_the_pid_has_none():
    c = loop()
    assert c.controller.law.network is c.network
    assert loop(law="pid").network is None


def test_the_messages_say_what_was_refused_and_what_was_rebuilt():
    c = loop(anti_windup=False, force_limits_enabled=False)
    c.take_measurement(1_500_000_000, ETA, NU)
    with pytest.raises(RejectedInputError, match=r"^time not increasing \(1\.250 s after 1\.500 s\)$"):
        c.take_measurement(1_250_000_000, ETA, NU)
    with pytest.raises(RejectedInputError, match=r"^non-finite limit_shortfall$"):
        c.take_status(0, np.array([np.inf, 0.0, 0.0]))
    change = c.apply(replace(c.config, hidden_nodes=30, sigma=4.0))
    assert change.notices.infos == ["network rebuilt: n = 30, sigma = 4.0, seed = 0; weights reset to zero"]
    c.apply(replace(c.config, anti_windup=True, k_c=(20.0, 20.0, 20.0)))
    assert c.sync.needed is True


def test_the_step_is_taken_at_the_measurement_time_with_the_status_shortfall():
    def run(shortfall):
        c = loop()
        c.step(c.take_measurement(0, ETA, NU)[0])
        c.take_measurement(10_000_000, ETA, NU)
        ready, _ = c.take_status(0, shortfall)
        return c.step(ready)

    plain, cut = run(np.zeros(3)), run(np.array([5.0, 0.0, 0.0]))
    # The ellipse at t = 0.01 s: x_d = 3 sin(0.001), y_d = 2 cos(0.001).
    assert plain.step.reference.eta[:2] == pytest.approx([3 * np.sin(0.001), 2 * np.cos(0.001)], abs=1e-12)
    assert not np.array_equal(plain.step.output.anti_windup_state, cut.step.output.anti_windup_state)
