"""Capability of a thruster layout (marine_bringup/capability): exact, against an independent check."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from marine_bringup.capability.confirm import case_events, station_scenario, verdict
from marine_bringup.capability.current_capability import (
    SPEED_TOL_M_S,
    current_capability,
    current_load,
    flows_to_direction,
)
from marine_bringup.capability.rose import INTACT, WORST, cases, failure_cases, rose, summary, worst_failure
from marine_bringup.capability.vertex_check import VertexCapability
from marine_bringup.scenarios.scenario import parse_scenario
from marine_common.force_capability import CapabilityError, ForceCapability, direction
from marine_common.thruster_health import with_capacity
from marine_common.vessel import load_vessel, parse_vessel, vessel_path
from marine_sim.dynamics import HullModel

BETAS = np.radians(np.arange(36) * 10.0)


@pytest.mark.parametrize("name", ["cybership2", "six_thrusters"])
def test_the_force_capability_is_exact_against_vertex_enumeration(name):
    """36 directions, intact and every single failure, with and without a yaw moment: the LP
    search and the vertex enumeration (no LP) agree within 1e-6 relative."""
    vessel = load_vessel(vessel_path(name))
    for case in [vessel, *(with_capacity(vessel, {t: 0.0}) for t in vessel.thruster_names)]:
        by_lp, by_vertices = ForceCapability(case), VertexCapability(case)
        for beta in BETAS:
            for moment in (0.0, 0.3 * math.sin(beta)):
                d = direction(beta, moment)
                expected = by_vertices.lam(d)
                assert by_lp.lam(d) == pytest.approx(expected, rel=1e-6, abs=1e-9), (name, beta, moment)


def test_the_search_skips_combinations_and_a_hint_does_not_change_the_answer():
    vessel = load_vessel(vessel_path("six_thrusters"))  # 16 combinations
    force = ForceCapability(vessel)
    d = direction(0.7)
    found = force.capability(d)
    assert found.leaves < 16 and found.lps < 31  # of 16 combinations and 31 search nodes
    for hint in [(0,) * 6, (0, 0, 1, 1, 1, 1), found.combination]:
        assert force.capability(d, hint).lam == pytest.approx(found.lam, rel=1e-12)


def test_a_piece_without_the_origin_is_refused_with_the_reason():
    data = {
        "name": "bad",
        "rigid_body": {
            "mass_matrix": [[25.8, 0, 0], [0, 24.661, 1.095], [0, 1.095, 2.76]],
            "damping": {k: [1.0, 0.0, 0.0] for k in ("d11", "d22", "d23", "d32", "d33")},
        },
        "thrusters": [
            {
                "name": "pusher",
                "type": "fixed",
                "position": [0.0, 0.0],
                "regions": [yaml.safe_load("{mode: ahead_only, shape: segment, angle_deg: 180, t_min: 1, t_max: 5}")],
            }
        ],
    }
    vessel = parse_vessel(data)  # the loader takes it
    with pytest.raises(CapabilityError, match=r"pusher\.ahead_only.*not star-shaped"):
        ForceCapability(vessel)


def test_the_current_direction_is_converted_once_from_where_it_comes_to_where_it_flows():
    # head-on onto a ship heading north: the water flows south
    assert flows_to_direction(0.0, 0.0) == pytest.approx(math.pi) or flows_to_direction(0.0, 0.0) == pytest.approx(
        -math.pi
    )
    # from the starboard beam of a ship heading north: flows west; heading east, from ahead: flows west
    assert flows_to_direction(math.pi / 2, 0.0) == pytest.approx(-math.pi / 2)
    assert flows_to_direction(0.0, math.pi / 2) == pytest.approx(-math.pi / 2)
    hull = HullModel(load_vessel(vessel_path("cybership2")).rigid_body)
    head = current_load(hull, 0.2, 0.0)
    assert head[0] > 0.0 and abs(head[1]) < 1e-12  # the thrusters push ahead into a head current
    beam = current_load(hull, 0.2, math.pi / 2)
    assert beam[1] > 0.0  # a current from starboard is met with thrust to starboard
    # the load is the plant's own: C(nu_r) nu_r + D(nu_r) nu_r at nu_r = -nu_c
    nu_r = np.array([0.2 * math.cos(math.pi / 2), 0.2 * math.sin(math.pi / 2), 0.0])
    assert beam == pytest.approx((hull.coriolis(nu_r) + hull.damping(nu_r)) @ nu_r, abs=1e-12)


@pytest.mark.parametrize("beta_deg", [0.0, 90.0, 150.0])
def test_the_current_capability_is_the_first_exit_to_its_tolerance(beta_deg):
    vessel = load_vessel(vessel_path("cybership2"))
    force, hull = ForceCapability(vessel), HullModel(vessel.rigid_body)
    beta = math.radians(beta_deg)
    found = current_capability(force, hull, beta)

    def holds(speed):
        load = current_load(hull, speed, beta)
        return force.lam(load / np.linalg.norm(load)) >= np.linalg.norm(load)

    assert not holds(found.speed_m_s) and holds(found.speed_m_s - SPEED_TOL_M_S)
    assert all(holds(s) for s in np.linspace(0.01, found.speed_m_s - SPEED_TOL_M_S, 25))  # the first exit


def test_the_rose_its_worst_failure_and_summary():
    vessel = load_vessel(vessel_path("cybership2"))
    assert set(cases(vessel)) == {INTACT, *failure_cases(vessel), *(f"{t} at 0.5" for t in vessel.thruster_names)}
    points = rose(vessel, 8, names=[INTACT, *failure_cases(vessel)])
    worst = worst_failure(points, failure_cases(vessel))
    assert len(worst) == 8
    for w in worst:
        here = [p for p in points if p.beta_deg == w.beta_deg and p.case != INTACT]
        assert w.force_n == min(p.force_n for p in here)
        assert w.current_m_s == min(p.current_m_s for p in here)
    table = summary(points + worst)
    assert table[INTACT]["force_min_bow_n"] == pytest.approx(16.0)  # two mains ahead, 8 N each
    assert table[WORST]["current_min_m_s"] <= table[INTACT]["current_min_m_s"]


def test_confirmation_scenarios_parse_and_announce_the_case():
    path = vessel_path("cybership2")
    assert case_events(INTACT) == []
    assert case_events("tunnel failed") == [{"t": 0.0, "thruster": "tunnel", "fault": "stuck_zero"}]
    assert case_events("main_port at 0.5")[0]["factor"] == 0.5
    with pytest.raises(ValueError, match="unknown case"):
        case_events("tunnel gone")
    scenario = parse_scenario(station_scenario(path, "tunnel failed", 90.0, 0.2, 80.0))
    sim = scenario.node_overrides("marine_sim")
    assert sim["current"] == "constant" and sim["current_speed"] == 0.2
    assert sim["current_direction"] == pytest.approx(-math.pi / 2)  # from starboard: flows west
    assert (
        "tunnel" in sim["fault_events"]
        and "tunnel failed" in scenario.node_overrides("thrust_allocator")["thruster_events"]
    )


def test_the_verdict_of_a_run():
    t = np.arange(0.0, 120.0, 0.01)
    arrays = {
        "state_t": t,
        "state_eta": np.zeros((t.size, 3)),
        "state_eta_d": np.zeros((t.size, 3)),
        "alloc_t": t,
        "limit_shortfall": np.zeros((t.size, 3)),
    }
    assert verdict(arrays)["verdict"] == "holds"
    arrays["limit_shortfall"][t > 60.0, 1] = 0.01  # short of the load on every step after 60 s
    assert verdict(arrays)["verdict"] == "lost"
    arrays["limit_shortfall"][:] = 0.0
    arrays["state_eta"][t > 100.0, 0] = 0.2  # drifting, not yet lost
    assert verdict(arrays)["verdict"] == "unclear"


def test_switching_pieces_hold_at_least_as_much_and_the_hull_is_one_piece():
    from marine_bringup.capability.rose import hulls_of

    vessel = load_vessel(vessel_path("cybership2"))
    assert all(len(t.regions) == 1 for t in hulls_of(vessel).thrusters)
    for p in rose(vessel, 12, names=[INTACT, "main_port failed"]):
        assert p.current_switching_m_s >= p.current_m_s - SPEED_TOL_M_S


@pytest.mark.parametrize(
    ("typed", "case"),
    [
        ("tunnel", "tunnel failed"),
        ("tunnel_failed", "tunnel failed"),
        ("tunnel failed", "tunnel failed"),
        ("main_port", "main_port failed"),
        ("main_port_failed", "main_port failed"),
        ("tunnel_at_0.5", "tunnel at 0.5"),
        (" intact ", "intact"),
    ],
)
def test_a_case_is_taken_as_a_user_types_it(typed, case):
    from marine_bringup.capability.rose import case_name

    assert case_name(load_vessel(vessel_path("cybership2")), typed) == case


def test_an_unknown_case_names_the_valid_ones():
    from marine_bringup.capability.rose import case_name

    with pytest.raises(ValueError, match=r"'tunnel failed'.*or a thruster's name"):
        case_name(load_vessel(vessel_path("cybership2")), "tunel")
