"""The plant is the paper's model exactly (eqs. (3)-(6), section 4.1)."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from marine_common.frames import rotation
from marine_common.vessel import default_vessel_path, load_vessel
from marine_sim.disturbance import ConstantDisturbance, NoDisturbance, PaperDisturbance
from marine_sim.dynamics import HullModel
from marine_sim.plant import Plant, PlantDivergedError

VESSEL = load_vessel(default_vessel_path())


def test_matrices_are_section_4_1():
    hull = HullModel(VESSEL.rigid_body)
    u, v, r = 0.4, -0.1, 0.2
    c = hull.coriolis(np.array([u, v, r]))
    np.testing.assert_allclose(c[0, 2], -24.661 * v - 1.095 * r)
    np.testing.assert_allclose(c[1, 2], 25.8 * u)
    np.testing.assert_allclose(c[2, 0], 24.661 * v + 1.095 * r)
    np.testing.assert_allclose(c[2, 1], -25.8 * u)
    d = hull.damping(np.array([u, v, r]))
    np.testing.assert_allclose(d[0, 0], 0.7225 + 1.3274 * abs(u) + 5.8664 * u * u)
    np.testing.assert_allclose(d[1, 1], 0.8612 + 36.2823 * abs(v) + 8.05 * abs(r))
    np.testing.assert_allclose(d[1, 2], -0.1079 + 0.845 * abs(v) + 3.45 * abs(r))
    np.testing.assert_allclose(d[2, 1], -0.1052 - 5.0437 * abs(v) - 0.13 * abs(r))
    np.testing.assert_allclose(d[2, 2], 1.9 - 0.08 * abs(v) + 0.75 * abs(r))
    delta = PaperDisturbance()(7.0)
    t = 7.0
    assert delta[0] == pytest.approx(0.2 + 0.1 * math.sin(0.2 * t) + 0.3 * math.sin(0.4 * t) + 0.3 * math.cos(0.2 * t))
    assert delta[1] == pytest.approx(0.2 + 0.1 * math.sin(0.2 * t) + 0.2 * math.sin(0.1 * t) - 0.1 * math.cos(0.4 * t))
    assert delta[2] == pytest.approx(0.2 + 0.1 * math.sin(0.2 * t) - 0.3 * math.sin(0.4 * t) - 0.5 * math.cos(0.1 * t))


def test_acceleration_solves_eq3():
    hull = HullModel(VESSEL.rigid_body)
    nu, tau, delta = np.array([0.3, 0.05, -0.1]), np.array([2.0, -1.0, 0.4]), np.array([0.2, 0.1, -0.3])
    nu_dot = hull.acceleration(nu, tau, delta)
    residual = hull.mass_matrix @ nu_dot + hull.coriolis(nu) @ nu + hull.damping(nu) @ nu + delta - tau
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)


def test_earth_frame_form_eq6_and_true_f():
    """M_eta eta_ddot + (C_eta + D_eta) eta_dot + Delta_eta = J tau; true_f is eq. (15) at eta_c = eta."""
    hull = HullModel(VESSEL.rigid_body)
    psi, nu = 0.8, np.array([0.3, 0.05, -0.1])
    tau, delta = np.array([2.0, -1.0, 0.4]), np.array([0.2, 0.1, -0.3])
    j = rotation(psi)
    r = nu[2]
    j_dot = r * np.array([[-math.sin(psi), -math.cos(psi), 0], [math.cos(psi), -math.sin(psi), 0], [0, 0, 0]])
    eta_dot = j @ nu
    eta_ddot = j_dot @ nu + j @ hull.acceleration(nu, tau, delta)
    f = hull.true_f(eta_dot, eta_ddot, psi, r, nu, delta)
    np.testing.assert_allclose(f, j @ tau, atol=1e-12)


@pytest.mark.parametrize(
    "nu0",
    [(1.0, 0.0, 0.0), (0.0, 0.5, 0.0), (0.0, 0.0, 1.0), (0.8, -0.4, 0.6), (-0.5, 0.3, -0.8), (0.2, 0.2, 0.2)],
)
def test_kinetic_energy_never_increases_unforced(nu0):
    plant = Plant(VESSEL, dt=0.01, eta0=(0, 0, 0), nu0=nu0, disturbance=NoDisturbance())
    energy = [plant.hull.kinetic_energy(plant.nu)]
    for _ in range(3000):
        plant.step(np.zeros(3))
        energy.append(plant.hull.kinetic_energy(plant.nu))
    energy = np.array(energy)
    assert np.all(np.diff(energy) <= 1e-15)
    assert energy[-1] < 0.5 * energy[0]  # and it does dissipate


def _run(dt: float, t_end: float = 10.0) -> np.ndarray:
    plant = Plant(VESSEL, dt=dt, eta0=(0.0, 0.0, 0.3), nu0=(0.5, -0.2, 0.3), disturbance=PaperDisturbance())
    for _ in range(round(t_end / dt)):
        plant.step(np.array([3.0, 1.0, 0.5]))
    return plant.state.copy()


def test_rk4_is_fourth_order():
    reference = _run(0.0005)
    errors = [np.linalg.norm(_run(dt) - reference) for dt in (0.1, 0.05, 0.025)]
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert all(13.0 < ratio < 19.0 for ratio in ratios), ratios


@pytest.mark.parametrize("surge_force", [0.5, 2.0, 6.0])
def test_steady_surge_speed(surge_force):
    delta_x = 0.3
    plant = Plant(VESSEL, dt=0.05, eta0=(0, 0, 0), disturbance=ConstantDisturbance([delta_x, 0.0, 0.0]))
    for _ in range(8000):  # 400 s: the slowest surge time constant is about 25 s
        plant.step(np.array([surge_force, 0.0, 0.0]))
    c = VESSEL.rigid_body.d11
    expected = brentq(lambda u: (c[0] + c[1] * abs(u) + c[2] * u * u) * u + delta_x - surge_force, -5, 5)
    assert plant.nu[0] == pytest.approx(expected, rel=1e-6)
    assert abs(plant.nu[1]) < 1e-12 and abs(plant.nu[2]) < 1e-12


def test_heading_is_continuous_and_time_exact():
    plant = Plant(VESSEL, dt=0.01, eta0=(0, 0, 3.0), disturbance=NoDisturbance())
    for _ in range(2000):
        plant.step(np.array([0.0, 0.0, 2.0]))
    assert plant.eta[2] > math.pi  # not wrapped
    assert plant.t_ns == 2000 * 10_000_000


def test_divergence_is_reported():
    plant = Plant(VESSEL, dt=0.01, disturbance=NoDisturbance())
    with pytest.raises(PlantDivergedError, match="diverged"):
        for _ in range(100):
            plant.step(np.array([1e12, 0.0, 0.0]))
