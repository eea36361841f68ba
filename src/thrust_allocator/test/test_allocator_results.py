"""What each path of the allocator reports: status words, counts, times, violations, shortfalls."""

import time

import numpy as np
import pytest
from solver_stubs import fail_combination, fail_everything

from marine_common.thrust_regions import nearest_piece
from marine_common.vessel import default_vessel_path, load_vessel
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.qp.problem import AllocationWeights
from thrust_allocator.status import (
    STATUS_FALLBACK_PREVIOUS,
    STATUS_FALLBACK_PROJECTED,
    STATUS_OPTIMAL,
    STATUS_REJECTED_INPUT,
    STATUS_UNCONSTRAINED,
)

VESSEL = load_vessel(default_vessel_path())
B = VESSEL.configuration_matrix


def test_an_optimal_step_reports_its_work():
    allocator = ThrustAllocator(VESSEL, solver="daqp")
    t0 = time.perf_counter()
    result = allocator.allocate(np.array([3.0, 1.0, -0.5]))
    wall_us = (time.perf_counter() - t0) * 1e6
    assert result.status == STATUS_OPTIMAL and result.status_text == "optimal"
    assert result.qp_solves == 4 and result.iterations >= 4
    assert 0.0 < result.solve_time_us <= wall_us
    assert result.pieces == VESSEL_PIECES[result.combination]
    assert np.isfinite(result.cost) and result.cost > 0.0


VESSEL_PIECES = {1: (0, 0, 0), 2: (0, 0, 1), 3: (0, 1, 0), 4: (0, 1, 1)}  # paper Table 3


def test_a_failed_combination_re_solved_is_named_in_an_optimal_step():
    allocator = ThrustAllocator(VESSEL, solver="osqp")
    fail_combination(allocator, (0, 1, 1), robust_too=False)
    result = allocator.allocate(np.array([3.0, 1.0, -0.5]))
    assert result.status == STATUS_OPTIMAL and result.robust_solves == 1
    assert result.status_text == "optimal; re-solved by the robust path: (0, 1, 1): primary stub failure"


def test_the_pinv_baseline_reports_how_far_outside_it_is():
    tau = np.array([0.0, 12.0, 0.0])
    result = ThrustAllocator(VESSEL, solver="pinv").allocate(tau)
    u = (np.linalg.pinv(B) @ tau).reshape(3, 2)
    np.testing.assert_allclose(result.u, u, atol=1e-12)
    nearest = [nearest_piece(t.regions, u[i]) for i, t in enumerate(VESSEL.thrusters)]
    assert result.pieces == tuple(n[0] for n in nearest)
    assert result.status == STATUS_UNCONSTRAINED and result.status_text == "pseudo-inverse, regions ignored"
    assert result.iterations == 0 and result.qp_solves == 0
    assert result.max_violation_n == pytest.approx(max(n[2] for n in nearest), rel=1e-12)
    clipped = np.array([n[1] for n in nearest])
    np.testing.assert_allclose(result.limit_shortfall, B @ (clipped - u).reshape(-1), atol=1e-12)
    assert np.abs(result.limit_shortfall).max() > 1.0 and np.isfinite(result.cost)


def test_the_pinv_baseline_repeats_its_previous_setpoints_on_a_rejected_input():
    # The same step sequence as every other mode: its answer becomes the previous setpoints.
    allocator = ThrustAllocator(VESSEL, solver="pinv")
    assert allocator.hold(np.zeros(3)).u.tolist() == [[0.0, 0.0]] * 3  # nothing sent yet: zero thrust
    sent = allocator.allocate(np.array([2.0, 1.0, 0.3]))
    held = allocator.hold(np.zeros(3))
    assert held.status == STATUS_REJECTED_INPUT and held.pieces == sent.pieces
    np.testing.assert_array_equal(held.u, sent.u)


def test_fallbacks_say_why_and_what_they_did():
    tau = np.array([2.0, 3.0, -1.0])
    allocator = ThrustAllocator(VESSEL, solver="osqp")
    fail_everything(allocator)
    first = allocator.allocate(tau)
    assert first.status == STATUS_FALLBACK_PROJECTED
    assert first.status_text.startswith("all combinations failed ((0, 0, 0): ")
    assert first.status_text.endswith("); least-squares solution projected into the regions")
    np.testing.assert_allclose(first.limit_shortfall, first.slack)  # nothing better is known
    second = allocator.allocate(np.array([1.0, 1.0, 0.0]))
    assert second.status == STATUS_FALLBACK_PREVIOUS and second.status_text.endswith("; previous setpoints reused")
    np.testing.assert_array_equal(second.u, first.u)
    assert second.iterations > 0


def test_a_rejected_input_repeats_the_previous_setpoints():
    allocator = ThrustAllocator(VESSEL, solver="daqp")
    empty = allocator.hold(np.zeros(3))
    assert np.array_equal(empty.u, np.zeros((3, 2))) and empty.pieces == (0, 0, 0)
    good = allocator.allocate(np.array([2.0, -1.0, 0.2]))
    held = allocator.hold(np.array([np.nan, 0.0, 0.0]))
    assert held.status == STATUS_REJECTED_INPUT and held.status_text == "input rejected; previous setpoints repeated"
    np.testing.assert_array_equal(held.u, good.u)
    assert held.pieces == good.pieces and held.iterations == 0 and held.max_violation_n <= 1e-9
    np.testing.assert_array_equal(held.limit_shortfall, np.zeros(3))
    held.u[0, 0] = 99.0  # a copy: the allocator's memory is not the caller's
    np.testing.assert_array_equal(allocator.hold(np.zeros(3)).u, good.u)


@pytest.mark.parametrize(
    "p, q, beta, message",
    [
        (np.ones(6), np.ones(2), 1.0, "^weights: P is a diagonal of 2h values, Q a diagonal of 3 values$"),
        (np.ones((2, 3)), np.ones(3), 1.0, "diagonal of 2h"),
        (np.ones(6), np.array([1.0, np.nan, 1.0]), 1.0, "^weights: non-finite value$"),
        (np.ones(6), np.ones(3), float("inf"), "non-finite"),
        (np.r_[np.ones(5), 0.0], np.ones(3), 1.0, "positive definite"),
        (np.ones(6), np.array([1.0, 0.0, 1.0]), 1.0, "positive definite"),
        (np.ones(6), np.ones(3), -0.1, "^weights: P and Q must be positive definite, beta >= 0$"),
    ],
)
def test_invalid_weights(p, q, beta, message):
    with pytest.raises(ValueError, match=message):
        AllocationWeights(p, q, beta)


def test_small_positive_weights_are_valid():
    w = AllocationWeights(np.full(6, 0.5), np.full(3, 0.5), 0.0)
    assert w.q_diag.tolist() == [0.5, 0.5, 0.5]


def test_weights_are_held_as_float_arrays():
    w = AllocationWeights([1, 2, 3, 4, 5, 6], [100, 100, 1000], 0)
    assert w.p_diag.dtype == float and w.q_diag.dtype == float and isinstance(w.beta, float)
    assert w.beta == 0.0  # beta = 0 is allowed
