"""Allocation on 2000 seeded random tau against an independent solution of the same QP."""

import numpy as np
import pytest

from marine_common.thrust_regions import attainable_forces
from marine_common.vessel import default_vessel_path, load_vessel
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.qp.problem import AllocationWeights
from thrust_allocator.status import STATUS_OPTIMAL
from thrust_allocator.testing.reference_qp import solve_reference

VESSEL = load_vessel(default_vessel_path())
P, Q_PAPER, BETA = np.ones(6), np.array([100.0, 100.0, 1000.0]), 1.0
TAUS = np.random.default_rng(20261213).uniform([-8.0, -8.0, -3.0], [8.0, 8.0, 3.0], size=(2000, 3))


def _distance_to_region(result):
    return max(
        t.regions[p].violation(result.u[i])
        for i, (t, p) in enumerate(zip(VESSEL.thrusters, result.pieces, strict=True))
    )


@pytest.fixture(scope="module")
def reference_costs():
    return np.array([solve_reference(VESSEL, tau, P, Q_PAPER, BETA)[0] for tau in TAUS])


@pytest.mark.parametrize("solver", ["osqp", "daqp"])
def test_random_tau_inside_regions_and_optimal(solver, reference_costs):
    allocator = ThrustAllocator(VESSEL, AllocationWeights(P, Q_PAPER, BETA), solver)
    gaps, worst = [], 0.0
    for tau, ref in zip(TAUS, reference_costs, strict=True):
        result = allocator.allocate(tau)
        assert result.status == STATUS_OPTIMAL, result.status_text
        worst = max(worst, _distance_to_region(result))
        np.testing.assert_allclose(result.slack, result.tau_achieved - tau, atol=1e-12)
        gaps.append(abs(result.cost - ref) / max(abs(ref), 1e-9))
    print(f"\n{solver}: max region violation {worst:.2e} N, max relative cost gap {max(gaps):.2e}")
    assert worst <= 1e-6
    assert max(gaps) <= 1e-4


def _attainable_taus(count, seed=7):
    """tau = B U for U drawn inside the regions (random piece per thruster)."""
    rng = np.random.default_rng(seed)
    unions = [t.regions for t in VESSEL.thrusters]
    return np.array([VESSEL.configuration_matrix @ attainable_forces(unions, rng).reshape(-1) for _ in range(count)])


@pytest.mark.parametrize("solver", ["osqp", "daqp"])
def test_attainable_tau_is_met_with_a_large_slack_weight(solver):
    allocator = ThrustAllocator(VESSEL, AllocationWeights(P, np.full(3, 1e6), BETA), solver)
    worst = max(np.max(np.abs(allocator.allocate(tau).slack)) for tau in _attainable_taus(300))
    print(f"\n{solver}, Q = 1e6 I: max |B U - tau| = {worst:.2e}")
    assert worst <= 1e-4


def test_paper_weights_leave_a_slack_the_controller_sees():
    allocator = ThrustAllocator(VESSEL, AllocationWeights(P, Q_PAPER, BETA), "daqp")
    taus = _attainable_taus(300)
    ratios = np.array(
        [np.linalg.norm(allocator.allocate(t).slack) / np.linalg.norm(t) for t in taus if np.linalg.norm(t) > 0.5]
    )
    print(f"\npaper Q, attainable tau: |S| / |tau| median {np.median(ratios):.2%}, max {ratios.max():.2%}")
    assert np.all(ratios > 0.0)  # not zero: the optimality conditions trade force for slack
    assert 0.002 < np.median(ratios) < 0.02
