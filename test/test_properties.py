"""Properties that are the specification, checked on inputs hypothesis draws (seeded, reproducible)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from marine_common.polar import polar_setpoint
from marine_common.thruster_geometry import paper_angle_to_direction
from marine_common.vessel import default_vessel_path, load_vessel
from marine_sim.disturbance import NoDisturbance
from marine_sim.plant import Plant
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.qp.problem import paper_weights
from thrust_allocator.status import STATUS_OPTIMAL
from thrust_allocator.testing.reference_qp import solve_reference

VESSEL = load_vessel(default_vessel_path())
WEIGHTS = paper_weights(len(VESSEL.thrusters))
# Relative cost gap allowed against the exact reference: DAQP solves the active set exactly; OSQP
# (ADMM to eps 1e-4, polished) was measured up to 6e-4 on demands far beyond the thrust limits,
# where the cost is dominated by a slack of tens of newtons.
COST_GAP = {"osqp": 1e-3, "daqp": 1e-8}
PROFILE = settings(max_examples=120, deadline=None, derandomize=True)


def finite(bound: float) -> st.SearchStrategy[float]:
    return st.floats(-bound, bound, allow_nan=False, allow_infinity=False)


taus = st.tuples(finite(40.0), finite(30.0), finite(15.0)).map(np.array)
points = st.tuples(finite(20.0), finite(20.0)).map(np.array)


@PROFILE
@given(tau=taus, solver=st.sampled_from(["osqp", "daqp"]))
def test_any_tau_gives_setpoints_in_their_regions_at_the_cheapest_combination(tau, solver):
    result = ThrustAllocator(VESSEL, solver=solver).allocate(tau)  # fresh: no warm start from earlier draws
    assert result.status == STATUS_OPTIMAL, result.status_text
    for thruster, piece, u in zip(VESSEL.thrusters, result.pieces, result.u, strict=True):
        polar = polar_setpoint(thruster, piece, u)  # what is published
        published = polar.force_n * paper_angle_to_direction(polar.angle_deg)
        assert thruster.regions[piece].violation(published) <= 1e-6
    best_cost, _, _ = solve_reference(VESSEL, tau, WEIGHTS.p_diag, WEIGHTS.q_diag, WEIGHTS.beta)
    # No combination is cheaper than the one chosen (the solvers' tolerances aside).
    assert result.cost <= best_cost * (1 + COST_GAP[solver]) + 1e-9


@PROFILE
@given(u=points, thruster=st.sampled_from(range(len(VESSEL.thrusters))), piece=st.integers(0, 1))
def test_region_projection_is_idempotent_and_lands_inside(u, thruster, piece):
    regions = VESSEL.thrusters[thruster].regions
    region = regions[piece % len(regions)]
    once = region.project(u)
    assert region.violation(once) <= 1e-9
    np.testing.assert_allclose(region.project(once), once, atol=1e-12)
    if region.violation(u) == 0.0:
        np.testing.assert_array_equal(once, u)  # a point inside stays where it is


@PROFILE
@given(nu=st.tuples(finite(1.0), finite(0.5), finite(1.0)).map(np.array), psi=finite(3.2))
def test_the_unforced_plant_never_gains_energy(nu, psi):
    # No thrust, no disturbance: dE/dt = -nu^T D(nu) nu <= 0 (C(nu) is skew), so the kinetic
    # energy 0.5 nu^T M nu only decreases, step after step.
    plant = Plant(VESSEL, dt=0.01, eta0=np.array([0.0, 0.0, psi]), nu0=nu, disturbance=NoDisturbance())
    energy = [plant.hull.kinetic_energy(plant.nu)]
    for _ in range(50):
        plant.step(np.zeros(3))
        energy.append(plant.hull.kinetic_energy(plant.nu))
    assert np.all(np.diff(energy) <= 1e-12 * max(energy[0], 1e-12))
