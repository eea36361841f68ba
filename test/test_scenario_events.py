"""Scenario files: thruster events and the ocean current become the nodes' parameters."""

from pathlib import Path

import pytest

from graph_helpers import scenario
from marine_bringup.scenarios.scenario import ScenarioError, load_scenario


def test_events_go_to_the_plant_and_announced_ones_to_the_allocator(tmp_path):
    events = [
        {"t": 100.0, "thruster": "tunnel", "fault": "stuck_zero"},
        {"t": 110.0, "thruster": "main_port", "fault": "reduced", "factor": 0.5},
        {"t": 120.0, "thruster": "main_port", "fault": "stuck_at", "force": 1.5, "angle": 10.0, "announce": False},
        {"t": 150.0, "thruster": "tunnel", "fault": "recover"},
    ]
    s = load_scenario(scenario(tmp_path, events=events))
    assert s.node_overrides("marine_sim")["fault_events"] == (
        "100 tunnel stuck_zero; 110 main_port reduced 0.5; 120 main_port stuck_at 1.5 10; 150 tunnel recover"
    )
    assert s.node_overrides("thrust_allocator")["thruster_events"] == (
        "100 tunnel failed; 110 main_port derated 0.5; 150 tunnel ok"
    )


def test_current_keys_map_onto_the_plant():
    s = load_scenario(Path(__file__).resolve().parent.parent / "config" / "scenarios" / "station_keeping_current.yaml")
    sim = s.node_overrides("marine_sim")
    assert (sim["current"], sim["current_speed"], sim["current_time_constant"], sim["current_seed"]) == (
        "gauss_markov",
        0.05,
        100.0,
        1,
    )


@pytest.mark.parametrize(
    "change, why",
    [
        ({"events": [{"t": 1.0, "thruster": "tunnel", "fault": "melt"}]}, "fault must be one of"),
        ({"events": [{"t": 1.0, "thruster": "tunnel", "fault": "reduced"}]}, "needs numbers t, factor"),
        ({"events": [{"t": -1.0, "thruster": "tunnel", "fault": "stuck_zero"}]}, ">= 0"),
        ({"events": [{"t": 1.0, "thruster": "tunnel", "fault": "stuck_zero", "when": 2}]}, "unknown key"),
        ({"events": {"t": 1.0}}, "must be a list"),
        ({"current": {"type": "gauss_markov", "sped": 0.1}}, "did you mean 'speed'"),
        ({"current": "strong"}, "mapping with a type"),
    ],
)
def test_bad_events_and_currents_are_refused_with_the_place(tmp_path, change, why):
    with pytest.raises(ScenarioError, match=why):
        load_scenario(scenario(tmp_path, **change))


def test_unknown_thruster_in_an_event_is_refused_before_start(tmp_path):
    from marine_bringup.run.preflight import StartupRefusedError, build_cores

    s = load_scenario(scenario(tmp_path, events=[{"t": 1.0, "thruster": "bow", "fault": "stuck_zero"}]))
    with pytest.raises(StartupRefusedError, match="unknown thruster 'bow'"):
        build_cores(s)
