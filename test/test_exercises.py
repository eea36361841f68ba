"""The two pilot exercises of config/scenarios: each gives the same score sheet twice."""

from __future__ import annotations

import pytest

from graph_helpers import ROOT
from marine_bringup.run.orchestrator import RunOptions, run_scenario

pytestmark = pytest.mark.graph

EXERCISES = ("pilot_sideways_transit", "pilot_station_keeping_failure")


@pytest.mark.parametrize("name", EXERCISES)
def test_an_exercise_scores_the_same_twice(tmp_path, name):
    path = ROOT / "config" / "scenarios" / f"{name}.yaml"
    sheets = []
    for k in range(2):
        result = run_scenario(RunOptions(path, out_dir=tmp_path / f"run{k}", quiet=True, plots=False))
        assert result.exit_code == 0, result.reason
        sheets.append(result.metrics["score_sheet"])
    assert sheets[0] == sheets[1]
    sheet = sheets[0]
    assert sheet["green_s"] + sheet["amber_s"] + sheet["red_s"] == pytest.approx(sheet["duration_s"])
    assert sheet["limits"]["position_warning_m"] == pytest.approx(3.0 / 70.0)  # IMCA M 220's 3 m at 1:70
    assert sheet["max_position_deviation_m"] < sheet["limits"]["position_warning_m"]
