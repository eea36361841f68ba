"""The allocator node's policy without ROS (allocation_loop.py): commands and ticks, capacity, faults."""

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from marine_common.notices import RejectedInputError
from marine_common.thruster_health import attainable_box
from thrust_allocator.allocation_loop import AllocationLoop, status_notices
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.status import (
    STATUS_FALLBACK_PREVIOUS,
    STATUS_FALLBACK_PROJECTED,
    STATUS_OPTIMAL,
    STATUS_SUBOPTIMAL,
)

TAU = np.array([2.0, 0.5, 0.2])


def loop(**changes) -> AllocationLoop:
    return AllocationLoop(replace(AllocatorConfig(), solver="daqp", **changes))


def test_before_any_clock_a_command_is_answered_at_once_and_after_one_it_waits_for_its_tick():
    c = loop()
    command, stamp = c.take_tau(TAU)
    assert command.finite and stamp == 0
    assert c.take_clock(0) is None
    c.answer(command, 0)
    command, stamp = c.take_tau(TAU)  # ahead of the next tick: held
    assert stamp is None
    held = c.take_clock(10_000_000)
    assert held is not None and held[1] == 10_000_000 and held[0] is command


def test_a_non_finite_tau_repeats_the_previous_setpoints():
    c = loop()
    first, _, _ = c.answer(c.take_tau(TAU)[0], 0)
    command, _ = c.take_tau(np.array([np.nan, 0.0, 0.0]))
    assert not command.finite
    repeated, _, _ = c.answer(command, 10_000_000)
    np.testing.assert_array_equal(repeated.u, first.u)


def test_an_announced_failure_reconfigures_before_the_step_it_is_due():
    c = loop(thruster_events="0.02 tunnel failed")
    c.answer(c.take_tau(TAU)[0], 10_000_000)
    assert c.capacity_in_force.in_use == ("tunnel", "main_port", "main_starboard")
    before = c.allocator
    result, capacity, _ = c.answer(c.take_tau(TAU)[0], 20_000_000)
    assert capacity is c.capacity_in_force and capacity.t_ns == 20_000_000 and capacity.degraded
    assert capacity.in_use == ("main_port", "main_starboard") and capacity.why == "0.02 tunnel failed"
    assert c.allocator is not before and capacity.combinations == len(c.allocator.combinations)
    assert np.all(result.u[0] == 0.0)


def test_a_service_call_is_refused_or_reconfigures():
    c = loop()
    with pytest.raises(ValueError):
        c.set_state("bow", "failed", 0.0)
    assert not c.capacity_in_force.degraded
    capacity = c.set_state("main_port", "derated", 0.5)
    assert capacity.why == "main_port derated 0.5" and capacity.degraded
    assert capacity.upper[0] < loop().capacity_in_force.upper[0]


def test_a_thruster_that_does_not_deliver_is_taken_out():
    c = loop(fault_detection=True, fault_detection_steps=3)
    out = []
    for k in range(4):
        result, _, _ = c.answer(c.take_tau(TAU)[0], k * 10_000_000)
        delivered = result.u.copy()
        delivered[1] = 0.0  # main_port gives nothing
        b = c.vessel.configuration_matrix
        out.append(c.take_applied(k * 10_000_000, b @ delivered.reshape(-1))[0])
    assert out[:2] == [None, None] and out[2] is not None
    assert out[2].why.startswith("thruster main_port did not deliver its command on 3 steps in a row")
    assert "main_port" not in out[2].in_use


def test_the_applied_wrench_is_paired_by_stamp_and_a_non_finite_one_refused():
    c = loop(fault_detection=True)
    for k in range(3):
        c.answer(c.take_tau(TAU)[0], k * 10_000_000)
    assert c.take_applied(5, np.zeros(3))[0] is None  # no step at that stamp
    with pytest.raises(RejectedInputError, match="non-finite wrench"):
        c.take_applied(20_000_000, np.array([np.inf, 0.0, 0.0]))
    assert c.take_applied(0, np.zeros(3))[0] is None  # dropped with the steps before 20 ms


def test_a_refused_parameter_change_changes_nothing_and_a_good_one_keeps_the_state():
    c = loop()
    c.answer(c.take_tau(TAU)[0], 0)
    before = c.allocator
    with pytest.raises(ValueError):
        c.apply(replace(c.config, thruster_events="1 bow failed", solver="osqp"))
    assert c.allocator is before and c.config.solver == "daqp"
    c.apply(replace(c.config, solver="osqp"))
    assert c.allocator.solver == "osqp" and c.allocator is not before


@pytest.mark.parametrize(
    ("status", "robust", "kinds"),
    [
        (STATUS_OPTIMAL, 0, []),
        (STATUS_OPTIMAL, 1, ["robust_resolves"]),
        (STATUS_FALLBACK_PREVIOUS, 0, ["solver_fallbacks"]),
        (STATUS_FALLBACK_PROJECTED, 0, ["solver_fallbacks"]),
        (STATUS_SUBOPTIMAL, 2, ["suboptimal_allocations", "robust_resolves"]),
    ],
)
def test_the_steps_that_were_not_plainly_optimal_are_counted(status, robust, kinds):
    result = SimpleNamespace(status=status, status_text="why", robust_solves=robust)
    assert [k for k, _ in status_notices(result).events] == kinds


def test_at_start_the_capacity_is_whole_and_nothing_is_detected_without_detection():
    c = loop()
    start = c.capacity_in_force
    assert (start.t_ns, start.why, start.degraded) == (0, "", False)
    lower, upper = attainable_box(c.vessel)
    np.testing.assert_array_equal(start.lower, lower)
    np.testing.assert_array_equal(start.upper, upper)
    assert c.detector is None
    c.answer(c.take_tau(TAU)[0], 0)
    capacity, notices = c.take_applied(0, np.zeros(3))  # the delivery check only
    assert capacity is None and notices.events == []


def test_a_clock_tick_sets_sim_time_and_a_step_without_events_changes_no_capacity():
    c = loop()
    c.take_clock(1_230_000_000)
    assert c.sim_time_ns == 1_230_000_000
    assert c.answer(c.take_tau(TAU)[0], 1_230_000_000)[1] is None


def test_events_due_together_are_one_reconfiguration_stamped_with_the_step():
    c = loop(thruster_events="0.01 tunnel failed; 0.01 main_port derated 0.5")
    _, capacity, _ = c.answer(c.take_tau(TAU)[0], 10_000_000)
    assert capacity.t_ns == 10_000_000
    assert capacity.why == "0.01 tunnel failed; 0.01 main_port derated 0.5"
    c.take_clock(30_000_000)
    failed = c.set_state("main_port", "failed", 0.0)
    assert failed.why == "main_port failed" and failed.t_ns == 30_000_000


def test_a_detected_fault_is_stamped_with_the_step_it_was_seen_on():
    c = loop(fault_detection=True, fault_detection_steps=1)
    result, _, _ = c.answer(c.take_tau(TAU)[0], 50_000_000)
    delivered = result.u.copy()
    delivered[2] = 0.0
    capacity, _ = c.take_applied(50_000_000, c.vessel.configuration_matrix @ delivered.reshape(-1))
    assert capacity.t_ns == 50_000_000 and "main_starboard" not in capacity.in_use
    with pytest.raises(RejectedInputError, match=r"^non-finite wrench$"):
        c.answer(c.take_tau(TAU)[0], 60_000_000)
        c.take_applied(60_000_000, np.array([0.0, np.nan, 0.0]))


def test_a_command_that_waited_too_long_for_its_tick_is_answered_at_the_current_time():
    c = loop()
    c.take_clock(0)
    c.answer(c.take_tau(TAU)[0], 0)
    command, stamp = c.take_tau(TAU)
    assert stamp is None
    released = c.clock_wait_over()
    assert released is not None and released[0] is command and released[1] == 0
    assert c.clock_wait_over() is None


def states_of(c: AllocationLoop, forces) -> list:
    """/thruster_states entries (name, surge N, sway N, piece) of ``forces`` (h, 2), vessel order."""
    return [(t.name, float(f[0]), float(f[1]), 0) for t, f in zip(c.vessel.thrusters, forces, strict=True)]


def test_a_step_is_planned_from_the_state_measured_at_its_stamp_and_from_the_model_without_one():
    c = loop(actuator_dynamics=True)
    _, _, notices = c.answer(c.take_tau(TAU)[0], 0)  # no state yet: the model's (rest)
    assert notices.events == [("thruster_states_missing", None)]
    predicted = c.allocator.actual.actual.copy()  # where the model puts the thrusters at 10 ms
    measured = predicted.copy()
    measured[0, 1] += 1.0  # the plant says the tunnel pushes 1 N more (a late step, a slow drive)
    c.take_states(10_000_000, states_of(c, measured))
    c.take_clock(10_000_000)
    result, _, notices = c.answer(c.take_tau(TAU)[0], 10_000_000)
    assert notices.events == [("thruster_states_corrected", None)]
    # The plan starts from the measured state: what it delivers is within one step's reach of it.
    reach = np.array([t.dynamics.max_step_n(0.01) for t in c.vessel.thrusters])
    assert np.all(np.hypot(*(result.delivered - measured).T) <= reach + 1e-9)
    assert not np.allclose(predicted, measured)
    assert np.any(np.hypot(*(result.delivered - predicted).T) > reach)  # not reachable from the prediction
    # A state of another stamp is not this step's: the model again.
    c.take_states(10_000_000, states_of(c, measured))
    _, _, notices = c.answer(c.take_tau(TAU)[0], 20_000_000)
    assert notices.events == [("thruster_states_missing", None)]


def test_a_measurement_equal_to_the_prediction_changes_nothing_and_ideal_thrusters_need_none():
    c = loop(actuator_dynamics=True)
    c.answer(c.take_tau(TAU)[0], 0)
    c.take_states(10_000_000, states_of(c, c.allocator.actual.actual))
    _, _, notices = c.answer(c.take_tau(TAU)[0], 10_000_000)
    assert notices.events == []
    ideal = loop()
    ideal.take_states(0, states_of(ideal, np.ones((3, 2))))
    _, _, notices = ideal.answer(ideal.take_tau(TAU)[0], 0)
    assert notices.events == []


def test_a_thruster_taken_out_keeps_its_zero_whatever_the_plant_measures():
    c = loop(actuator_dynamics=True, thruster_events="0 tunnel failed")
    c.answer(c.take_tau(TAU)[0], 0)
    stuck = c.allocator.actual.actual.copy()
    stuck[0] = [0.0, 0.8]  # the failed tunnel still pushes (stuck at a force)
    c.take_states(10_000_000, states_of(c, stuck))
    result, _, _ = c.answer(c.take_tau(TAU)[0], 10_000_000)
    assert np.array_equal(result.delivered[0], [0.0, 0.0])


@pytest.mark.parametrize(
    "states, why",
    [
        (lambda c: states_of(c, np.zeros((3, 2)))[:2], "2 thrusters, expected 3"),
        (lambda c: [("bow", 0.0, 0.0, 0), *states_of(c, np.zeros((3, 2)))[1:]], "unknown or repeated"),
        (lambda c: states_of(c, [[0.0, np.nan], [0.0, 0.0], [0.0, 0.0]]), "non-finite force"),
    ],
)
def test_a_malformed_state_is_refused_and_the_one_before_kept(states, why):
    c = loop(actuator_dynamics=True)
    c.take_states(0, states_of(c, np.zeros((3, 2))))
    with pytest.raises(RejectedInputError, match=why):
        c.take_states(10_000_000, states(c))
    assert c._measured[0] == 0


def test_the_delivery_check_sees_every_step_and_alarms_on_a_gap_that_lasts():
    c = loop(delivery_gap_min_steps=3)
    notices = []
    for k in range(6):
        result, _, _ = c.answer(c.take_tau(TAU)[0], k * 10_000_000)
        notices.append(c.take_applied(k * 10_000_000, result.tau_achieved + np.array([0.0, 0.2, 0.0]))[1])
    assert [n.errors != [] for n in notices] == [False, False, False, True, False, False]
    assert c.delivery.alarm.startswith("plan not delivered since t = 0.000 s")
    result, _, _ = c.answer(c.take_tau(TAU)[0], 60_000_000)
    assert c.take_applied(60_000_000, result.tau_achieved)[1].infos  # delivered again
    assert c.delivery.alarm is None


def test_the_loop_measures_the_cpu_time_of_each_answer_and_the_core_does_not():
    c = loop()
    result, _, _ = c.answer(c.take_tau(TAU)[0], 0)
    assert result.solve_cpu_us > 0.0  # the thread's CPU clock around the allocation (real time's figure)
    assert c.allocator.allocate(TAU).solve_cpu_us == 0.0  # the core alone: no system call per step
