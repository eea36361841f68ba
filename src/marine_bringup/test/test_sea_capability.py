"""The sea in scenarios and capability: DNV-ST-0111 Table 2-1 between its rows, the full-scale sea
block scaled to the model, and the capability in wind speed on the exact LP core."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from marine_bringup.capability.rose import cases
from marine_bringup.capability.wind_capability import (
    TABLE_2_1,
    beaufort_of,
    environment_thrust,
    sea_of_wind,
    wind_capability,
)
from marine_bringup.scenarios.scenario import ScenarioError, parse_scenario
from marine_bringup.scenarios.sea import SeaError, sea_parameters
from marine_common.force_capability import ForceCapability
from marine_common.vessel import load_vessel, vessel_path
from marine_sim.dynamics import HullModel

VESSEL = load_vessel(vessel_path("cybership2"))
HULL = HullModel(VESSEL.rigid_body)


def test_the_table_is_given_back_at_its_rows_and_linear_between():
    for bf, wind, hs, tp, current in TABLE_2_1[1:]:
        sea = sea_of_wind(wind)
        assert (sea.hs_m, sea.tp_s, sea.current_m_s) == pytest.approx((hs, tp, current))
        assert beaufort_of(wind) == bf
    middle = sea_of_wind(0.5 * (7.9 + 10.7))  # half way from Beaufort 4 to 5
    assert (middle.hs_m, middle.tp_s) == pytest.approx((0.5 * (1.3 + 2.1), 0.5 * (6.5 + 7.5)))
    assert beaufort_of(10.0) == 4
    with pytest.raises(ValueError, match="Table 2-1"):
        sea_of_wind(33.0)
    beyond = sea_of_wind(34.7, beyond_m_s=40.0)  # the last rows' slope carries on, on request
    assert beyond.hs_m == pytest.approx(12.1 + (12.1 - 9.5) / (32.6 - 28.4) * 2.1)


def test_the_holding_thrust_opposes_the_sea():
    assert np.all(environment_thrust(VESSEL, HULL, 0.0, 0.3) == 0.0)
    beam = environment_thrust(VESSEL, HULL, 13.8, math.radians(90.0))  # from starboard: pushed to port
    assert beam[1] > 0.0 and abs(beam[1]) > 5.0 * abs(beam[0])
    head = environment_thrust(VESSEL, HULL, 13.8, 0.0)  # from ahead: pushed astern
    assert head[0] > 0.0 and abs(head[1]) < 1e-9


def test_the_capability_is_the_first_wind_the_lp_cannot_hold():
    force = ForceCapability(VESSEL)
    beta = math.radians(90.0)
    found = wind_capability(force, VESSEL, HULL, beta)
    assert 15.0 < found.wind_m_s < 30.0 and found.beaufort == beaufort_of(found.wind_m_s - 0.01)

    def margin(wind: float) -> float:
        tau = environment_thrust(VESSEL, HULL, wind, beta)
        return force.capability(tau / np.linalg.norm(tau)).lam / np.linalg.norm(tau)

    assert margin(found.wind_m_s - 0.01) >= 1.0 > margin(found.wind_m_s)
    assert wind_capability(force, VESSEL, HULL, beta, dynamic_factor=1.25).wind_m_s < found.wind_m_s
    failed = ForceCapability(cases(VESSEL)["tunnel failed"])
    assert wind_capability(failed, VESSEL, HULL, beta).wind_m_s < found.wind_m_s


def test_a_vessel_without_areas_has_no_wind_capability():
    with pytest.raises(ValueError, match="needs 'wind' and 'waterline'"):
        environment_thrust(replace(VESSEL, wind=None), HULL, 5.0, 0.0)


def test_the_sea_block_is_scaled_once_to_the_model():
    p = sea_parameters(
        {
            "wind": {"speed": 7.9, "direction": 90.0},
            "waves": {"hs": 1.3, "tp": 6.5, "direction": 90.0, "drift": "mean"},
            "current": {"type": "ramp", "speed": 0.75, "direction": 90.0, "ramp_start": 70.0, "ramp_duration": 700.0},
        },
        70.0,
    )
    assert p["wind_speed"] == 7.9 and p["waves_hs"] == 1.3 and p["waves_drift"] == "mean"  # the plant scales these
    assert p["current_speed"] == pytest.approx(0.75 / math.sqrt(70.0))
    assert p["current_direction"] == pytest.approx(-math.pi / 2)  # from the east: toward the west
    assert p["current_ramp_start"] == pytest.approx(70.0 / math.sqrt(70.0))
    assert p["current_ramp_duration"] == pytest.approx(700.0 / math.sqrt(70.0))


@pytest.mark.parametrize(
    ("sea", "reason"),
    [
        ({"swell": {}}, "unknown part"),
        ({"wind": {"speed": 5.0}}, "sea.wind: a mapping with speed, direction"),
        ({"waves": {"hs": 1.0, "tp": 6.0, "direction": 0.0, "period": 6.0}}, "unknown key"),
        ({"current": {"speed": -0.1, "direction": 0.0}}, ">= 0"),
        ({"current": {"speed": 0.5, "direction": 0.0, "ramp_start": 3.0}}, "only for type ramp"),
        ({"current": {"type": "tide", "speed": 0.5, "direction": 0.0}}, "constant, ramp"),
    ],
)
def test_a_bad_sea_block_names_the_key(sea, reason):
    with pytest.raises(SeaError, match=reason):
        sea_parameters(sea, 70.0)


def test_a_scenario_gives_the_current_once():
    base = {"name": "s", "duration": 10.0, "reference": {"type": "station_keeping", "station_target": [0, 0, 0]}}
    with pytest.raises(ScenarioError, match="give the current once"):
        parse_scenario({**base, "current": {"type": "constant"}, "sea": {"current": {"speed": 0.5, "direction": 0}}})
    sim = parse_scenario({**base, "sea": {"waves": {"hs": 1.3, "tp": 6.5, "direction": 45.0}}}).overrides["marine_sim"]
    assert sim["waves_hs"] == 1.3 and sim["waves_direction"] == 45.0
