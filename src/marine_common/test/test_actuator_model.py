"""The one actuator model (actuator_model.py): each rule against a case where getting it wrong shows."""

import math

import numpy as np

from marine_common.actuator_model import (
    MODE_THRUST_N,
    NO_DYNAMICS,
    TURN_THRESHOLD_N,
    ThrusterDynamics,
    limit_turn,
    mode_changes,
    respond,
)
from marine_common.thrust_regions import PolygonRegion, SegmentRegion
from marine_common.vessel import default_vessel_path, load_vessel, vessel_path

VESSEL = load_vessel(default_vessel_path())
AZIMUTH = load_vessel(vessel_path("cybership2_azimuth"))
DT = 0.01
PROPELLER = VESSEL.thrusters[1]  # main_port: forward sector (piece 0), reverse segment astern (piece 1)
FORWARD, REVERSE = PROPELLER.regions


def step(thruster, actual, setpoint, piece: int, dynamics: ThrusterDynamics) -> np.ndarray:
    regions = thruster.regions
    return respond(np.array(actual), np.array(setpoint), regions[piece], regions, dynamics, thruster.turnable, DT)


def test_the_force_rate_bounds_the_whole_vector_whatever_its_direction():
    azimuth = AZIMUTH.thrusters[2]
    rate = ThrusterDynamics(force_rate_n_per_s=6.67)
    for setpoint in ((0.0, 5.0), (0.0, -5.0), (-3.0, 4.0), (5.0, 0.0)):
        new = step(azimuth, (0.0, 0.0), setpoint, 0, rate)
        assert math.hypot(*new) <= 6.67 * DT + 1e-12, setpoint
        np.testing.assert_allclose(new / math.hypot(*new), np.array(setpoint) / 5.0, atol=1e-12)


def test_a_segment_piece_keeps_no_force_across_its_axis():
    # Astern from 2 N ahead at 20 deg of rudder: the rudder's share is gone at once, the thrust along
    # the axis follows the lag: (1 - alpha) d.a + alpha d.s along the stern direction d.
    lag = ThrusterDynamics(time_constant_s=0.24)
    alpha = lag.lag_fraction(DT)
    actual = 2.0 * np.array([math.cos(math.radians(20.0)), math.sin(math.radians(20.0))])
    new = step(PROPELLER, actual, (-3.0, 0.0), 1, lag)
    d = REVERSE.direction
    along = (1.0 - alpha) * float(d @ actual) + alpha * 3.0
    assert along < 0.0  # still ahead after one step: outside the reverse piece, held by the forward one
    np.testing.assert_allclose(new, along * d, atol=1e-12)  # on the axis: the rudder's 0.68 N across gone
    assert new[1] == 0.0 and FORWARD.contains(new)


def test_a_force_left_outside_its_piece_goes_to_the_nearest_piece_not_to_zero():
    # Reversing from 2 N ahead with the rate: after one step the force is still 1.93 N ahead, which the
    # reverse piece cannot hold; the forward piece (the nearest) does. Projected onto the reverse
    # piece instead, the thruster would drop 2 N in one step despite its rate.
    rate = ThrusterDynamics(time_constant_s=0.24, force_rate_n_per_s=6.67)
    new = step(PROPELLER, (2.0, 0.0), (-3.0, 0.0), 1, rate)
    assert math.hypot(*(new - [2.0, 0.0])) <= 6.67 * DT + 1e-12
    assert FORWARD.contains(new) and new[0] > 1.9


def test_the_turn_rate_holds_a_rudder_in_its_polygon_piece_only():
    turn = ThrusterDynamics(angle_rate_deg_per_s=41.8)
    actual = np.array([4.0, 0.0])
    aside = 4.0 * np.array([math.cos(math.radians(30.0)), math.sin(math.radians(30.0))])
    new = step(PROPELLER, actual, aside, 0, turn)
    assert math.isclose(math.degrees(math.atan2(new[1], new[0])), 41.8 * DT, rel_tol=1e-9)
    assert math.isclose(math.hypot(*new), 4.0, rel_tol=1e-12)
    # A fixed thruster has no turn to limit; a segment piece none either.
    tunnel = VESSEL.thrusters[0]
    assert np.array_equal(step(tunnel, (0.0, 1.0), (0.0, -2.0), 0, turn), [0.0, -2.0])


def test_mode_changes_are_counted_between_pieces_with_thrust_only():
    t = np.arange(8) * 0.5
    thrust = np.array([1.0, 1.0, 0.0, 0.0, 2.0, 0.005, 1.0, 1.0])
    pieces = np.array([0, 0, 1, 0, 1, 0, 1, 1])
    # 0 -> (zero thrust relabelled) -> 1 at t = 2.0; 1 -> (below MODE_THRUST_N) -> 1 again: none.
    np.testing.assert_array_equal(mode_changes(t, thrust, pieces), [2.0])
    np.testing.assert_array_equal(mode_changes(t, -thrust, 1 - pieces), [2.0])  # a reverse thrust counts too
    assert mode_changes(t[:1], thrust[:1], pieces[:1]).size == 0


def test_without_dynamics_the_setpoint_is_the_force_as_floats():
    new = respond([1, -2], [3, 4], FORWARD, PROPELLER.regions, NO_DYNAMICS, True, DT)
    assert new.dtype == np.float64 and new.tolist() == [3.0, 4.0]


def test_a_thruster_that_cannot_turn_has_no_turn_limit_in_a_polygon_piece():
    turn = ThrusterDynamics(angle_rate_deg_per_s=41.8)
    aside = 4.0 * np.array([math.cos(math.radians(30.0)), math.sin(math.radians(30.0))])
    regions = PROPELLER.regions
    new = respond(np.array([4.0, 0.0]), aside, FORWARD, regions, turn, False, DT)
    np.testing.assert_array_equal(new, aside)


def test_a_force_left_past_the_end_of_a_segment_along_y_goes_to_the_nearest_piece():
    # The reversing propeller turned by 90 deg: a segment along -y, its force's x exactly 0.
    def quarter(v):
        return np.column_stack([-v[:, 1], v[:, 0]])

    forward = PolygonRegion("forward", quarter(FORWARD.vertices))
    reverse = SegmentRegion("reverse", REVERSE.axis_angle_deg - 90.0, REVERSE.t_min, REVERSE.t_max)
    rate = ThrusterDynamics(time_constant_s=0.24, force_rate_n_per_s=6.67)
    regions = (forward, reverse)
    new = respond(np.array([0.0, 2.0]), np.array([0.0, -3.0]), reverse, regions, rate, True, DT)
    assert forward.contains(new) and new[1] > 1.9  # not the segment's end, the origin


def test_the_turn_rate_applies_from_and_to_a_force_of_exactly_the_threshold():
    theta = 0.1
    for current, new in (((TURN_THRESHOLD_N, 0.0), (0.0, 1.0)), ((1.0, 0.0), (0.0, TURN_THRESHOLD_N))):
        got = limit_turn(np.array(current), np.array(new), theta)
        assert math.isclose(math.atan2(got[1], got[0]), theta, rel_tol=1e-12), (current, new)


def test_the_turn_rate_holds_from_an_axis_to_the_other():
    # No component of either force is needed to be nonzero: from +y to +x, turned by the rate only.
    got = limit_turn(np.array([0.0, 3.0]), np.array([3.0, 0.0]), 0.1)
    assert math.isclose(math.atan2(got[1], got[0]), 0.5 * math.pi - 0.1, rel_tol=1e-12)
    assert math.isclose(math.hypot(*got), 3.0, rel_tol=1e-12)


def test_a_thrust_of_exactly_the_mode_threshold_is_in_its_mode():
    t = np.array([0.0, 1.0])
    np.testing.assert_array_equal(mode_changes(t, np.full(2, MODE_THRUST_N), np.array([0, 1])), [1.0])
