"""The limit-caused shortfall B U - B U_free (qp_problem docstring) against an independent reference."""

import numpy as np
import pytest

from marine_common.thrust_regions import SegmentRegion
from marine_common.vessel import default_vessel_path, load_vessel
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.qp.problem import Combination, QpForm, combinations, paper_weights
from thrust_allocator.status import STATUS_OPTIMAL
from thrust_allocator.testing.reference_qp import solve_reference

VESSEL = load_vessel(default_vessel_path())
WEIGHTS = paper_weights(len(VESSEL.thrusters))
B = VESSEL.configuration_matrix
# Demands from well inside the limits to well beyond them (the thrusters give up to about 16 N of surge).
TAUS = np.random.default_rng(20261214).uniform([-20.0, -12.0, -6.0], [20.0, 12.0, 6.0], size=(300, 3))


@pytest.mark.parametrize("solver", ["osqp", "daqp"])
def test_an_easily_attainable_tau_has_slack_but_no_shortfall(solver):
    allocator = ThrustAllocator(VESSEL, solver=solver)
    result = allocator.allocate(np.array([10.0, 3.0, 1.0]))
    assert result.status == STATUS_OPTIMAL
    assert np.abs(result.slack).max() > 1e-2  # the finite weight Q leaves about 0.5 % of tau ...
    assert np.array_equal(result.limit_shortfall, np.zeros(3))  # ... which is no saturation


@pytest.mark.parametrize("solver, atol", [("osqp", 1e-4), ("daqp", 1e-7)])
def test_shortfall_matches_the_relaxed_reference(solver, atol):
    allocator = ThrustAllocator(VESSEL, solver=solver)
    binding = free = 0
    for tau in TAUS:
        result = allocator.allocate(tau)
        assert result.status == STATUS_OPTIMAL, result.status_text
        _, _, u_free = solve_reference(
            VESSEL, tau, WEIGHTS.p_diag, WEIGHTS.q_diag, WEIGHTS.beta, limits=False, pieces=result.pieces
        )
        expected = result.tau_achieved - B @ u_free
        np.testing.assert_allclose(result.limit_shortfall, expected, atol=atol, rtol=0)
        if np.any(result.limit_shortfall != 0.0):
            binding += 1
        else:
            free += 1
            assert np.abs(expected).max() <= atol  # zero exactly where the reference finds none
    print(f"\n{solver}: {binding} taus with a binding limit, {free} without")
    assert binding >= 50 and free >= 50  # both cases are exercised


def test_a_bound_through_the_origin_is_shape_not_a_limit():
    for combination in combinations(VESSEL):
        form = QpForm(B, combination, WEIGHTS)
        # Zero thrust sits on every bound through the origin (a reverse segment's end, a sector's
        # apex sides), and on no thrust limit.
        assert not form.limits_binding(np.zeros(form.n_u), 1e-6), combination.number
        # Full thrust of the first thruster along its piece reaches a limit.
        region = combination.regions[0]
        point = region.corners()[1]  # a segment's t_max end, a sector's first arc vertex
        u = np.zeros(form.n_u)
        u[:2] = point
        assert form.limits_binding(u, 1e-6), combination.number


def test_the_relaxed_form_keeps_the_shape():
    # Without the limits the tunnel thruster still pushes only sideways and a reverse segment only
    # backwards: the relaxed optimum is not the pseudo-inverse.
    allocator = ThrustAllocator(VESSEL, solver="daqp")
    result = allocator.allocate(np.array([60.0, 0.0, 0.0]))
    assert result.limit_shortfall[0] < -20.0  # most of what is beyond about 16 N of surge
    form = QpForm(B, allocator.combinations[result.combination - 1], WEIGHTS, limits=False)
    assert not np.any(np.isfinite(form.upper[form.upper_limits]))
    assert np.array_equal(form.lower[form.equality], form.upper[form.equality])  # the structure rows stay


def test_a_single_thrust_limit_is_seen():
    # One propeller left, in reverse (its segment's one limit is at -2 N), the others failed (one
    # point each, no limit): a form with exactly one limit row.
    reverse = SegmentRegion("reverse", 0.0, -2.0, 0.0)
    failed = SegmentRegion("failed", 0.0, 0.0, 0.0)
    form = QpForm(B, Combination(0, (0, 0, 0), (failed, reverse, failed)), WEIGHTS)
    assert form.limit_rows == 1
    u = np.zeros(form.n_u)
    assert not form.limits_binding(u, 1e-6)
    u[2:4] = -2.0 * reverse.direction
    assert form.limits_binding(u, 1e-6)
