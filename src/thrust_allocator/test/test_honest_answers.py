"""No answer is called optimal without proof: a failed QP is solved again by the robust path, and
one that still fails makes the step suboptimal unless its bound rules it out. Failures are made
deterministic with stub solvers (solver_stubs.py), never left to an iterative solver's path."""

import numpy as np
import pytest
from solver_stubs import FailingQp, fail_combination, fail_everything

from marine_common.thrust_regions import attainable_forces
from marine_common.vessel import default_vessel_path, load_vessel
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.qp.problem import AllocationWeights
from thrust_allocator.status import (
    NOT_OPTIMAL,
    STATUS_FALLBACK_PREVIOUS,
    STATUS_FALLBACK_PROJECTED,
    STATUS_OPTIMAL,
    STATUS_SUBOPTIMAL,
)

VESSEL = load_vessel(default_vessel_path())
# The tau of a fresh-clone failure on another CPU (attainable, index 206 of the accuracy test's set),
# Q = 1e6 I: OSQP reached its iteration limit on the three combinations below there; the optimum is
# (0, 1, 1) with no slack, and (0, 0, 0) leaves |S| of about 5.7 N.
RNG = np.random.default_rng(7)  # the accuracy test's draws
TAU_206 = [
    VESSEL.configuration_matrix @ attainable_forces([t.regions for t in VESSEL.thrusters], RNG).reshape(-1)
    for _ in range(207)
][-1]
STRICT = AllocationWeights(np.ones(6), np.full(3, 1e6), 1.0)
FAILED_THERE = ((0, 0, 1), (0, 1, 1), (0, 1, 0))


def _exact(tau, weights=None):
    return ThrustAllocator(VESSEL, weights, "daqp", search="enumerate").allocate(tau)


@pytest.mark.parametrize("solver", ["osqp", "daqp"])
@pytest.mark.parametrize("search", ["bounded", "enumerate"])
def test_a_failed_combination_is_re_solved_by_the_robust_path(solver, search):
    allocator = ThrustAllocator(VESSEL, STRICT, solver, search=search)
    for pieces in FAILED_THERE:
        fail_combination(allocator, pieces, robust_too=False)
    result = allocator.allocate(TAU_206)
    exact = _exact(TAU_206, STRICT)
    assert result.status == STATUS_OPTIMAL, result.status_text
    assert result.robust_solves >= 3  # OSQP may fail on (0, 0, 0) as well: it is then re-solved too
    for pieces in FAILED_THERE:
        assert f"{pieces}: primary stub failure" in result.status_text.partition("re-solved by the robust path: ")[2]
    assert result.pieces == exact.pieces == (0, 1, 1)
    assert np.abs(result.slack).max() <= 1e-4
    assert abs(result.cost - exact.cost) <= 1e-9 * exact.cost


@pytest.mark.parametrize("search", ["bounded", "enumerate"])
def test_a_combination_that_fails_on_both_paths_makes_the_step_suboptimal(search):
    allocator = ThrustAllocator(VESSEL, STRICT, "osqp", search=search)
    for pieces in FAILED_THERE:
        fail_combination(allocator, pieces, robust_too=True)
    result = allocator.allocate(TAU_206)
    # The answer kept is the best solved, (0, 0, 0), with its large slack, and it says so.
    assert result.status == STATUS_SUBOPTIMAL and result.status in NOT_OPTIMAL
    assert result.pieces == (0, 0, 0) and np.linalg.norm(result.slack) > 5.0
    assert result.status_text.startswith("suboptimal: not solved and not ruled out ")
    for pieces in FAILED_THERE:
        assert f"{pieces}: primary stub failure, then stub: robust stub failure" in result.status_text
    assert result.max_violation_n <= 1e-9


def test_a_failure_the_search_does_not_need_leaves_the_answer_optimal():
    # Branch and bound searches below a failed relaxation: the root (every thruster relaxed to the
    # hull of its pieces) failing on both paths hides no combination.
    allocator = ThrustAllocator(VESSEL, STRICT, "daqp", search="branch_and_bound")
    root = allocator._search.solver_of((0, -1, -1))
    stub = allocator._search.solvers[(0, -1, -1)] = FailingQp(root.form, "primary stub failure")
    allocator._robust[stub] = FailingQp(root.form, "robust stub failure")
    result = allocator.allocate(TAU_206)
    assert result.status == STATUS_OPTIMAL, result.status_text
    assert "failed and not needed: (0, -1, -1): primary stub failure" in result.status_text
    assert result.pieces == _exact(TAU_206, STRICT).pieces


def test_a_failed_leaf_of_branch_and_bound_is_unproven():
    allocator = ThrustAllocator(VESSEL, STRICT, "daqp", search="branch_and_bound")
    for node in [(0, -1, -1), *((0, i, -1) for i in range(2)), *((0, -1, i) for i in range(2))]:
        solver = allocator._search.solver_of(node)  # the relaxations fail too: every leaf is solved
        allocator._search.solvers[node] = FailingQp(solver.form)
        allocator._robust[allocator._search.solvers[node]] = FailingQp(solver.form)
    for pieces in ((0, 0, 0), (0, 0, 1), (0, 1, 1)):  # the optimum (0, 1, 1) among them
        allocator._search.solver_of(pieces)
        fail_combination(allocator, pieces, robust_too=True)
    result = allocator.allocate(TAU_206)
    assert result.status == STATUS_SUBOPTIMAL and result.pieces == (0, 1, 0)  # the one leaf left
    assert "(0, 0, 1): primary stub failure" in result.status_text and "(0, -1, -1)" not in result.status_text


def test_every_combination_failing_on_both_paths_falls_back():
    allocator = ThrustAllocator(VESSEL, solver="osqp")
    fail_everything(allocator)
    first = allocator.allocate(np.array([2.0, 3.0, -1.0]))
    assert first.status == STATUS_FALLBACK_PROJECTED and first.max_violation_n <= 1e-9
    assert first.status_text.startswith("all combinations failed ((0, 0, 0): primary stub failure, then stub: ")
    second = allocator.allocate(np.array([1.0, 1.0, 0.0]))
    assert second.status == STATUS_FALLBACK_PREVIOUS
    np.testing.assert_array_equal(second.u, first.u)


def test_a_relaxed_qp_that_fails_is_re_solved_too():
    big = np.array([40.0, 0.0, 0.0])  # far beyond the limits: a limit binds, the relaxed QP is needed
    allocator = ThrustAllocator(VESSEL, solver="daqp")
    reference = allocator.allocate(big)
    number = reference.combination
    allocator._sets.relaxed[number - 1] = FailingQp(allocator._sets.relaxed[number - 1].form)
    again = allocator.allocate(big)
    np.testing.assert_allclose(again.limit_shortfall, reference.limit_shortfall, atol=1e-9)
    assert np.abs(again.limit_shortfall - again.slack).max() > 0.1  # not the whole slack: solved
