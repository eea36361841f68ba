"""The plant node's policy without ROS (sim_loop.py): commands checked, the order of a step, live changes."""

import numpy as np
import pytest

from marine_common.configs import as_parameters
from marine_sim.config import SimConfig
from marine_sim.sim_loop import RejectedInputError, SimLoop

NAMES = ("tunnel", "main_port", "main_starboard")
STEP_NS = 10_000_000


def loop(**changes) -> SimLoop:
    looped = SimLoop({**as_parameters(SimConfig()), "disturbance": "none", **changes})
    looped.start(0.0)
    return looped


def setpoints(forces=((0.0, 0.5), (1.0, 0.0), (1.0, 0.0)), names=NAMES, pieces=(0, 0, 0)):
    return [(n, f[0], f[1], r) for n, f, r in zip(names, forces, pieces, strict=True)]


@pytest.mark.parametrize(
    ("entries", "why"),
    [
        (setpoints()[:2], "2 thrusters, expected 3"),
        (setpoints(names=("tunnel", "main_port", "bow")), "unknown or repeated thruster name 'bow'"),
        (setpoints(names=("tunnel", "main_port", "main_port")), "unknown or repeated thruster name 'main_port'"),
        (setpoints(forces=((0.0, np.nan), (1.0, 0.0), (1.0, 0.0))), "non-finite force"),
    ],
)
def test_a_malformed_command_is_refused_and_changes_nothing(entries, why):
    c = loop()
    with pytest.raises(RejectedInputError, match=f"^{why}$"):
        c.take_setpoints(0, entries)
    assert c.freshness.command_ns is None


def test_the_forces_are_taken_by_name_in_vessel_order():
    c = loop()
    entries = setpoints()[::-1]
    forces, pieces = c.parse([(n, fx, fy, i) for i, (n, fx, fy, _) in enumerate(entries)])
    np.testing.assert_array_equal(forces, [[0.0, 0.5], [1.0, 0.0], [1.0, 0.0]])
    assert pieces == [2, 1, 0]


def test_only_the_command_stamped_with_the_step_advances_lockstep():
    c = loop()
    with pytest.raises(RejectedInputError, match="ahead of sim time"):
        c.take_setpoints(STEP_NS, setpoints())
    assert c.take_setpoints(0, setpoints()).advance
    c.advance()
    assert c.take_setpoints(0, setpoints()).advance is False  # an old step's answer: applied, no step
    assert c.take_setpoints(STEP_NS, setpoints()).advance
    c.advance()
    assert c.take_setpoints(0, setpoints()).ignored  # older than the one in force


def test_real_time_commands_never_advance():
    c = loop(mode="realtime")
    assert not c.take_setpoints(0, setpoints()).advance
    assert c.steps_due(0.0) == 0 and c.steps_due(0.05) == 5


def test_a_step_applies_the_faults_due_before_it_integrates():
    c = loop(fault_events="0 main_port stuck_zero; 0 main_starboard stuck_zero; 0 tunnel stuck_zero")
    c.take_setpoints(0, setpoints())
    report = c.advance()
    assert [e.thruster for e in report.faults] == ["main_port", "main_starboard", "tunnel"]
    assert report.t_s == 0.0 and not report.zero_thrust
    assert c.plant.applied_tau.tolist() == [0.0, 0.0, 0.0]


def test_a_stale_command_gives_zero_thrust_and_says_so_once():
    c = loop(command_timeout=0.02)
    report = c.advance()  # no command yet: zero thrust, not stale
    assert report.zero_thrust and not report.stale and not report.stale_started
    c.take_setpoints(STEP_NS, setpoints())
    reports = [c.advance() for _ in range(5)]
    assert [r.zero_thrust for r in reports] == [False, False, False, True, True]
    assert [r.stale_started for r in reports] == [False, False, False, True, False]
    assert reports[3].command_age_s == pytest.approx(0.03) and reports[3].stale
    assert c.plant.applied_tau.tolist() == [0.0, 0.0, 0.0]
    assert c.take_setpoints(c.plant.t_ns, setpoints()).restored


def test_the_run_finishes_at_its_duration():
    c = loop(duration=0.03, mode="realtime")
    assert [c.advance().finished for _ in range(3)] == [False, False, True]
    assert c.steps_due(10.0) == 0


def test_a_refused_change_changes_nothing():
    c = loop()
    params = dict(c.params)
    with pytest.raises(ValueError, match="unknown thruster"):
        c.apply({**params, "fault_events": "1 bow stuck_zero", "duration": 5.0}, 0.0)
    assert c.params == params and c.gate.duration_s == 0.0


def test_a_change_says_what_the_timers_need():
    c = loop()
    change = c.apply({**c.params, "lockstep_degraded_timeout": 0.005, "command_timeout": 1.0}, 0.0)
    assert change.changed == {"lockstep_degraded_timeout", "command_timeout"}
    assert change.wait_s == 0.005 and change.tick_period_s is None and c.freshness.timeout_s == 1.0
    assert c.apply({**c.params, "real_time_factor": 2.0}, 0.0).tick_period_s is None  # lockstep: no timer
    r = loop(mode="realtime")
    assert r.apply({**r.params, "real_time_factor": 2.0}, 0.0).tick_period_s == pytest.approx(0.005)
    assert r.steps_due(0.05) == 10  # the pace at the new factor, from the change on


def test_the_disturbance_is_rebuilt_only_when_it_changes():
    c = loop()
    before = c.plant.disturbance
    c.apply({**c.params, "duration": 3.0}, 0.0)
    assert c.plant.disturbance is before
    c.apply({**c.params, "disturbance": "constant", "disturbance_constant": [1.0, 0.0, 0.0]}, 0.0)
    assert c.plant.disturbance is not before
