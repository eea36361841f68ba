"""The dual bounds (dual_bounds.py) against the optima they bound, worked out by DAQP and by hand."""

import numpy as np
import pytest

from marine_common.vessel import default_vessel_path, load_vessel, vessel_path
from thrust_allocator.qp.dual_bounds import DualBounds
from thrust_allocator.qp.problem import AllocationWeights, QpForm, combinations, paper_weights
from thrust_allocator.qp.solvers import DaqpQp, OsqpQp


def forms_of(vessel):
    b = vessel.configuration_matrix
    return [QpForm(b, c, paper_weights(len(vessel.thrusters))) for c in combinations(vessel)]


@pytest.mark.parametrize("vessel", [load_vessel(default_vessel_path()), load_vessel(vessel_path("six_thrusters"))])
@pytest.mark.parametrize("solver", [DaqpQp, OsqpQp])
def test_a_bound_never_exceeds_the_optimum_and_is_tight_where_its_multipliers_come_from(vessel, solver):
    # Multipliers from either solver; the optima from DAQP (exact active set), since a point of OSQP
    # at eps 1e-4 may lie that much outside and cost less than the optimum. A solve that failed (OSQP
    # can, on some CPU's path) leaves no multipliers: no bound (-inf), never a false one.
    forms = forms_of(vessel)
    solvers = [solver(f) for f in forms]
    exact = [DaqpQp(f) for f in forms]
    rng = np.random.default_rng(11)
    for _ in range(30):
        source = rng.uniform([-8, -8, -3], [8, 8, 3])
        bounds = DualBounds(forms)
        solved = []
        for k, s in enumerate(solvers):
            sol = s.solve(source)
            solved.append(sol.ok)
            bounds.keep(k, sol.y)
        at_source = bounds.bounds(source)
        for tau in (source, *rng.uniform([-8, -8, -3], [8, 8, 3], size=(3, 3))):
            lower = bounds.bounds(tau)
            for k, s in enumerate(exact):
                z = s.solve(tau).z
                u, slack = z[: forms[k].n_u], vessel.configuration_matrix @ z[: forms[k].n_u] - tau
                optimum = forms[k].cost(u, slack)  # eq. (38) at DAQP's point
                assert lower[k] <= optimum * (1 + 1e-9) + 1e-9, (k, tau)
        for k, s in enumerate(exact):
            if not solved[k]:
                assert at_source[k] == -np.inf, k
                continue
            optimum = s.solve(source).objective
            tight = 1e-6 if solver is DaqpQp else 1e-2  # OSQP's multipliers are those of eps 1e-4
            assert at_source[k] == pytest.approx(optimum, rel=tight, abs=1e-6), k


def test_the_bound_is_affine_in_tau_by_hand():
    # One combination, one stored multiplier vector: d(tau) = a - y_tau . tau, so the bound at the
    # midpoint of two commands is the mean of the bounds at the two.
    vessel = load_vessel(default_vessel_path())
    forms = forms_of(vessel)
    bounds = DualBounds(forms)
    bounds.keep(0, DaqpQp(forms[0]).solve(np.array([1.0, 0.5, 0.2])).y)
    t1, t2 = np.array([2.0, -1.0, 0.3]), np.array([-0.5, 0.4, -0.1])
    assert bounds.bounds((t1 + t2) / 2)[0] == pytest.approx((bounds.bounds(t1)[0] + bounds.bounds(t2)[0]) / 2)
    assert np.all(np.isneginf(bounds.bounds(t1)[1:]))  # the others were never solved: no bound


def test_multipliers_of_the_wrong_sign_or_size_give_no_false_bound():
    vessel = load_vessel(default_vessel_path())
    forms = forms_of(vessel)
    tau = np.array([1.0, 0.5, 0.2])
    optimum = DaqpQp(forms[0]).solve(tau).objective
    rng = np.random.default_rng(5)
    bounds = DualBounds(forms)
    for _ in range(200):  # any y at all: made dual-feasible, it bounds from below
        bounds.keep(0, rng.normal(0.0, 3.0, forms[0].lower.size))
        assert bounds.bounds(tau)[0] <= optimum + 1e-9
    bounds.keep(0, np.zeros(3))  # a vector of the wrong size: the bound is dropped
    assert np.isneginf(bounds.bounds(tau)[0])
    bounds.keep(0, DaqpQp(forms[0]).solve(tau).y)
    bounds.keep(0, np.zeros(3))  # ... also when good multipliers wait to be worked out
    assert np.isneginf(bounds.bounds(tau)[0])
    # No box multiplier at all: no scaling makes the ubar coefficient zero, so no bound (beta > 0).
    bounds.keep(0, np.zeros(forms[0].lower.size))
    assert np.isneginf(bounds.bounds(tau)[0])
    bounds.keep(0, np.full(forms[0].lower.size, np.nan))
    assert np.isneginf(bounds.bounds(tau)[0])


def test_without_the_largest_force_term_the_bound_is_tight_too():
    # beta = 0: the ubar column has no cost, its box multipliers must all be zero (none are scaled).
    vessel = load_vessel(default_vessel_path())
    weights = AllocationWeights(np.ones(6), np.array([100.0, 100.0, 1000.0]), 0.0)
    forms = [QpForm(vessel.configuration_matrix, c, weights) for c in combinations(vessel)]
    tau = np.array([1.0, 0.5, 0.2])
    bounds = DualBounds(forms)
    for k, f in enumerate(forms):
        sol = DaqpQp(f).solve(tau)
        bounds.keep(k, sol.y)
        assert bounds.bounds(tau)[k] == pytest.approx(sol.objective, rel=1e-6, abs=1e-9), k


def test_working_out_one_combination_keeps_the_others_bounds():
    # Only the combinations solved since the last work-out change: a bound kept from an earlier
    # step stays as it was when another one is worked out.
    vessel = load_vessel(default_vessel_path())
    forms = forms_of(vessel)
    solvers = [DaqpQp(f) for f in forms]
    bounds = DualBounds(forms)
    tau, later = np.array([1.0, 0.5, 0.2]), np.array([2.0, -1.0, 0.3])
    for k, s in enumerate(solvers):
        bounds.keep(k, s.solve(tau).y)
    before = bounds.bounds(later).copy()
    bounds.keep(2, solvers[2].solve(later).y)  # the step's one solve
    after = bounds.bounds(later)
    np.testing.assert_array_equal(np.delete(after, 2), np.delete(before, 2))
    assert np.all(np.isfinite(after)) and after[2] >= before[2] - 1e-9  # from its own tau: tight
