"""The plant node's policy without ROS (sim_loop.py): commands checked, the order of a step, live changes."""

from dataclasses import replace

import numpy as np
import pytest

from marine_common.notices import RejectedInputError
from marine_sim.config import SimConfig
from marine_sim.sim_loop import SimLoop

NAMES = ("tunnel", "main_port", "main_starboard")
STEP_NS = 10_000_000


def loop(**changes) -> SimLoop:
    looped = SimLoop(replace(SimConfig(), disturbance="none", **changes))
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
    config = c.config
    with pytest.raises(ValueError, match="unknown thruster"):
        c.apply(replace(config, fault_events="1 bow stuck_zero", duration=5.0), 0.0)
    assert c.config is config and c.gate.duration_s == 0.0


def test_a_change_says_what_the_timers_need():
    c = loop()
    change = c.apply(replace(c.config, lockstep_degraded_timeout=0.005, command_timeout=1.0), 0.0)
    assert change.changed == {"lockstep_degraded_timeout", "command_timeout"}
    assert change.wait_s == 0.005 and change.tick_period_s is None and c.freshness.timeout_s == 1.0
    assert c.apply(replace(c.config, real_time_factor=2.0), 0.0).tick_period_s is None  # lockstep: no timer
    r = loop(mode="realtime")
    assert r.apply(replace(r.config, real_time_factor=2.0), 0.0).tick_period_s == pytest.approx(0.005)
    assert r.steps_due(0.05) == 10  # the pace at the new factor, from the change on


def test_the_disturbance_is_rebuilt_only_when_it_changes():
    c = loop()
    before = c.plant.disturbance
    c.apply(replace(c.config, duration=3.0), 0.0)
    assert c.plant.disturbance is before
    c.apply(replace(c.config, disturbance="constant", disturbance_constant=(1.0, 0.0, 0.0)), 0.0)
    assert c.plant.disturbance is not before


def test_time_starts_once_and_the_pace_from_the_first_answer():
    c = SimLoop(replace(SimConfig(), mode="realtime"))
    assert c.start(5.0) is True and c.start(6.0) is False
    assert c.steps_due(5.05) == 0  # the answer to the first state is not in: no pace yet
    c.take_setpoints(0, setpoints())
    assert c.steps_due(5.06) == 0  # the pace starts at this tick, not at start()
    assert c.steps_due(5.11) == 5


def test_behind_its_pace_the_plant_steps_on_each_answer_and_never_before_it():
    c = SimLoop(replace(SimConfig(), mode="realtime"))
    c.start(0.0)
    c.take_setpoints(0, setpoints())
    assert c.steps_due(0.0) == 0  # the pace starts here
    assert c.steps_due(0.035) == 4  # a tick 2.5 periods late: one step is taken
    c.paced(0.035)
    c.advance()
    assert not c.overdue(0.036)  # behind, but the answer to t = 0.01 s is not in
    c.take_setpoints(STEP_NS, setpoints())
    assert c.overdue(0.036)  # it is: the next step now
    c.paced(0.036)
    c.advance()
    # due at 0.01 and 0.02 s, taken at 0.035 and 0.036 s: 2.5 and 1.6 periods late
    assert (c.pacer.late_steps, c.pacer.late_steps_one_period) == (1, 2)
    c.take_setpoints(2 * STEP_NS, setpoints())
    assert c.overdue(0.037) and not c.overdue(0.029)  # due at 0.03 s: not before
    assert not loop().overdue(1.0)  # lockstep: answers step by the handshake


def test_a_due_step_waits_for_its_answer_until_a_period_past_its_time():
    c = SimLoop(replace(SimConfig(), mode="realtime"))
    c.start(0.0)
    c.take_setpoints(0, setpoints())
    c.steps_due(0.0)  # the pace starts
    assert c.tick_steps(0.01)  # due and answered
    c.paced(0.01)
    c.advance()
    assert not c.tick_steps(0.02)  # due, its answer not in: the tick waits
    assert not c.overdue(0.02)
    c.take_setpoints(STEP_NS, setpoints())
    assert c.overdue(0.023)  # the answer steps it, 0.3 periods late
    c.paced(0.023)
    c.advance()
    assert not c.tick_steps(0.03)  # no answer to t = 0.02 s ...
    assert c.tick_steps(0.0401)  # ... a period past its time: it goes with the command in force
    c.paced(0.0401)
    assert not c.advance().in_time
    assert c.pacer.late_steps_one_period == 0


def test_without_an_answer_the_pace_starts_once_the_wait_runs_out():
    c = SimLoop(replace(SimConfig(), mode="realtime", lockstep_timeout=2.0))
    c.start(5.0)
    assert c.steps_due(6.99) == 0
    assert c.steps_due(7.0) == 0  # the wait ran out: the pace starts here
    assert c.steps_due(7.05) == 5


def test_what_a_step_asks_the_node_to_count_and_say():
    c = loop(command_timeout=0.01, duration=0.03, fault_events="0.01 tunnel stuck_zero")
    c.take_setpoints(0, setpoints())
    first = c.advance().notices
    assert (first.events, first.warnings, first.infos) == ([], [], [])
    second = c.advance().notices  # the fault at 0.01 s, and the command of t = 0 followed again
    assert second.events == [("thruster_faults", None), ("steps_answered_late", None)]
    assert second.warnings == ["t = 0.010 s: thruster fault '0.01 tunnel stuck_zero' applied"]
    third = c.advance().notices  # the command of t = 0 is 0.02 s old: stale; and the duration is reached
    assert third.events == [("stale_steps", None)]
    assert third.warnings == [
        "thruster command is 0.020 s old (> command_timeout 0.01 s): zero thrust until a fresh command arrives"
    ]
    assert third.infos == ["duration reached at t = 0.030 s; stepping stopped"]


def test_each_step_says_which_command_the_thrusters_followed():
    c = loop()
    c.advance()  # no command yet: zero thrust, nothing followed
    assert c.last_step.command_ns is None and not c.last_step.in_time
    c.take_setpoints(10_000_000, setpoints())
    c.advance()
    assert (c.last_step.command_ns, c.last_step.in_time) == (10_000_000, True)
    report = c.advance()  # the same command a step later: the answer to this step came late
    assert (report.command_ns, report.in_time) == (10_000_000, False)
    assert ("steps_answered_late", None) in report.notices.events
    c.reset()
    assert c.last_step is None


def test_what_a_command_asks_the_node_to_count_and_say():
    c = loop()
    outside = c.take_setpoints(0, setpoints(forces=((0.0, 50.0), (1.0, 0.0), (1.0, 0.0))))
    assert outside.clipped == 1 and not outside.ignored
    assert outside.notices.events == [("clipped_commands", "1 thruster command(s) outside their region clipped")]
    c.advance()
    c.on_timeout()
    back = c.take_setpoints(STEP_NS, setpoints())
    assert back.answers_back and back.notices.infos == ["lockstep answers are back"]
    assert c.take_setpoints(0, setpoints()).notices.events == [
        ("out_of_order", "setpoints older than the command in force ignored")
    ]


def test_a_lockstep_timeout_is_counted_and_said_once_per_degraded_stretch():
    c = loop()
    first, second = c.on_timeout(), c.on_timeout()
    assert first.events == second.events == [("lockstep_timeouts", None)]
    assert first.warnings == [
        "no thruster command answered t = 0.000 s within 2.0 s: stepping on with the last command (lockstep degraded)"
    ]
    assert second.warnings == []


def test_a_change_reaches_every_part_it_names():
    c = loop()
    c.apply(
        replace(
            c.config,
            disturbance="constant",
            disturbance_constant=(1.0, -2.0, 0.5),
            initial_pose=(1.0, 2.0, 0.3),
            initial_velocity=(0.1, 0.0, 0.0),
            duration=7.0,
            visualization_period=0.1,
        ),
        0.0,
    )
    assert tuple(c.plant.disturbance(0.0)) == (1.0, -2.0, 0.5)
    assert c.plant.eta0.tolist() == [1.0, 2.0, 0.3] and c.plant.nu0.tolist() == [0.1, 0.0, 0.0]
    assert c.gate.duration_s == 7.0 and c.marker_every == 10
    c.apply(replace(c.config, disturbance_constant=(0.0, 0.0, 1.0)), 0.0)
    assert tuple(c.plant.disturbance(0.0)) == (0.0, 0.0, 1.0)
    assert c.apply(replace(c.config, duration=8.0), 0.0).wait_s is None  # the waits did not change


def test_markers_go_out_every_visualization_period():
    c = loop(visualization_period=0.02)
    due = []
    for _ in range(5):
        due.append(c.markers_due())
        c.advance()
    assert due == [True, False, True, False, True]
    none, every = loop(visualization_period=0.0), loop(visualization_period=0.01)
    assert none.marker_every == 0 and not none.markers_due()
    assert every.markers_due() and (every.advance() is not None) and every.markers_due()


def test_a_new_disturbance_kind_alone_rebuilds_it():
    c = loop()
    assert tuple(c.plant.disturbance(10.0)) == (0.0, 0.0, 0.0)
    c.apply(replace(c.config, disturbance="paper"), 0.0)
    assert tuple(c.plant.disturbance(10.0)) != (0.0, 0.0, 0.0)


def test_the_start_up_line_names_the_vessel_and_the_run():
    assert loop().describe() == (
        "vessel 'cybership2' with thrusters tunnel, main_port, main_starboard; mode lockstep, dt 0.01 s, "
        "disturbance none, current none, no wind, no waves, eta0 [0.0, 0.0, 1.0471975511965976]"
    )
