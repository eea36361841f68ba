"""The guidance core by hand: loads, limits at scale, alarms with their times, the score sheet."""

from __future__ import annotations

import math

import numpy as np
import pytest

from marine_common.thrust_regions import PolygonRegion, SegmentRegion
from marine_common.vessel import load_vessel, vessel_path
from marine_operator.guidance.alarms import ALARM, WARNING, AlarmBoard
from marine_operator.guidance.consequence_reading import ConsequenceReading
from marine_operator.guidance.guidance import GuidanceCore, GuidanceInput
from marine_operator.guidance.limits import imca_defaults, limits_with
from marine_operator.guidance.score_sheet import score
from marine_operator.guidance.thruster_load import load, reach


def test_imca_limits_are_froude_scaled_lengths_only():
    limits = imca_defaults(70.0)
    assert limits.position_warning_m == pytest.approx(0.042857, abs=1e-6)
    assert limits.position_alarm_m == pytest.approx(0.071429, abs=1e-6)
    assert (limits.heading_warning_deg, limits.heading_alarm_deg) == (3.0, 5.0)
    assert (limits.thrust_load_warning, limits.thrust_load_alarm) == (0.45, 0.50)
    assert limits_with(70.0, {"position_alarm_m": 0.1}).position_alarm_m == 0.1
    with pytest.raises(ValueError, match="unknown"):
        limits_with(70.0, {"speed": 1.0})
    with pytest.raises(ValueError, match="warning <= alarm"):
        limits_with(70.0, {"heading_warning_deg": 6.0})


def test_reach_and_load_on_a_segment_and_a_square():
    # a tunnel along the sway axis (paper angle 90 deg: starboard), -4 N to 5 N
    tunnel = (SegmentRegion("t", 90.0, -4.0, 5.0),)
    assert reach(tunnel, np.array([0.0, 1.0])) == pytest.approx(5.0)
    assert reach(tunnel, np.array([0.0, -1.0])) == pytest.approx(4.0)
    assert reach(tunnel, np.array([1.0, 0.0])) == 0.0  # off its axis
    assert load(tunnel, np.array([0.0, 2.5])) == pytest.approx(0.5)
    square = (PolygonRegion("s", np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])),)
    assert reach(square, np.array([1.0, 1.0]) / math.sqrt(2.0)) == pytest.approx(math.sqrt(2.0))
    assert load(square, np.array([0.5, 0.0])) == pytest.approx(0.5)
    assert load(square, np.zeros(2)) == 0.0
    assert load(tunnel, np.array([9.3e-26, -6.8e-21])) == 0.0  # a solver's zero, off the axis: no load


def test_alarms_rise_at_the_limit_and_clear_below_it_with_times():
    board = AlarmBoard()
    values = [0.0, 0.045, 0.046, 0.08, 0.07, 0.068, 0.04, 0.01]
    for k, v in enumerate(values):
        board.check(k * 0.1, "position", v, 0.045, 0.07)
    levels = [(a.level, a.raised_s, a.cleared_s) for a in board.history]
    assert levels[0][:2] == (WARNING, pytest.approx(0.1)) and levels[0][2] == pytest.approx(0.6)  # 0.04 < 0.95 x 0.045
    assert levels[1][:2] == (ALARM, pytest.approx(0.3)) and levels[1][2] == pytest.approx(0.6)  # 0.068 >= 0.95 x 0.07
    assert board.state() == 0 and not board.active


def test_a_frame_and_its_score_sheet():
    vessel = load_vessel(vessel_path("cybership2"))
    limits = imca_defaults(vessel.scale)
    core = GuidanceCore(vessel, limits)
    forces = np.zeros((3, 2))
    still = GuidanceInput(0.0, "auto_position", "script", np.zeros(3), np.zeros(3), np.zeros(3), forces)
    frame = core.frame(still)
    assert frame.state == 0 and frame.utilization == 0.0 and np.all(frame.loads == 0.0)
    # the largest pure sway (6.40 N) asked for: the command is at its capability
    pushed = GuidanceInput(
        0.1, "joystick", "script", np.array([0.05, 0.0, 0.0]), np.zeros(3), np.array([0.0, 6.399, 0.0]), forces
    )
    frame = core.frame(pushed)
    assert frame.utilization == pytest.approx(1.0, rel=1e-3)
    assert frame.state == 1 and frame.position_deviation_m == pytest.approx(0.05)  # past the 42.9 mm warning
    sheet = score([core.frame(still), frame], 0.1, limits, core.alarms.history)
    assert sheet.green_s == pytest.approx(0.1) and sheet.amber_s == pytest.approx(0.1)
    assert sheet.max_position_deviation_m == pytest.approx(0.05) and len(sheet.alarms) == 1


def test_the_consequence_analysis_holds_its_alarms_apart_from_the_limit_state():
    vessel = load_vessel(vessel_path("cybership2"))
    limits = imca_defaults(vessel.scale)
    core = GuidanceCore(vessel, limits)
    still = GuidanceInput(0.0, "auto_position", "script", np.zeros(3), np.zeros(3), np.zeros(3), np.zeros((3, 2)))
    assert core.frame(still).consequence is None
    failing = ConsequenceReading(1.0, "main_port", 0.4, 1.0, True, "main_port", 0.09, True)
    core.take_consequence(failing)
    frame = core.frame(still)
    assert frame.state == 0  # the ship itself is inside its limits
    assert frame.consequence == failing
    raised = {(a.name, a.level, a.raised_s) for a in frame.changed}
    assert raised == {("consequence_static", ALARM, 1.0), ("consequence_dynamic", WARNING, 1.0)}
    assert {a.name for a in frame.active} == {"consequence_static", "consequence_dynamic"}
    static = next(a for a in frame.active if a.name == "consequence_static")
    assert "(0.4 < 1)" in static.describe()
    core.take_consequence(failing)  # the same answer again: nothing new
    assert core.frame(still).changed == []
    core.take_consequence(ConsequenceReading(2.0, "main_port", 1.3, 1.0, False, "tunnel", 0.01, False))
    frame = core.frame(still)
    assert {(a.name, a.cleared_s) for a in frame.changed} == {("consequence_static", 2.0), ("consequence_dynamic", 2.0)}
    assert frame.active == []
    sheet = score([frame], 0.1, limits, core.history)
    assert len(sheet.alarms) == 2 and all("cleared at 2.00 s" in a for a in sheet.alarms)
