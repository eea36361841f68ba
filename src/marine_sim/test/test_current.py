"""Ocean current: the hull sees the relative velocity; the Gauss-Markov current is seeded and stationary."""

import math

import numpy as np
import pytest

from marine_common.vessel import load_vessel_file
from marine_sim.current import ConstantCurrent, GaussMarkovCurrent, make_current
from marine_sim.disturbance import NoDisturbance
from marine_sim.dynamics import HullModel
from marine_sim.plant import Plant

HULL = HullModel(load_vessel_file("").rigid_body)
ZERO = (0.0, 0.0, 0.0)


def test_still_water_is_the_papers_model_bit_for_bit():
    state = np.array([1.0, -2.0, 0.7, 0.3, -0.1, 0.05])
    tau, delta = (0.5, -0.2, 0.1), (0.2, 0.1, -0.3)
    assert np.array_equal(HULL.derivative(state, tau, delta), HULL.derivative(state, tau, delta, (0.0, 0.0)))


def test_a_ship_drifting_with_the_water_feels_no_force():
    # nu = nu_c: nu_r = 0, so C(nu_r) nu_r = D(nu_r) nu_r = 0 and, without tau and Delta, nu_dot = 0.
    psi, current = 0.6, (0.04, -0.03)
    c, s = math.cos(psi), math.sin(psi)
    u, v = c * current[0] + s * current[1], -s * current[0] + c * current[1]
    d = HULL.derivative(np.array([0.0, 0.0, psi, u, v, 0.0]), ZERO, ZERO, current)
    np.testing.assert_allclose(d[3:], 0.0, atol=1e-15)
    np.testing.assert_allclose(d[:2], current, atol=1e-15)  # it moves with the water over ground


def test_a_ship_at_rest_is_pushed_along_the_current():
    # Heading north, water flowing north at 0.05 m/s: nu_r = (-0.05, 0, 0); the surge damping
    # d11(u_r) u_r = (X_u + X_|u|u |u_r| + X_uuu u_r^2) u_r pushes the ship forward.
    d = HULL.derivative(np.zeros(6), ZERO, ZERO, (0.05, 0.0))
    u_r = -0.05
    c = HULL._d11
    d11 = c[0] + c[1] * abs(u_r) + c[2] * u_r * u_r
    expected = -np.linalg.inv(HULL.mass_matrix) @ np.array([d11 * u_r, 0.0, 0.0])
    np.testing.assert_allclose(d[3:], expected, rtol=1e-12)
    assert d[3] > 0.0
    # Heading east in the same current: the push is to port in the body frame (negative sway).
    d_east = HULL.derivative(np.array([0.0, 0.0, math.pi / 2, 0.0, 0.0, 0.0]), ZERO, ZERO, (0.05, 0.0))
    assert d_east[4] < 0.0 and abs(d_east[3]) < 1e-12


def test_gauss_markov_current_is_repeatable_and_has_its_stated_spread():
    def speeds(seed: int) -> np.ndarray:
        current = GaussMarkovCurrent(0.05, 0.0, 0.005, 0.5, 10.0, seed)
        out = []
        for _ in range(40000):
            current.advance(0.05)
            out.append((current.speed_m_s, current.direction_rad))
        return np.array(out)

    a, b = speeds(1), speeds(1)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, speeds(2))
    # 2000 s of a 10 s correlation time: about 100 independent samples; mean and spread within 25 %.
    assert np.mean(a[:, 0]) == pytest.approx(0.05, abs=0.002)
    assert np.std(a[:, 0]) == pytest.approx(0.005, rel=0.25)
    assert np.std(a[:, 1]) == pytest.approx(0.5, rel=0.25)


def test_plant_in_a_constant_current_drifts_to_the_water_speed_and_bad_currents_are_refused():
    plant = Plant(
        load_vessel_file(""), eta0=np.zeros(3), disturbance=NoDisturbance(), current=ConstantCurrent(0.05, 0.0)
    )
    for _ in range(20000):  # 200 s with no thrust and no Delta: about 5.5 surge time constants M11 / X_u
        plant.command(np.zeros((3, 2)))
        plant.step(np.zeros(3))
    assert plant.nu[0] == pytest.approx(0.05, abs=5e-4)  # it drifts with the water
    for args in (("constant", -0.1), ("constant", float("nan")), ("tide", 0.1)):
        with pytest.raises(ValueError):
            make_current(*args)
    with pytest.raises(ValueError, match="time constant"):
        make_current("gauss_markov", 0.05, 0.0, 0.01, 0.1, 0.0)


def test_a_ramp_current_builds_linearly_from_its_start_to_its_final_speed():
    ramp = make_current("ramp", 0.06, math.pi / 2, ramp_start_s=10.0, ramp_duration_s=30.0)
    speeds = []
    for _ in range(5000):  # 50 s at 0.01 s
        speeds.append(ramp.velocity_ned())
        ramp.advance(0.01)
    north, east = np.array(speeds).T
    assert np.all(np.abs(north) < 1e-17)  # toward the east only
    assert np.all(east[:1001] == 0.0)  # still water to t = 10 s
    assert east[2500] == pytest.approx(0.06 * 15.0 / 30.0, rel=1e-9)  # t = 25 s: half way
    assert np.all(np.diff(east) >= 0.0) and east[4000] == pytest.approx(0.06) and east[-1] == pytest.approx(0.06)
    for start, duration in ((-1.0, 10.0), (0.0, 0.0), (0.0, math.inf)):
        with pytest.raises(ValueError, match="ramp"):
            make_current("ramp", 0.06, 0.0, ramp_start_s=start, ramp_duration_s=duration)
