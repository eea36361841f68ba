import numpy as np
import pytest

from marine_common.actuator_model import ThrusterDynamics
from marine_common.vessel import default_vessel_path, load_vessel
from marine_sim.actuators import ThrusterBank

VESSEL = load_vessel(default_vessel_path())


def test_unit_forces_map_to_the_columns_of_b():
    bank = ThrusterBank(VESSEL)
    b = VESSEL.configuration_matrix
    # One thruster at a time, a unit force along a direction its region allows.
    for i, u in [(0, (0.0, 1.0)), (1, (1.0, 0.0)), (2, (1.0, 0.0)), (1, (-1.0, 0.0))]:
        forces = np.zeros((3, 2))
        forces[i] = u
        assert bank.command(forces) == 0
        np.testing.assert_allclose(bank.generalized_force(), b[:, 2 * i] * u[0] + b[:, 2 * i + 1] * u[1])


def test_commands_outside_the_region_are_clipped_and_counted():
    bank = ThrusterBank(VESSEL)
    clipped = bank.command(np.array([[0.0, 9.0], [3.0, 0.0], [-9.0, 0.0]]))
    assert clipped == 2 and bank.clipped_commands == 2
    np.testing.assert_allclose(bank.actual, [[0.0, 6.76], [3.0, 0.0], [-5.5, 0.0]], atol=1e-12)
    assert bank.pieces == [0, 0, 1]


def test_lag_and_rate_limits():
    dyn = ThrusterDynamics(time_constant_s=0.5, force_rate_n_per_s=4.0, angle_rate_deg_per_s=30.0)
    bank = ThrusterBank(VESSEL, dyn)
    bank.command(np.array([[0.0, 0.0], [6.0, 0.0], [0.0, 0.0]]))
    bank.advance(0.01)
    step = np.linalg.norm(bank.actual[1])
    assert step == pytest.approx(min(6.0 * (1 - np.exp(-0.01 / 0.5)), 0.04))
    for _ in range(1000):
        bank.advance(0.01)
    np.testing.assert_allclose(bank.actual[1], [6.0, 0.0], atol=1e-6)
    # Turning the rudder 35 deg takes at least 35 / 30 s.
    target = 6.0 * np.array([np.cos(np.radians(35.0)), np.sin(np.radians(35.0))])
    bank.command(np.array([[0.0, 0.0], target, [0.0, 0.0]]))
    angles = []
    for _ in range(400):
        bank.advance(0.01)
        angles.append(np.degrees(np.arctan2(bank.actual[1][1], bank.actual[1][0])))
    assert np.all(np.diff(angles) <= 30.0 * 0.01 + 1e-9)
    assert angles[100] < 35.0 - 1.0 and angles[-1] == pytest.approx(35.0, abs=0.5)
    with pytest.raises(ValueError):
        ThrusterDynamics(time_constant_s=-1.0)


def test_a_command_in_two_pieces_keeps_the_piece_in_use():
    # Zero thrust lies in both of a main propeller's pieces (forward sector, reverse segment): the
    # piece the thruster used last stays, so a reverse stretch does not jump to forward at rest.
    bank = ThrusterBank(VESSEL)
    assert bank.pieces == [0, 0, 0]
    bank.command(np.array([[0.0, 1.0], [-2.0, 0.0], [2.0, 0.0]]))
    assert bank.pieces == [0, 1, 0]
    assert bank.command(np.zeros((3, 2))) == 0
    assert bank.pieces == [0, 1, 0]
    bank.command(np.array([[0.0, 0.0], [2.0, 0.0], [-2.0, 0.0]]))
    assert bank.pieces == [0, 0, 1]
    bank.command(np.zeros((3, 2)))
    assert bank.pieces == [0, 0, 1]
    np.testing.assert_array_equal(bank.actual, np.zeros((3, 2)))


def test_a_command_keeps_the_piece_it_is_meant_for():
    # The allocator names each command's piece (ThrusterSetpoint.region): at zero thrust, in two
    # pieces, the named one is kept; a piece the command does not lie in is not taken on trust.
    bank = ThrusterBank(VESSEL)
    bank.command(np.zeros((3, 2)), [0, 1, 0])
    assert bank.pieces == [0, 1, 0]
    bank.command(np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 0.0]]), [0, 1, 1])
    assert bank.pieces == [0, 0, 1] and bank.clipped_commands == 0
