"""The hull model against numbers worked out by hand from paper section 4.1 (not from the code).

The states mix signs of u, v and r, so that every |.| of D(nu) matters. Worked example, nu =
(0.3, -0.2, 0.1): d11 = 0.7225 + 1.3274 * 0.3 + 5.8664 * 0.09 = 1.648696; d22 = 0.8612 +
36.2823 * 0.2 + 8.05 * 0.1 = 8.92266; C13 = -24.661 * (-0.2) - 1.095 * 0.1 = 4.8227.
"""

import numpy as np
import pytest

from marine_common.vessel import default_vessel_path, load_vessel
from marine_sim.dynamics import HullModel
from marine_sim.integrator import rk4_step

HULL = HullModel(load_vessel(default_vessel_path()).rigid_body)

# nu: (D(nu), C(nu)), entries from the section 4.1 formulas evaluated by hand.
BY_HAND = {
    (0.3, -0.2, 0.1): (
        [[1.648696, 0, 0], [0, 8.92266, 0.4061], [0, -1.12694, 1.959]],
        [[0, 0, 4.8227], [0, 0, 7.74], [-4.8227, -7.74, 0]],
    ),
    (-0.4, 0.15, -0.25): (
        [[2.192084, 0, 0], [0, 8.316045, 0.88135], [0, -0.894255, 2.0755]],
        [[0, 0, -3.4254], [0, 0, -10.32], [3.4254, 10.32, 0]],
    ),
    (-0.1, -0.05, -0.3): (
        [[0.913904, 0, 0], [0, 5.090315, 0.96935], [0, -0.396385, 2.121]],
        [[0, 0, 1.56155], [0, 0, -2.58], [-1.56155, 2.58, 0]],
    ),
}
TAU, DELTA = np.array([2.0, -1.0, 0.5]), np.array([0.3, 0.1, -0.2])
# nu_dot = M^-1 (tau - Delta - C nu - D nu) with M^-1 = [[1/25.8, 0, 0], [0, 2.76, -1.095] / 66.865335,
# [0, -1.095, 24.661] / 66.865335] (det of the sway-yaw block: 24.661 * 2.76 - 1.095^2 = 66.865335).
NU_DOT = {
    (0.3, -0.2, 0.1): [0.028027953488, -0.008276364278, 0.067603122784],
    (-0.4, 0.15, -0.25): [0.066685410853, -0.213538537401, 0.510506503063],
}


@pytest.mark.parametrize("nu", BY_HAND)
def test_damping_and_coriolis(nu):
    d, c = BY_HAND[nu]
    np.testing.assert_allclose(HULL.damping(np.array(nu)), d, rtol=0, atol=1e-12)
    np.testing.assert_allclose(HULL.coriolis(np.array(nu)), c, rtol=0, atol=1e-12)


def test_kinetic_energy():
    # 0.5 nu^T M nu at nu = (0.3, -0.2, 0.1): 0.5 (25.8 * 0.09 + 24.661 * 0.04 + 2 * 1.095 * (-0.02) + 2.76 * 0.01)
    assert HULL.kinetic_energy([0.3, -0.2, 0.1]) == pytest.approx(0.5 * (2.322 + 0.98644 - 0.0438 + 0.0276), rel=1e-12)


def test_inverse_mass_matrix():
    inverse = np.array(HULL._m_inv)
    det = 24.661 * 2.76 - 1.095**2
    by_hand = [[1 / 25.8, 0, 0], [0, 2.76 / det, -1.095 / det], [0, -1.095 / det, 24.661 / det]]
    np.testing.assert_allclose(inverse, by_hand, rtol=1e-12)
    np.testing.assert_allclose(inverse[1], [0.0, 0.041276993527, -0.016376198519], atol=1e-12)


@pytest.mark.parametrize("nu", NU_DOT)
def test_acceleration(nu):
    np.testing.assert_allclose(HULL.acceleration(np.array(nu), TAU, DELTA), NU_DOT[nu], rtol=0, atol=1e-11)


def _paper_derivative(_t, s):
    """Eqs. (3)-(4) with the section 4.1 numbers typed in here, independent of HullModel."""
    x, y, psi, u, v, r = s
    m = np.array([[25.8, 0, 0], [0, 24.661, 1.095], [0, 1.095, 2.76]])
    c = np.array([[0, 0, -24.661 * v - 1.095 * r], [0, 0, 25.8 * u], [24.661 * v + 1.095 * r, -25.8 * u, 0]])
    d = np.array(
        [
            [0.7225 + 1.3274 * abs(u) + 5.8664 * u * u, 0, 0],
            [0, 0.8612 + 36.2823 * abs(v) + 8.05 * abs(r), -0.1079 + 0.845 * abs(v) + 3.45 * abs(r)],
            [0, -0.1052 - 5.0437 * abs(v) - 0.13 * abs(r), 1.9 - 0.08 * abs(v) + 0.75 * abs(r)],
        ]
    )
    nu = np.array([u, v, r])
    nu_dot = np.linalg.solve(m, TAU - DELTA - c @ nu - d @ nu)
    return np.array([np.cos(psi) * u - np.sin(psi) * v, np.sin(psi) * u + np.cos(psi) * v, r, *nu_dot])


def test_one_rk4_step_by_hand():
    s0, dt = np.array([1.0, -2.0, 2.5, -0.4, 0.15, -0.25]), 0.1
    k1 = _paper_derivative(0, s0)
    k2 = _paper_derivative(0, s0 + dt / 2 * k1)
    k3 = _paper_derivative(0, s0 + dt / 2 * k2)
    k4 = _paper_derivative(0, s0 + dt * k3)
    expected = s0 + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    got = rk4_step(lambda t, s: HULL.derivative(s, TAU, DELTA), 0.0, s0, dt)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-13)
    # The step moved the state (so a test that always matched would fail here).
    assert np.abs(got - s0).max() > 0.01


def test_a_coupled_mass_matrix_is_inverted_whole():
    # Cybership II has no surge-sway or surge-yaw coupling (zeros in M^-1); a vessel file may.
    from dataclasses import replace

    rigid = load_vessel(default_vessel_path()).rigid_body
    m = np.array([[25.8, 0.5, 0.3], [0.5, 24.661, 1.095], [0.3, 1.095, 2.76]])
    hull = HullModel(replace(rigid, mass_matrix=m))
    for nu in BY_HAND:
        n = np.array(nu)
        rhs = TAU - DELTA - hull.coriolis(n) @ n - hull.damping(n) @ n
        np.testing.assert_allclose(hull.acceleration(n, TAU, DELTA), np.linalg.solve(m, rhs), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize(
    "psi, current_in_body",
    [
        # A current of 0.1 m/s north and 0.2 m/s east seen from the hull, J(psi)^T [v_c, 0]:
        (np.pi / 2, (0.2, -0.1)),  # heading east: ahead is east, starboard is south
        (np.pi, (-0.1, -0.2)),  # heading south: ahead is south, starboard is west
    ],
)
def test_the_current_enters_through_the_relative_velocity(psi, current_in_body):
    # nu = nu_r + the current in the body frame, with nu_r a state worked by hand above: C and D of
    # nu_r, so nu_dot is that state's, while the pose moves with nu itself (eq. (4)).
    nu_r = (0.3, -0.2, 0.1)
    nu = np.add(nu_r, (*current_in_body, 0.0))
    s = np.array([0.0, 0.0, psi, *nu])
    out = HULL.derivative(s, TAU, DELTA, current_ned=(0.1, 0.2))
    np.testing.assert_allclose(out[3:], NU_DOT[nu_r], rtol=0, atol=1e-11)
    c, si = np.cos(psi), np.sin(psi)
    np.testing.assert_allclose(out[:3], [c * nu[0] - si * nu[1], si * nu[0] + c * nu[1], 0.1], atol=1e-15)


def test_a_derivative_of_the_wrong_length_is_an_error():
    # Every stage pairs the state with a derivative of its own length; a shorter one must not
    # silently drop state entries.
    s0 = [0.0, 0.0, 0.0, 0.1, 0.0, 0.0]
    for bad_stage in range(4):
        calls = []

        def f(t, s, bad_stage=bad_stage, calls=calls):
            calls.append(t)
            out = list(HULL.derivative_values(s, TAU, DELTA))
            return out[:5] if len(calls) == bad_stage + 1 else out

        with pytest.raises(ValueError):
            rk4_step(f, 0.0, s0, 0.01)
