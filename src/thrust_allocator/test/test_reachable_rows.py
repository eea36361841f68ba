"""The rate-aware rows row by row (reachable.py): what is a limit, the turn-rate cone in every
direction, the mode-time hold, and thrusters with a lag only or with small rates."""

import math

import numpy as np
import pytest

from marine_common.actuator_model import ThrusterDynamics, respond
from marine_common.vessel import default_vessel_path, load_vessel, vessel_path
from thrust_allocator.allocator import STATUS_OPTIMAL, ThrustAllocator
from thrust_allocator.reachable import CONE, DISC, EDGE, SEG_AXIS, SEG_NORMAL, ReachableSets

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
