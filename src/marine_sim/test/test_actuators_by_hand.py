"""Actuator dynamics and clipping against numbers worked out by hand (actuators.py)."""

import math

import numpy as np
import pytest

from marine_common.actuator_model import ThrusterDynamics, limit_turn
from marine_common.vessel import default_vessel_path, load_vessel
from marine_sim.actuators import ThrusterBank

VESSEL = load_vessel(default_vessel_path())  # tunnel (fixed), two propellers with rudders
FORWARD = np.array([[0.0, 1.0], [4.0, 0.0], [4.0, 0.0]])
TURNED = FORWARD.copy()  # the port propeller's 4 N at 30 deg of rudder
TURNED[1] = 4.0 * np.array([math.cos(math.radians(30.0)), math.sin(math.radians(30.0))])


def _turned_for_half_a_second(angle_rate_deg_per_s: float) -> np.ndarray:
    """The actual forces 0.5 s after the rudder command, from 4 N ahead, with that angle rate."""
    bank = ThrusterBank(VESSEL, ThrusterDynamics(angle_rate_deg_per_s=angle_rate_deg_per_s))
    bank.command(FORWARD)
    bank.advance(0.01)
    bank.command(TURNED)
    return bank.advance(0.5)


def test_first_order_lag_is_exact_over_one_step():
    bank = ThrusterBank(VESSEL, ThrusterDynamics(time_constant_s=0.5))
    bank.command(FORWARD)
    actual = bank.advance(0.1)
    np.testing.assert_allclose(actual, FORWARD * (1.0 - math.exp(-0.2)), rtol=1e-12)
    np.testing.assert_allclose(bank.generalized_force(), VESSEL.configuration_matrix @ actual.reshape(-1))


def test_force_rate_limit_bounds_the_change_of_each_force_vector():
    bank = ThrusterBank(VESSEL, ThrusterDynamics(force_rate_n_per_s=2.0))
    bank.command(FORWARD)
    actual = bank.advance(0.5)  # at most 1 N per thruster in 0.5 s
    np.testing.assert_allclose(actual, [[0.0, 1.0], [1.0, 0.0], [1.0, 0.0]], atol=1e-12)
    bank.advance(0.5)
    np.testing.assert_allclose(bank.actual[1:], [[2.0, 0.0], [2.0, 0.0]], atol=1e-12)
    bank.command(np.array([[0.0, 1.0], [2.5, 0.0], [2.5, 0.0]]))
    np.testing.assert_allclose(bank.advance(0.5)[1:], [[2.5, 0.0], [2.5, 0.0]], atol=1e-12)  # within the limit


def test_angle_ratelimit_turns_a_rudder_by_at_most_its_rate():
    # 4 N ahead, then 4 N at 30 deg of rudder: with 20 deg/s the force turns 10 deg in 0.5 s.
    actual = _turned_for_half_a_second(20.0)
    np.testing.assert_allclose(actual[1], 4.0 * np.array([math.cos(math.radians(10.0)), math.sin(math.radians(10.0))]))
    np.testing.assert_allclose(actual[0], [0.0, 1.0])  # the tunnel thruster does not turn: at once


def testlimit_turn_by_hand():
    a, b = np.array([2.0, 0.0]), np.array([0.0, -3.0])  # 90 deg clockwise, magnitudes above 1 N
    np.testing.assert_allclose(
        limit_turn(a, b, math.radians(30.0)), 3.0 * np.array([math.cos(-math.pi / 6), math.sin(-math.pi / 6)])
    )
    np.testing.assert_allclose(limit_turn(a, b, math.radians(90.0)), b)  # exactly the allowed turn
    # Across +/-180 deg the short way round: from 170 deg to -170 deg is a 20 deg turn.
    c = 2.0 * np.array([math.cos(math.radians(170.0)), math.sin(math.radians(170.0))])
    d = 2.0 * np.array([math.cos(math.radians(-170.0)), math.sin(math.radians(-170.0))])
    np.testing.assert_allclose(limit_turn(c, d, math.radians(10.0)), 2.0 * np.array([-1.0, 0.0]), atol=1e-12)
    small = np.array([5e-10, 0.0])
    np.testing.assert_array_equal(limit_turn(small, b, 0.1), b)  # no direction to keep from zero
    np.testing.assert_array_equal(limit_turn(a, np.array([0.0, 5e-10]), 0.1), [0.0, 5e-10])


def test_clipped_commands_accumulate_and_reset_keeps_the_count():
    bank = ThrusterBank(VESSEL)
    outside = FORWARD.copy()
    outside[0] = [0.5, 1.0]  # the tunnel thruster cannot push ahead
    assert bank.command(outside) == 1 and bank.command(outside) == 1
    assert bank.clipped_commands == 2
    np.testing.assert_allclose(bank.actual[0], [0.0, 1.0])  # projected onto its axis
    assert bank.command(FORWARD) == 0 and bank.clipped_commands == 2


@pytest.mark.parametrize("field", ["time_constant_s", "force_rate_n_per_s", "angle_rate_deg_per_s"])
def test_invalid_dynamics_name_the_field(field):
    with pytest.raises(ValueError, match=f"^actuator dynamics: {field} must be finite and >= 0, got -1.0$"):
        ThrusterDynamics(**{field: -1.0})


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.acos(float(a @ b) / float(np.linalg.norm(a) * np.linalg.norm(b))))


def test_an_azimuth_thruster_turns_by_at_most_its_rate_too():
    from marine_common.thruster_geometry import paper_angle_to_direction
    from marine_common.vessel import vessel_path

    six = load_vessel(vessel_path("six_thrusters"))
    azimuth = six.thruster_names.index("azimuth_starboard")
    bank = ThrusterBank(six, ThrusterDynamics(angle_rate_deg_per_s=20.0))
    command = np.zeros((len(six.thrusters), 2))
    command[azimuth] = 2.0 * paper_angle_to_direction(60.0)
    bank.command(command)
    bank.advance(0.01)
    start = bank.actual[azimuth].copy()
    command[azimuth] = 2.0 * paper_angle_to_direction(150.0)
    bank.command(command)
    assert _angle_deg(bank.advance(0.5)[azimuth], start) == pytest.approx(10.0)


def test_rates_under_one_and_no_angle_rate_by_hand():
    # A force rate of 0.5 N/s moves 0.25 N in 0.5 s; an angle rate of 0.5 deg/s turns 0.25 deg.
    bank = ThrusterBank(VESSEL, ThrusterDynamics(force_rate_n_per_s=0.5))
    bank.command(FORWARD)
    np.testing.assert_allclose(bank.advance(0.5)[1], [0.25, 0.0], atol=1e-12)
    assert _angle_deg(_turned_for_half_a_second(0.5)[1], FORWARD[1]) == pytest.approx(0.25)
    # With a lag and no angle rate, a rudder command is followed along the straight line at once.
    lag = ThrusterBank(VESSEL, ThrusterDynamics(time_constant_s=0.5))
    lag.command(FORWARD)
    for _ in range(200):
        lag.advance(0.05)
    lag.command(TURNED)
    expected = FORWARD[1] + (TURNED[1] - FORWARD[1]) * (1.0 - math.exp(-0.2))
    np.testing.assert_allclose(lag.advance(0.1)[1], expected, atol=1e-7)  # exp(-20) of the first step left


def testlimit_turn_under_one_newton_and_the_short_way_past_180_deg():
    a, b = np.array([0.5, 0.0]), np.array([0.0, 0.5])
    np.testing.assert_allclose(limit_turn(a, b, math.radians(30.0)), 0.5 * np.array([math.cos(math.pi / 6), 0.5]))
    # From 100 deg to -100 deg: the short way is +160 deg (counter-clockwise), not -200 deg.
    c = np.array([math.cos(math.radians(100.0)), math.sin(math.radians(100.0))])
    d = np.array([math.cos(math.radians(-100.0)), math.sin(math.radians(-100.0))])
    got = limit_turn(c, d, math.radians(10.0))
    np.testing.assert_allclose(got, [math.cos(math.radians(110.0)), math.sin(math.radians(110.0))], atol=1e-12)


def test_a_stuck_thruster_under_dynamics_leaves_the_others_to_theirs():
    from marine_sim.faults import ThrusterFault

    bank = ThrusterBank(VESSEL, ThrusterDynamics(time_constant_s=0.5))
    assert bank.requested.shape == (3, 2) and not bank.requested.any()
    bank.command(FORWARD)
    bank.set_fault(0, ThrusterFault("stuck_zero", fixed_n=np.zeros(2)))
    actual = bank.advance(0.1)
    np.testing.assert_array_equal(actual[0], [0.0, 0.0])
    np.testing.assert_allclose(actual[1:], FORWARD[1:] * (1.0 - math.exp(-0.2)), rtol=1e-12)
    bank.set_fault(2, None)  # a thruster without a fault made whole: nothing to undo
    bank.set_fault(0, None)
    assert 0 not in bank.faults
