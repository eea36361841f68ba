"""Thruster capacity: scaled regions, failed thrusters, the attainable box, timed events."""

import numpy as np
import pytest

from marine_common.thrust_regions import PolygonRegion, SegmentRegion
from marine_common.thruster_health import attainable_box, in_use, scaled_region, with_capacity
from marine_common.timed_events import EventSchedule, parse_event, parse_events
from marine_common.vessel import load_vessel_file

ACTIONS = {"stuck_zero": 0, "reduced": 1, "stuck_at": 2}


def test_scaled_segment_and_polygon_by_hand():
    seg = scaled_region(SegmentRegion("fixed", 90.0, -2.0, 4.0), 0.5)
    assert (seg.t_min, seg.t_max, seg.axis_angle_deg, seg.mode) == (-1.0, 2.0, 90.0, "fixed")
    square = PolygonRegion("p", np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]), 0.2)
    half = scaled_region(square, 0.5)
    np.testing.assert_array_equal(half.vertices, [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert half.approximation_error_n == pytest.approx(0.1)
    zero = scaled_region(square, 0.0)
    np.testing.assert_array_equal(zero.single_point, [0.0, 0.0])
    for bad in (-0.1, 1.5):
        with pytest.raises(ValueError, match=r"\[0, 1\]"):
            scaled_region(seg, bad)


def test_failed_thruster_has_the_origin_as_its_only_piece_and_leaves_the_others():
    vessel = load_vessel_file("")
    failed = with_capacity(vessel, {"tunnel": 0.0})
    assert len(failed.thrusters[0].regions) == 1 and failed.thrusters[0].regions[0].constraint_violation([0, 0]) == 0
    assert failed.thrusters[0].regions[0].constraint_violation([0.0, 0.5]) == pytest.approx(0.5)
    assert failed.thrusters[1:] == vessel.thrusters[1:]
    assert in_use(failed) == ("main_port", "main_starboard")
    assert in_use(vessel) == vessel.thruster_names
    with pytest.raises(ValueError, match="unknown thruster"):
        with_capacity(vessel, {"bow": 0.0})


def test_attainable_box_by_hand_and_its_shrinking():
    # Each axis bound is a sum of the thrusters' corner extremes: derating every thruster by one
    # half halves the box exactly.
    vessel = load_vessel_file("")
    lower, upper = attainable_box(vessel)
    assert np.all(lower < 0) and np.all(upper > 0)
    half = with_capacity(vessel, {n: 0.5 for n in vessel.thruster_names})
    h_lower, h_upper = attainable_box(half)
    np.testing.assert_allclose(h_lower, 0.5 * lower)
    np.testing.assert_allclose(h_upper, 0.5 * upper)
    # Without the tunnel, the sway bound loses exactly the tunnel's own sway range.
    tunnel = vessel.thrusters[0]
    ends = np.array([r.t_min * r.direction for r in tunnel.regions] + [r.t_max * r.direction for r in tunnel.regions])
    t_lower, t_upper = attainable_box(with_capacity(vessel, {"tunnel": 0.0}))
    assert t_upper[1] == pytest.approx(upper[1] - ends[:, 1].max())
    assert t_lower[1] == pytest.approx(lower[1] - ends[:, 1].min())
    assert t_upper[0] == pytest.approx(upper[0])  # the tunnel gives no surge


def test_events_parse_schedule_and_refuse_bad_input():
    event = parse_event("100.5 tunnel stuck_at 2 90", ACTIONS)
    assert (event.t_s, event.thruster, event.action, event.args) == (100.5, "tunnel", "stuck_at", (2.0, 90.0))
    assert str(event) == "100.5 tunnel stuck_at 2 90"
    for text, why in [
        ("tunnel stuck_zero", "expected"),
        ("x tunnel stuck_zero", "numbers"),
        ("-1 tunnel stuck_zero", ">= 0"),
        ("nan tunnel stuck_zero", ">= 0"),
        ("1 tunnel explode", "one of"),
        ("1 tunnel reduced", "1 argument"),
        ("1 tunnel stuck_zero 3", "0 argument"),
    ]:
        with pytest.raises(ValueError, match=why):
            parse_event(text, ACTIONS)
    with pytest.raises(ValueError, match="unknown thruster"):
        parse_events("1 bow stuck_zero", ACTIONS, ("tunnel",))
    events = parse_events(" 5 a reduced 0.5 ; 1 a stuck_zero;  ", ACTIONS, ("a",))
    schedule = EventSchedule(events)
    assert schedule.due(0.99) == []
    assert [e.t_s for e in schedule.due(1.0)] == [1.0]  # due at its own time, once
    assert schedule.due(4.0) == []
    assert [e.t_s for e in schedule.due(100.0)] == [5.0]
    assert schedule.pending == ()
    # A time that is a sum of steps lands on its event: 0.1 * 3 is 0.30000000000000004.
    assert EventSchedule([parse_event("0.3 a stuck_zero", ACTIONS)]).due(sum([0.1] * 3) - 1e-12)
