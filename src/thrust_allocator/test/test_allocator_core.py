import numpy as np
import pytest

from marine_common.vessel import default_vessel_path, load_vessel
from thrust_allocator.allocator import (
    STATUS_FALLBACK_PREVIOUS,
    STATUS_FALLBACK_PROJECTED,
    STATUS_OPTIMAL,
    STATUS_UNCONSTRAINED,
    ThrustAllocator,
)
from thrust_allocator.polar import polar_setpoint
from thrust_allocator.qp_problem import AllocationWeights, QpForm, combinations, paper_weights
from thrust_allocator.solvers import OsqpSettings

VESSEL = load_vessel(default_vessel_path())


def test_table3_order():
    combos = combinations(VESSEL)
    assert [c.number for c in combos] == [1, 2, 3, 4]
    kinds = [tuple(r.kind for r in c.regions) for c in combos]
    assert kinds == [
        ("segment", "polygon", "polygon"),  # 1: line, sector, sector
        ("segment", "polygon", "segment"),  # 2: line, sector, line
        ("segment", "segment", "polygon"),  # 3: line, line, sector
        ("segment", "segment", "segment"),  # 4: line, line, line
    ]
    assert combos[1].modes == ("fixed", "forward", "reverse")


def test_standard_form_is_eq38():
    form = QpForm(VESSEL.configuration_matrix, combinations(VESSEL)[0], paper_weights(3))
    z = np.concatenate([np.arange(6) * 0.1, [0.1, -0.2, 0.3], [0.5]])
    u, s = z[:6], z[6:9]
    # 0.5 z' H z + g' z is the paper's objective U'PU + S'QS + beta ubar.
    objective = 0.5 * z @ form.hessian @ z + form.gradient @ z
    assert objective == pytest.approx(u @ u + s @ (np.array([100, 100, 1000]) * s) + 0.5)
    np.testing.assert_allclose(form.constraints[:3] @ z, VESSEL.configuration_matrix @ u - s)
    lower, upper = form.bounds(np.array([1.0, 2.0, 3.0]))
    np.testing.assert_allclose(lower[:3], [1, 2, 3])
    np.testing.assert_allclose(upper[:3], [1, 2, 3])
    assert form.equality[:3].all() and form.equality[3]  # the tunnel's zero-width row is an equality


def test_polar_output_hand_made():
    tunnel, propeller = VESSEL.thrusters[0], VESSEL.thrusters[1]
    p = polar_setpoint(tunnel, 0, np.array([0.0, -3.0]))
    assert (p.angle_deg, p.force_n, p.mode) == (90.0, -3.0, "fixed")
    ahead = polar_setpoint(propeller, 0, np.array([4.0, 0.0]))
    assert ahead.angle_deg == pytest.approx(180.0) and ahead.force_n == pytest.approx(4.0)
    # A force with a starboard component: from the stern direction counter-clockwise, less than 180 deg.
    turned = polar_setpoint(propeller, 0, np.array([4.0, 4.0 * np.tan(np.radians(30.0))]))
    assert turned.angle_deg == pytest.approx(150.0)
    reverse = polar_setpoint(propeller, 1, np.array([-2.5, 0.0]))
    assert (reverse.angle_deg, reverse.force_n, reverse.mode) == (0.0, pytest.approx(2.5), "reverse")
    assert polar_setpoint(propeller, 0, np.zeros(2)).angle_deg == pytest.approx(180.0)  # at rest: ahead


def test_cheapest_combination_wins_and_pure_surge_uses_forward_mode():
    allocator = ThrustAllocator(VESSEL, solver="daqp")
    forward = allocator.allocate(np.array([6.0, 0.0, 0.0]))
    assert forward.combination == 1 and forward.status == STATUS_OPTIMAL
    astern = allocator.allocate(np.array([-6.0, 0.0, 0.0]))
    assert astern.combination == 4
    np.testing.assert_allclose(astern.u[1], astern.u[2], atol=1e-6)  # symmetric


def test_switching_penalty_holds_the_combination():
    tau_a, tau_b = np.array([0.3, 0.0, 0.0]), np.array([-0.05, 0.0, 0.0])
    plain = ThrustAllocator(VESSEL, solver="daqp")
    sticky = ThrustAllocator(VESSEL, solver="daqp", switching_penalty=100.0)
    assert plain.allocate(tau_a).combination == sticky.allocate(tau_a).combination == 1
    assert plain.allocate(tau_b).combination != 1
    assert sticky.allocate(tau_b).combination == 1


def test_solver_failure_falls_back_inside_the_regions():
    tau = np.array([2.0, 3.0, -1.0])
    failing = ThrustAllocator(VESSEL, solver="osqp", osqp_settings=OsqpSettings(max_iter=1, polishing=False))
    first = failing.allocate(tau)
    assert first.status == STATUS_FALLBACK_PROJECTED and "projected" in first.status_text
    assert first.max_violation_n <= 1e-9
    good = ThrustAllocator(VESSEL, solver="osqp")
    good.allocate(tau)
    good._nodes = failing._nodes  # from now on every solve fails
    second = good.allocate(np.array([1.0, 1.0, 0.0]))
    assert second.status == STATUS_FALLBACK_PREVIOUS
    np.testing.assert_allclose(second.u, good.allocate(tau).u)


def test_pinv_ignores_regions():
    result = ThrustAllocator(VESSEL, solver="pinv").allocate(np.array([0.0, 12.0, 0.0]))
    assert result.status == STATUS_UNCONSTRAINED
    np.testing.assert_allclose(result.tau_achieved, [0.0, 12.0, 0.0], atol=1e-12)
    assert result.max_violation_n > 1.0


@pytest.mark.parametrize("kwargs", [{"solver": "cplex"}, {"switching_penalty": -1.0}])
def test_bad_configuration(kwargs):
    with pytest.raises(ValueError):
        ThrustAllocator(VESSEL, **kwargs)
    with pytest.raises(ValueError):
        AllocationWeights(np.ones(6), np.array([1.0, -1.0, 1.0]), 1.0)
