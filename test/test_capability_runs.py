"""A capability prediction confirmed through the graph: 0.9x the predicted current holds, 1.1x does not."""

from __future__ import annotations

import pytest

from marine_bringup.capability.confirm import run_confirmation
from marine_bringup.capability.rose import INTACT
from marine_common.vessel import vessel_path

pytestmark = pytest.mark.graph
DURATION_S = 80.0  # the verdict looks from 60 s on; at 1.1x the ship is metres off by then


@pytest.mark.parametrize(("fraction", "expected"), [(0.9, "holds"), (1.1, "lost")])
def test_station_keeping_at_a_fraction_of_the_predicted_current_capability(tmp_path, fraction, expected):
    """Cybership II intact, the current from the starboard beam (its most critical direction)."""
    row = run_confirmation(vessel_path("cybership2"), INTACT, 90.0, fraction, DURATION_S, tmp_path)
    assert row["exit_code"] == 0
    assert row["predicted_m_s"] == pytest.approx(0.385, abs=0.001)
    assert row["verdict"] == expected, row
