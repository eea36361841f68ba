"""The rate-aware rows row by row (reachable.py): what is a limit, the turn-rate cone in every
direction, the mode-time hold, and thrusters with a lag only or with small rates."""

import math

import numpy as np
import pytest

from marine_common.actuator_model import TURN_THRESHOLD_N, ThrusterDynamics, respond
from marine_common.thrust_regions import PolygonRegion, sector_vertices
from marine_common.vessel import Thruster, default_vessel_path, load_vessel, vessel_path
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.reach.reachable import (
    CONE,
    DISC,
    EDGE,
    RATE_SIDES,
    SEG_AXIS,
    SEG_NORMAL,
    ReachableSets,
    polygon_is_empty,
    rate_normals,
)
from thrust_allocator.status import STATUS_OPTIMAL

VESSEL = load_vessel(default_vessel_path())
AZIMUTH = load_vessel(vessel_path("cybership2_azimuth"))
DT = 0.01


def reach_of(vessel, dynamics=None) -> ReachableSets:
    return ReachableSets(vessel.thrusters, dynamics or [t.dynamics for t in vessel.thrusters], DT)


def rotated(v, angle_rad: float) -> np.ndarray:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def test_the_relaxed_bounds_drop_exactly_the_limits_and_keep_the_shape():
    # Shape: a side through the origin (a sector's rudder sides, a reverse segment's zero end, a
    # segment's zero-width pair), with the lag's share of it: s(f) = a + (f - a) / alpha on the side's
    # inner half-plane, n.f <= (1 - alpha) n.a (>= for a lower side). Limits: every side away from the
    # origin (arcs, thrust limits), the rate disc, the turn cone. The relaxed bounds keep the first and
    # drop the second.
    reach = reach_of(VESSEL)
    actual = np.array([[0.0, 1.0], [3.0, 0.5], [-2.0, 0.0]])  # tunnel, port ahead, starboard astern
    rows = reach.step(actual)
    alpha = [t.dynamics.lag_fraction(DT) for t in VESSEL.thrusters]
    kept_hi = kept_lo = dropped = 0
    for row, kind in enumerate(reach.kinds.tolist()):
        i = int(reach.owner[row])
        lagged = (1.0 - alpha[i]) * float(reach.normals[row] @ actual[i])  # the lag's share at the origin
        if kind == SEG_NORMAL:  # no force across a segment's axis: 0 = 0, shape
            assert rows.relaxed_lo[row] == rows.relaxed_hi[row] == 0.0
            continue
        if kind in (EDGE, SEG_AXIS) and reach.hi[row] == 0.0:
            assert rows.relaxed_hi[row] == pytest.approx(min(0.0, lagged), abs=1e-15), (row, kind)
            kept_hi += 1
        else:
            assert rows.relaxed_hi[row] == math.inf, (row, kind)
            dropped += 1
        if kind == SEG_AXIS and reach.lo[row] == 0.0:
            assert rows.relaxed_lo[row] == pytest.approx(max(0.0, lagged), abs=1e-15), (row, kind)
            kept_lo += 1
        else:
            assert rows.relaxed_lo[row] == -math.inf, (row, kind)
    assert kept_hi >= 4 and kept_lo == 2 and dropped > 16  # rudder sides; reverse zero ends; arcs, discs
    assert {EDGE, SEG_AXIS, DISC, CONE} <= set(reach.kinds.tolist())


def test_the_limit_caused_shortfall_comes_only_from_a_limit_that_binds():
    # Held from rest, a demand the thrusters reach after a while: the shortfall is reported while the
    # rates bind (the first steps) and is zero once the plan no longer sits on a limit.
    allocator = ThrustAllocator(VESSEL, dynamics=[t.dynamics for t in VESSEL.thrusters], dt=DT, solver="daqp")
    reported = []
    for _ in range(200):
        result = allocator.allocate(np.array([3.0, 1.5, 0.3]))
        assert result.status == STATUS_OPTIMAL
        reported.append(bool(np.any(result.limit_shortfall != 0.0)))
    assert reported[0] and not reported[-1]
    first_free = reported.index(False)
    assert 10 < first_free < 200 and not any(reported[first_free + 20 :])


@pytest.mark.parametrize("a", [(3.0, 4.0), (0.0, 3.0), (-2.0, 1.0), (-1.0, -4.0), (2.0, -0.5)])
def test_the_turn_cone_holds_the_actual_force_and_a_turn_up_to_the_rate_and_not_beyond(a):
    reach = reach_of(AZIMUTH)
    i = 2  # the azimuth thruster: its one piece, a disc
    actual = np.zeros((3, 2))
    actual[i] = a
    rows = reach.step(actual)
    cone = rows.cones[i]
    assert cone is not None and np.all(np.isfinite(cone))
    theta = math.radians(AZIMUTH.thrusters[i].dynamics.angle_rate_deg_per_s) * DT
    a = np.array(a)
    inside = [a, rotated(a, 0.99 * theta), rotated(a, -0.99 * theta), 0.5 * a]
    for f in inside:
        assert np.all(cone @ f <= 1e-12), f
    for f in (rotated(a, theta + math.radians(0.5)), rotated(a, -theta - math.radians(0.5))):
        assert np.any(cone @ f > 1e-6), f
    # The cone rows of its piece are bounded at zero; none without a force to keep the direction of.
    block = reach.blocks[(i, 0)]
    cone_rows = np.flatnonzero(reach.kinds[block] == CONE) + block.start
    assert cone_rows.size == 2 and np.all(rows.hi[cone_rows] == 0.0)
    assert reach.step(np.zeros((3, 2))).cones[i] is None


def test_the_mode_time_hold_closes_exactly_the_pieces_not_allowed():
    reach = reach_of(VESSEL)
    rest = np.zeros((3, 2))
    assert reach.step(rest).empty == [[False], [False, False], [False, False]]
    held = reach.step(rest, [{0}, {1}, {0, 1}])  # port held astern, starboard free
    assert held.empty == [[False], [True, False], [False, False]]
    held = reach.step(rest, [{0}, {0}, {1}])
    assert held.empty == [[False], [False, True], [True, False]]


@pytest.mark.parametrize(
    "dynamics",
    [ThrusterDynamics(0.24, 0.0, 41.8), ThrusterDynamics(0.24, 0.8, 0.9), ThrusterDynamics(0.24, 0.0, 0.0)],
    ids=["lag and turn, no force rate", "small rates", "lag only"],
)
def test_a_thruster_with_a_lag_only_or_small_rates_delivers_its_plan_and_keeps_its_turn(dynamics):
    vessel = AZIMUTH
    dyns = [dynamics] * len(vessel.thrusters)
    reach = reach_of(vessel, dyns)
    i = 2
    block = reach.blocks[(i, 0)]
    kinds = reach.kinds[block].tolist()
    assert kinds.count(DISC) == (16 if dynamics.force_rate_n_per_s > 0.0 else 0)
    assert kinds.count(CONE) == (2 if dynamics.angle_rate_deg_per_s > 0.0 else 0)
    allocator = ThrustAllocator(vessel, dynamics=dyns, dt=DT, solver="daqp")
    actual = np.zeros((len(vessel.thrusters), 2))
    limit = dynamics.max_turn_rad(DT)
    rng = np.random.default_rng(5)
    tau = np.zeros(3)
    for _ in range(300):
        tau = np.clip(tau + rng.normal(0.0, [0.2, 0.2, 0.08]), [-5, -5, -2], [5, 5, 2])
        result = allocator.allocate(tau)
        assert result.status == STATUS_OPTIMAL, result.status_text
        for k, thruster in enumerate(vessel.thrusters):
            regions = thruster.regions
            got = respond(actual[k], result.u[k], regions[result.pieces[k]], regions, dyns[k], thruster.turnable, DT)
            np.testing.assert_allclose(got, result.delivered[k], atol=1e-7)
        a, f = actual[i], result.delivered[i]
        if math.hypot(*a) > 1e-6 and math.hypot(*f) > 1e-6:
            turn = abs(math.remainder(math.atan2(f[1], f[0]) - math.atan2(a[1], a[0]), 2 * math.pi))
            assert turn <= limit + 1e-7
        actual = result.delivered.copy()


def test_the_force_rate_polygon_is_the_regular_one_inscribed_in_the_disc():
    # Every direction's support is between cos(pi / 16) and 1: the rows reach the inscribed 16-gon
    # and never cut inside it, nor leave a direction unbounded.
    normals = rate_normals()
    assert normals.shape == (RATE_SIDES, 2)
    np.testing.assert_allclose(np.hypot(normals[:, 0], normals[:, 1]), 1.0, atol=1e-15)
    phi = np.linspace(0.0, 2.0 * math.pi, 721)
    support = (normals @ np.vstack([np.cos(phi), np.sin(phi)])).max(axis=0)
    assert support.min() >= math.cos(math.pi / RATE_SIDES) - 1e-12 and support.max() <= 1.0 + 1e-12


def _lp_empty(normals: np.ndarray, bounds: np.ndarray, vertices: np.ndarray, margin: float) -> bool:
    """Whether the polygon cut by normals . u <= bounds + margin is empty, by a linear program."""
    from scipy.optimize import linprog

    nxt = np.roll(vertices, -1, axis=0)
    edge_a = np.column_stack([nxt[:, 1] - vertices[:, 1], vertices[:, 0] - nxt[:, 0]])
    edge_b = vertices[:, 0] * nxt[:, 1] - nxt[:, 0] * vertices[:, 1]
    finite = np.isfinite(bounds)
    a = np.vstack([edge_a, normals[finite]])
    b = np.concatenate([edge_b + margin * np.hypot(edge_a[:, 0], edge_a[:, 1]), bounds[finite] + margin])
    return linprog(np.zeros(2), A_ub=a, b_ub=b, bounds=[(None, None)] * 2, method="highs").status == 2


def test_polygon_emptiness_agrees_with_a_linear_program():
    # Regular polygons cut by one to four random half-planes, an unbounded one among them: wherever
    # the answer does not sit within 1e-7 of the boundary, the clipping gives the LP's answer.
    rng = np.random.default_rng(5)
    checked = {True: 0, False: 0}
    for _ in range(400):
        k = int(rng.integers(3, 9))
        angles = rng.uniform(0.0, 2.0 * math.pi) + np.arange(k) * 2.0 * math.pi / k
        vertices = rng.uniform(-1.0, 1.0, 2) + rng.uniform(0.5, 2.0) * np.column_stack([np.cos(angles), np.sin(angles)])
        cuts = int(rng.integers(1, 5))
        phi = rng.uniform(0.0, 2.0 * math.pi, cuts)
        normals = np.column_stack([np.cos(phi), np.sin(phi)])
        bounds = normals @ rng.uniform(-1.5, 1.5, 2) + rng.uniform(-1.0, 1.0, cuts)
        bounds[rng.integers(cuts)] = np.inf if cuts > 1 else bounds[0]
        got = polygon_is_empty(normals, bounds, vertices)
        if not _lp_empty(normals, bounds, vertices, -1e-7):
            assert not got  # room inside the cuts: not empty
            checked[False] += 1
        elif _lp_empty(normals, bounds, vertices, 1e-7):
            assert got
            checked[True] += 1
    assert min(checked.values()) > 50, checked


def test_five_cuts_of_a_triangle_leave_what_a_linear_program_finds():
    # Found by a search of 200000 random cases: each cut's new corners must come in the polygon's
    # own order, or a later cut loses the corner that holds the answer.
    vertices = np.array([[-0.405, 0.108], [0.123, -1.597], [1.335, -0.287]])
    normals = np.array([[-0.963, -0.269], [-0.898, 0.439], [0.718, 0.696], [0.977, -0.213], [-0.361, -0.933]])
    bounds = np.array([0.042, -0.461, 1.379, 0.462, -0.007])
    assert not _lp_empty(normals, bounds, vertices, -1e-3)
    assert not polygon_is_empty(normals, bounds, vertices)


def test_an_unbounded_row_does_not_hide_the_rows_after_it():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert polygon_is_empty(np.array([[1.0, 0.0], [1.0, 0.0]]), np.array([np.inf, -0.5]), square)


def test_a_segment_at_exactly_the_force_rate_from_the_actual_force_holds_one_point():
    # Astern of the reverse axis by exactly r: the rate leaves one point on the axis, f = (d.a) d.
    reach = reach_of(VESSEL)
    i = 1  # main_port: its reverse piece is the segment astern
    r = reach.radius[i]
    actual = np.zeros((3, 2))
    actual[i] = (-1.0, r)
    rows = reach.step(actual)
    assert not rows.empty[i][1]
    axis = reach.blocks[(i, 1)].start + 1
    assert rows.lo[axis] == rows.hi[axis] == 1.0


@pytest.mark.parametrize(("rate_deg_s", "inside_deg", "outside_deg"), [(2000.0, 15.0, 25.0), (12000.0, 80.0, 100.0)])
def test_a_fast_turn_keeps_its_cone_and_past_90_deg_a_half_plane(rate_deg_s, inside_deg, outside_deg):
    # 20 deg a step: the cone of 20 deg; 120 deg a step: the half-plane f.e >= 0 (the cone's convex part).
    dynamics = [t.dynamics for t in AZIMUTH.thrusters]
    dynamics[2] = ThrusterDynamics(force_rate_n_per_s=6.67, angle_rate_deg_per_s=rate_deg_s)
    reach = reach_of(AZIMUTH, dynamics)
    actual = np.zeros((3, 2))
    actual[2] = a = np.array([3.0, 4.0])
    cone = reach.step(actual).cones[2]
    for sign in (1.0, -1.0):
        assert np.all(cone @ rotated(a, sign * math.radians(inside_deg)) <= 1e-12)
        assert np.any(cone @ rotated(a, sign * math.radians(outside_deg)) > 1e-6)


def test_the_turn_cone_holds_from_a_force_of_exactly_the_threshold():
    # As the actuator model: below TURN_THRESHOLD_N a force has no direction to keep, at it it has.
    reach = reach_of(AZIMUTH)
    actual = np.zeros((3, 2))
    actual[2] = (TURN_THRESHOLD_N, 0.0)
    cone = reach.step(actual).cones[2]
    assert cone is not None
    assert np.any(cone @ np.array([0.0, 1.0]) > 0.0)  # a quarter turn in one step is refused


def test_a_thruster_that_cannot_turn_gets_no_cone_whatever_its_angle_rate():
    # The vessel format allows any shape for any type: a fixed thruster with a polygon piece and an
    # angle rate has no cone rows, and its step sets none (the model does not turn it either).
    propeller = VESSEL.thrusters[1]
    fixed = Thruster("fixed_sector", "fixed", propeller.position_m, propeller.regions, propeller.dynamics)
    reach = ReachableSets([fixed], [propeller.dynamics], DT)
    rows = reach.step(np.array([[-0.03, 0.0]]))
    assert rows.cones == [None] and not any(rows.empty[0])


def test_the_turn_cone_alone_closes_a_piece_the_rate_and_the_lag_leave_open():
    # Two sectors of 8 N: astern (25 deg either side) and to port (60 deg either side of -y). From
    # 0.1 N astern, the port sector holds forces within the rate and the lag (0.044 N forward of a,
    # 0.03 N to port: 34 deg off a), but none within the turn of 0.42 deg a step, and the origin is
    # beyond the rate: nothing is reachable there.
    dynamics = ThrusterDynamics(time_constant_s=0.24, force_rate_n_per_s=6.67, angle_rate_deg_per_s=41.8)
    astern = PolygonRegion("astern", sector_vertices(0.0, 25.0, 8.0, 0.01)[0])
    port = PolygonRegion("port", sector_vertices(-90.0, 60.0, 8.0, 0.01)[0])
    thruster = Thruster("two_sectors", "rotatable", np.zeros(2), (astern, port), dynamics)
    reach = ReachableSets([thruster], [dynamics], DT)
    rows = reach.step(np.array([[-0.1, 0.0]]))
    assert rows.empty == [[False, True]]
    block = reach.blocks[(0, 1)]
    without_cone = np.where(reach.kinds[block] == CONE, np.inf, rows.hi[block])
    assert not polygon_is_empty(reach.normals[block], without_cone, port.vertices)  # the cone decides
