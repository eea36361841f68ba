"""The anti-windup state and the force box against numbers worked out by hand (anti_windup.py)."""

import math

import numpy as np
import pytest

from ship_controller.anti_windup import AntiWindupState, box_limit, limit_delta_tau

K_C, M_HAT = np.array([15.0, 15.0, 15.0]), np.array([25.0, 25.0, 2.8])


def test_box_limit_clips_each_component_to_its_own_limit():
    assert box_limit((20.0, -20.0, 3.0), np.array([16.0, 15.0, 8.0])) == (16.0, -15.0, 3.0)
    assert box_limit((-17.0, 14.0, -9.0), np.array([16.0, 15.0, 8.0])) == (-16.0, 14.0, -8.0)
    assert box_limit((16.0, -15.0, 8.0), np.array([16.0, 15.0, 8.0])) == (16.0, -15.0, 8.0)  # on the limit
    assert box_limit((1e6, -1e6, 5.0), None) == (1e6, -1e6, 5.0)


def test_delta_tau_is_the_box_cut_plus_the_limit_shortfall():
    limits = np.array([16.0, 15.0, 8.0])
    assert limit_delta_tau((20.0, -1.0, -9.0), limits, None) == (-4.0, 0.0, 1.0)
    assert limit_delta_tau((20.0, -1.0, -9.0), limits, np.array([-0.5, 0.25, 0.0])) == (-4.5, 0.25, 1.0)
    assert limit_delta_tau((2.0, 1.0, 0.5), None, np.zeros(3)) == (0.0, 0.0, 0.0)
    assert limit_delta_tau((2.0, 1.0, 0.5), None, np.array([0.0, 0.0, -0.25])) == (0.0, 0.0, -0.25)


def test_one_update_is_the_exact_solution_of_the_auxiliary_system():
    # m zeta_dot = -K_c zeta - J(psi) Delta, Delta held over dt: zeta(dt) = a zeta0 - (1 - a) J Delta / K_c,
    # a = exp(-K_c dt / m). psi = pi/2: J Delta = (-Delta_y, Delta_x, Delta_n).
    aw = AntiWindupState(K_C, M_HAT)
    aw.zeta = (0.02, -0.01, 0.005)
    dt, delta = 0.1, (-4.0, 2.0, 1.0)
    zeta = aw.update(dt, math.pi / 2, delta)
    a = [math.exp(-15.0 * dt / 25.0), math.exp(-15.0 * dt / 25.0), math.exp(-15.0 * dt / 2.8)]
    drive = (-2.0, -4.0, 1.0)
    expected = [a[i] * z - (1 - a[i]) * drive[i] / 15.0 for i, z in enumerate((0.02, -0.01, 0.005))]
    np.testing.assert_allclose(zeta, expected, rtol=0, atol=1e-15)
    np.testing.assert_allclose(aw.zeta, expected, rtol=0, atol=1e-15)
    assert aw.update(0.0, 0.0, (1.0, 1.0, 1.0)) == aw.zeta  # no time, no change
    aw.reset()
    assert aw.zeta == (0.0, 0.0, 0.0)


def test_without_drive_zeta_decays_at_k_c_over_m():
    aw = AntiWindupState(K_C, M_HAT)
    aw.zeta = (1.0, 1.0, 1.0)
    for _ in range(10):
        aw.update(0.1, 0.3, (0.0, 0.0, 0.0))
    np.testing.assert_allclose(aw.zeta, [math.exp(-0.6), math.exp(-0.6), math.exp(-15.0 / 2.8)], rtol=1e-12)


def test_a_non_finite_state_restarts_from_zero():
    aw = AntiWindupState(K_C, M_HAT)
    aw.update(0.1, 0.0, (float("inf"), 0.0, 0.0))
    assert aw.zeta == (0.0, 0.0, 0.0)


@pytest.mark.parametrize(
    "k_c, inertia, why",
    [
        ([15.0, 15.0], [25.0, 25.0, 2.8], "need 3 values each"),
        ([15.0] * 3, [25.0, 2.8], "need 3 values each"),
        ([15.0, 0.0, 15.0], [25.0, 25.0, 2.8], "must be positive"),
        ([15.0] * 3, [25.0, -1.0, 2.8], "must be positive"),
        ([15.0] * 3, [25.0, 0.0, 2.8], "must be positive"),
    ],
)
def test_invalid_gains_or_inertia(k_c, inertia, why):
    with pytest.raises(ValueError, match=f"^anti-windup: K_c and inertia {why}$"):
        AntiWindupState(np.array(k_c), np.array(inertia))


def test_small_positive_gains_and_inertia_are_accepted_and_a_new_state_is_at_rest():
    aw = AntiWindupState(np.array([0.5, 0.5, 0.5]), np.array([0.5, 0.5, 0.5]))
    assert aw.zeta == (0.0, 0.0, 0.0)


def test_the_shortfall_is_rotated_into_the_earth_frame():
    # J(psi) Delta at psi = 0.3, both of cos and sin non-zero: (c dx - s dy, s dx + c dy, dn).
    aw = AntiWindupState(K_C, M_HAT)
    dt, (dx, dy, dn), psi = 0.1, (-4.0, 2.0, 1.0), 0.3
    c, s = math.cos(psi), math.sin(psi)
    drive = (c * dx - s * dy, s * dx + c * dy, dn)
    a = [math.exp(-15.0 * dt / 25.0), math.exp(-15.0 * dt / 25.0), math.exp(-15.0 * dt / 2.8)]
    expected = [-(1 - a[i]) * drive[i] / 15.0 for i in range(3)]
    np.testing.assert_allclose(aw.update(dt, psi, (dx, dy, dn)), expected, rtol=1e-14, atol=0)


@pytest.mark.parametrize("bad", [0, 1, 2])
def test_any_one_non_finite_component_restarts_the_state(bad):
    aw = AntiWindupState(K_C, M_HAT)
    zeta = [0.01, -0.02, 0.03]
    zeta[bad] = float("nan")
    aw.zeta = tuple(zeta)
    assert aw.update(0.1, 0.0, (0.0, 0.0, 0.0)) == (0.0, 0.0, 0.0)


def test_a_large_finite_state_is_not_taken_for_a_non_finite_one():
    aw = AntiWindupState(K_C, M_HAT)
    aw.zeta = (1e308, 1e308, 0.0)  # finite, though their sum is not
    zeta = aw.update(0.1, 0.0, (0.0, 0.0, 0.0))
    assert zeta[0] == zeta[1] == pytest.approx(1e308 * math.exp(-15.0 * 0.1 / 25.0), rel=1e-12)


def test_the_law_owns_k_c_and_a_new_one_reaches_zeta_which_carries_on():
    from ship_controller.backstepping import BacksteppingGains, RbfnnBackstepping
    from ship_controller.rbf_network import RbfNetwork

    law = RbfnnBackstepping(RbfNetwork(1), BacksteppingGains(), M_HAT)
    law.anti_windup.zeta = (0.1, -0.2, 0.3)
    law.set_gains(BacksteppingGains(k_c=np.array([30.0, 30.0, 30.0])))
    assert law.anti_windup.zeta == (0.1, -0.2, 0.3)
    # With no drive zeta decays at the new K_c / m_hat.
    zeta = law.anti_windup.update(0.01, 0.0, (0.0, 0.0, 0.0))
    decayed = [z * math.exp(-30.0 / m * 0.01) for z, m in zip((0.1, -0.2, 0.3), M_HAT, strict=True)]
    assert zeta == pytest.approx(decayed, abs=1e-15)
    law.set_anti_windup(2.0 * M_HAT)  # a new inertia: zeta carries on too
    assert law.anti_windup.zeta == zeta
    law.set_anti_windup(None)
    assert law.anti_windup is None
    law.set_anti_windup(M_HAT)  # on again: from zero
    assert law.anti_windup.zeta == (0.0, 0.0, 0.0)
