"""Announced thruster states: the allocator stops using a failed thruster, scales a derated one."""

import numpy as np
import pytest

from marine_common.thruster_health import attainable_box
from marine_common.vessel import load_vessel_file
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.qp.problem import paper_weights
from thrust_allocator.supervision.capacity import CapacitySchedule, unattainable_part


@pytest.mark.parametrize("solver", ["daqp", "osqp"])
def test_failed_thruster_gets_zero_and_the_others_take_over(solver):
    vessel = load_vessel_file("")
    schedule = CapacitySchedule(vessel, "10 tunnel failed; 20 tunnel ok")
    tau = np.array([0.2, 0.3, 0.1])
    whole = ThrustAllocator(vessel, paper_weights(len(vessel.thrusters)), solver).allocate(tau)
    assert abs(whole.u[0, 1]) > 0.01  # the tunnel takes part
    assert schedule.apply_due(5.0) == [] and not schedule.degraded
    assert [e.action for e in schedule.apply_due(10.0)] == ["failed"] and schedule.degraded
    failed = ThrustAllocator(schedule.vessel(), paper_weights(len(vessel.thrusters)), solver).allocate(tau)
    np.testing.assert_allclose(failed.u[0], [0.0, 0.0], atol=1e-6)
    assert np.linalg.norm(failed.u[1:] - whole.u[1:]) > 0.01
    assert failed.max_violation_n < 1e-6
    schedule.apply_due(20.0)
    assert not schedule.degraded and schedule.vessel() == vessel


def test_derated_thruster_is_scaled_and_bad_events_refused():
    vessel = load_vessel_file("")
    schedule = CapacitySchedule(vessel, "0 main_port derated 0.5")
    schedule.apply_due(0.0)
    assert schedule.factors == {"main_port": 0.5}
    lower, upper = attainable_box(schedule.vessel())
    w_lower, w_upper = attainable_box(vessel)
    assert upper[0] < w_upper[0] and lower[0] > w_lower[0]
    for text, why in [
        ("0 main_port derated 1", r"\(0, 1\)"),
        ("0 main_port derated 0", r"\(0, 1\)"),
        ("0 x failed", "unknown"),
    ]:
        with pytest.raises(ValueError, match=why):
            CapacitySchedule(vessel, text)


def test_unattainable_part_is_zero_inside_and_the_distance_outside():
    vessel = load_vessel_file("")
    _, upper = attainable_box(vessel)
    gaps = unattainable_part(vessel, np.array([[0.5, 0.2, 0.1], [upper[0] + 3.0, 0.0, 0.0]]))
    assert gaps[0] < 1e-6
    # Beyond the surge bound by 3 N with sway and yaw free: the gap is the 3 N surge excess.
    assert gaps[1] == pytest.approx(3.0, abs=1e-3)


def test_a_service_call_is_checked_and_says_what_is_wrong():
    schedule = CapacitySchedule(load_vessel_file(""))
    with pytest.raises(ValueError, match=r"^unknown thruster 'bow' \(tunnel, main_port, main_starboard\)$"):
        schedule.set_state("bow", "failed")
    with pytest.raises(ValueError, match=r"^state must be one of failed, derated, ok, got 'broken'$"):
        schedule.set_state("tunnel", "broken")
    with pytest.raises(ValueError):
        schedule.set_state("tunnel", "derated")  # a derating needs its factor in (0, 1]
    assert not schedule.factors
    schedule.set_state("tunnel", "ok")  # ok for a whole thruster: nothing to undo
    assert not schedule.factors and not schedule.degraded


def test_unattainable_part_solves_with_the_solver_it_is_given():
    vessel = load_vessel_file("")
    outside = np.array([[attainable_box(vessel)[1][0] + 3.0, 0.0, 0.0]])
    assert unattainable_part(vessel, outside, "daqp")[0] > 1.0
    assert unattainable_part(vessel, outside, "pinv")[0] < 1e-9  # no regions: every tau is met
