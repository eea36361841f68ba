"""The sea through the graph: a Beaufort sea replays bit for bit in lockstep, is in the sim's log,
and a bad sea is refused before anything starts, with the reason."""

from __future__ import annotations

import pytest
import yaml

from graph_helpers import ROOT, raw_messages

pytestmark = pytest.mark.graph

BEAUFORT_6 = ROOT / "config" / "scenarios" / "station_keeping_beaufort6.yaml"


def sea_scenario(tmp_path, name: str, **sea_changes) -> object:
    data = yaml.safe_load(BEAUFORT_6.read_text())
    data["name"] = name
    for part, changes in sea_changes.items():
        data["sea"][part].update(changes)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def run(path, out, duration: float = 8.0):
    from marine_bringup.run.orchestrator import RunOptions, run_scenario

    return run_scenario(RunOptions(path, out_dir=out, quiet=True, plots=False, duration=duration))


def test_a_beaufort_sea_replays_bit_for_bit_and_moves_the_ship(tmp_path):
    path = sea_scenario(tmp_path, "beaufort6_short")
    first, second = run(path, tmp_path / "a"), run(path, tmp_path / "b")
    assert first.exit_code == 0 and second.exit_code == 0, (first.reason, second.reason)
    odom = [raw_messages(r.out_dir / "bag", ["/odom"])["/odom"] for r in (first, second)]
    assert len(odom[0]) > 700 and odom[0] == odom[1]  # the same bytes, step by step
    log = (first.out_dir / "logs" / "graph.log").read_text()
    assert "wind 13.8 m/s full scale from 90.0 deg (gusts npd)" in log
    assert "waves Hs 3.1 m Tp 8.5 s gamma 3.3 full scale from 90.0 deg" in log
    assert "current constant" in log
    still = sea_scenario(tmp_path, "beaufort6_other_seed", wind={"seed": 9}, waves={"seed": 9})
    other = run(still, tmp_path / "c")
    assert raw_messages(other.out_dir / "bag", ["/odom"])["/odom"] != odom[0]


@pytest.mark.parametrize(
    ("changes", "why"),
    [
        ({"waves": {"tp": 0.0}}, "waves_tp: must be > 0.0"),
        ({"waves": {"gamma": 9.0}}, "gamma must be 1-7"),
        ({"wind": {"speed": 45.0}}, "0-40 m/s"),
    ],
)
def test_a_bad_sea_is_refused_before_anything_starts(tmp_path, changes, why):
    from marine_bringup.run.orchestrator import EXIT_STARTUP

    result = run(sea_scenario(tmp_path, "bad_sea", **changes), tmp_path / "run")
    assert result.exit_code == EXIT_STARTUP and why in result.reason, result.reason
    assert not (tmp_path / "run").exists()  # nothing was started


def test_a_vessel_without_wind_areas_is_refused_before_anything_starts(tmp_path):
    from marine_bringup.run.orchestrator import EXIT_STARTUP

    vessel = yaml.safe_load((ROOT / "src/marine_common/config/vessels/cybership2.yaml").read_text())
    del vessel["wind"]
    (tmp_path / "bare.yaml").write_text(yaml.safe_dump(vessel))
    data = yaml.safe_load(BEAUFORT_6.read_text())
    data["vessel_file"] = str(tmp_path / "bare.yaml")
    path = tmp_path / "bare_sea.yaml"
    path.write_text(yaml.safe_dump(data))
    result = run(path, tmp_path / "run")
    assert result.exit_code == EXIT_STARTUP and "no 'wind' section" in result.reason, result.reason
