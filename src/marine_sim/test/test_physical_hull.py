"""The physical Cybership II hull against the paper's: the two published differences, and the turn
they make (figures of independent implementations: Skjetne et al. 2005's values)."""

import numpy as np
import pytest

from marine_common.vessel import load_vessel, vessel_path
from marine_sim.dynamics import HullModel

TAU = (1.0, 0.5, 0.3)  # N, N, Nm, from rest


def after_20_s(name: str) -> np.ndarray:
    """nu = [u, v, r] (m/s, m/s, rad/s) after 20 s of TAU from rest (RK4 at 0.01 s, no Delta)."""
    hull = HullModel(load_vessel(vessel_path(name)).rigid_body)
    s, dt, still = np.zeros(6), 0.01, (0.0, 0.0, 0.0)

    def f(x: np.ndarray) -> np.ndarray:
        return np.array(hull.derivative_values(x, TAU, still))

    for _ in range(2000):
        k1 = f(s)
        k2 = f(s + dt / 2 * k1)
        k3 = f(s + dt / 2 * k2)
        k4 = f(s + dt * k3)
        s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return s[3:]


def test_the_physical_hull_differs_from_the_papers_in_m22_and_d22_only():
    paper = load_vessel(vessel_path("cybership2"))
    physical = load_vessel(vessel_path("cybership2_skjetne"))
    assert physical.scale == paper.scale == 70.0
    assert physical.thruster_names == paper.thruster_names
    m_p, m_s = paper.rigid_body.mass_matrix, physical.rigid_body.mass_matrix
    assert m_p[1, 1] == pytest.approx(23.8 + 0.8612, abs=5e-4) and m_s[1, 1] == pytest.approx(23.8 + 10.0)
    assert physical.rigid_body.d22[2] == pytest.approx(paper.rigid_body.d22[2] / 10.0)
    off = np.ones((3, 3), dtype=bool)
    off[1, 1] = False
    np.testing.assert_allclose(m_s[off], m_p[off], atol=5e-4)  # 1.0948 against the paper's 1.095
    for name in ("d11", "d23", "d32", "d33"):
        np.testing.assert_array_equal(getattr(physical.rigid_body, name), getattr(paper.rigid_body, name))


def test_the_physical_hull_turns_as_the_model_ship_does():
    """From rest under [1 N, 0.5 N, 0.3 Nm]: 0.189 rad/s after 20 s with the 2005 values, against
    0.093 rad/s with the paper's m22 (the Munk moment (m11 - m22) u v changes sign)."""
    assert after_20_s("cybership2_skjetne")[2] == pytest.approx(0.189, abs=5e-4)
    assert after_20_s("cybership2")[2] == pytest.approx(0.093, abs=5e-4)
