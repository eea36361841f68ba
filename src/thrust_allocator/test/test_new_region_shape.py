"""A region shape the project does not know, added here through the vessel parser's shape table:
an elliptic disc polygonized as the sectors are. The allocator and the plant take it unedited, and
the allocation stays exact (bounded search and branch and bound equal enumeration; Clarabel agrees)."""

import math

import numpy as np
import pytest
import yaml

from marine_common import vessel as vessel_module
from marine_common.thrust_regions import PolygonRegion, RegionError
from marine_common.vessel import parse_vessel
from marine_sim.actuators import ThrusterBank, vessel_dynamics
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.qp.problem import paper_weights
from thrust_allocator.status import STATUS_OPTIMAL
from thrust_allocator.testing.reference_qp import solve_reference

# The ellipse's radial gap to its inscribed polygon is found on this many points per chord.
GAP_SAMPLES = 64


def ellipse_vertices(surge_n: float, sway_n: float, max_error_n: float) -> tuple[np.ndarray, float]:
    """Counter-clockwise vertices (k, 2) N of a polygon inscribed in the ellipse of semi-axes
    ``surge_n`` (u_x) and ``sway_n`` (u_y), centred on the origin, with the most chords at equal
    parameter steps whose largest gap to the ellipse (N, sampled) is at most ``max_error_n``."""
    if not (surge_n > 0.0 and sway_n > 0.0 and 0.0 < max_error_n < min(surge_n, sway_n)):
        raise RegionError("ellipse: need semi-axes > 0 and 0 < max error < the smaller one")
    chords = 4
    while True:
        t = np.linspace(0.0, 2.0 * math.pi, chords, endpoint=False)
        vertices = np.column_stack([surge_n * np.cos(t), sway_n * np.sin(t)])
        s = np.linspace(0.0, 2.0 * math.pi, chords * GAP_SAMPLES, endpoint=False)
        curve = np.column_stack([surge_n * np.cos(s), sway_n * np.sin(s)])
        gap = max(PolygonRegion("probe", vertices).violation(p) for p in curve)
        if gap <= max_error_n:
            return vertices, gap
        chords += 1


def _ellipse(mode, number, data):
    vertices, error = ellipse_vertices(number("surge_n"), number("sway_n"), number("max_error"))
    return PolygonRegion(mode, vertices, error)


VESSEL_TEXT = """
name: cybership2_ellipse_bow
rigid_body: {mass_matrix: [[25.8, 0, 0], [0, 24.661, 1.095], [0, 1.095, 2.76]],
             damping: {d11: [0.7225, 1.3274, 5.8664], d22: [0.8612, 36.2823, 8.05],
                       d23: [-0.1079, 0.845, 3.45], d32: [-0.1052, -5.0437, -0.13], d33: [1.9, -0.08, 0.75]}}
thrusters:
  - name: bow_azimuth
    type: rotatable
    position: [1.14, 0.0]
    regions: [{mode: azimuth, shape: ellipse, surge_n: 2.5, sway_n: 6.7, max_error: 0.05}]
    dynamics: {time_constant_s: 0.24, force_rate_n_per_s: 5.63, angle_rate_deg_per_s: 41.8}
  - name: main_port
    type: propeller_rudder
    position: [-0.54, -0.075]
    regions:
      - {mode: forward, shape: sector, angle_deg: 180.0, half_width_deg: 35.0, radius: 8.0, max_error: 0.05}
      - {mode: reverse, shape: segment, angle_deg: 0.0, t_min: 0.0, t_max: 5.5}
    dynamics: {time_constant_s: 0.24, force_rate_n_per_s: 6.67, angle_rate_deg_per_s: 41.8}
  - name: main_starboard
    type: propeller_rudder
    position: [-0.54, 0.075]
    regions:
      - {mode: forward, shape: sector, angle_deg: 180.0, half_width_deg: 35.0, radius: 8.0, max_error: 0.05}
      - {mode: reverse, shape: segment, angle_deg: 0.0, t_min: 0.0, t_max: 5.5}
    dynamics: {time_constant_s: 0.24, force_rate_n_per_s: 6.67, angle_rate_deg_per_s: 41.8}
"""


@pytest.fixture(scope="module")
def vessel():
    vessel_module.register_shape("ellipse", _ellipse)
    try:
        yield parse_vessel(yaml.safe_load(VESSEL_TEXT))
    finally:
        del vessel_module.SHAPES["ellipse"]


def test_the_shape_is_registered_once_and_parsed_with_its_stated_error(vessel):
    with pytest.raises(ValueError, match="exists already"):
        vessel_module.register_shape("ellipse", _ellipse)
    piece = vessel.thrusters[0].regions[0]
    assert piece.planar and 0.0 < piece.approximation_error_n <= 0.05
    assert piece.contains(np.zeros(2)) and piece.contains(np.array([2.49, 0.0]))
    assert not piece.contains(np.array([2.51, 0.0]))
    bad = yaml.safe_load(VESSEL_TEXT)
    bad["thrusters"][0]["regions"][0]["max_error"] = 9.0
    with pytest.raises(ValueError, match=r"bow_azimuth.*ellipse: need"):
        parse_vessel(bad)


def test_an_unregistered_shape_is_refused_by_name():
    data = yaml.safe_load(VESSEL_TEXT)
    data["thrusters"][0]["regions"][0]["shape"] = "ellipse_unknown"
    with pytest.raises(ValueError, match=r"unknown shape 'ellipse_unknown' \(segment, sector, disk, polygon"):
        parse_vessel(data)


@pytest.mark.parametrize("search", ["bounded", "branch_and_bound"])
def test_the_searches_equal_enumeration_and_clarabel_on_the_new_shape(vessel, search):
    taus = np.random.default_rng(20261222).uniform([-9.0, -9.0, -3.0], [9.0, 9.0, 3.0], size=(300, 3))
    enumerate_ = ThrustAllocator(vessel, solver="daqp", search="enumerate")
    searched = ThrustAllocator(vessel, solver="daqp", search=search)
    w = paper_weights(3)
    gaps = []
    for k, tau in enumerate(taus):
        a, b = enumerate_.allocate(tau), searched.allocate(tau)
        assert (a.status, b.status) == (STATUS_OPTIMAL, STATUS_OPTIMAL), b.status_text
        assert abs(b.cost - a.cost) <= 1e-9 * max(abs(a.cost), 1.0)
        assert b.max_violation_n <= 1e-9
        if k % 10 == 0:  # Clarabel over every combination, from the paper's inequality rows
            reference = solve_reference(vessel, tau, w.p_diag, w.q_diag, w.beta)[0]
            gaps.append(abs(b.cost - reference) / max(abs(reference), 1.0))
    assert max(gaps) <= 1e-6


def test_the_plant_and_the_rate_aware_allocator_keep_the_new_piece(vessel):
    bank = ThrusterBank(vessel, vessel_dynamics(vessel))
    allocator = ThrustAllocator(vessel, solver="daqp", dynamics=list(vessel_dynamics(vessel)), dt=0.01)
    assert allocator.rate_limits
    piece = vessel.thrusters[0].regions[0]
    for k in range(400):
        tau = np.array([3.0 * math.sin(0.01 * k), 4.0 * math.cos(0.013 * k), 0.8])
        result = allocator.allocate(tau)
        assert piece.constraint_violation(result.u[0]) <= 1e-9
        bank.command(result.u, result.pieces)
        bank.advance(0.01)
        assert piece.constraint_violation(bank.actual[0]) <= 1e-9
        np.testing.assert_allclose(bank.actual, result.delivered, atol=1e-9)
