"""Rate-aware allocation: the plant delivers what the allocator planned, the search stays exact over
what each thruster can reach, and the sets are the model's (reachable.py, actuator_model.py)."""

import math

import numpy as np
import pytest

from marine_common.actuator_model import ThrusterDynamics
from marine_common.thrust_regions import PolygonRegion, SegmentRegion
from marine_common.vessel import default_vessel_path, load_vessel, vessel_path
from marine_sim.actuators import ThrusterBank
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.reach.reachable import RATE_SIDES, ReachableSets, polygon_is_empty
from thrust_allocator.status import STATUS_OPTIMAL
from thrust_allocator.supervision.fault_detection import FaultDetector
from thrust_allocator.testing.reference_qp import solve_standard_form

VESSEL = load_vessel(default_vessel_path())
SIX = load_vessel(vessel_path("six_thrusters"))
DYNAMICS = [t.dynamics for t in VESSEL.thrusters]  # the vessel file's: lag 0.24 s, 1.2 s to full thrust
DT = 0.01


def _walk(count, seed, scale=(6.0, 6.0, 2.5)):
    """A seeded random walk of tau (N, N, Nm) that keeps crossing between the combinations."""
    rng = np.random.default_rng(seed)
    steps = rng.normal(0.0, [0.15, 0.15, 0.06], size=(count, 3))
    return np.clip(np.cumsum(steps, axis=0), -np.array(scale), np.array(scale))


def _rate_aware(vessel=VESSEL, dynamics=DYNAMICS, **kwargs):
    return ThrustAllocator(vessel, dynamics=dynamics, dt=DT, **kwargs)


@pytest.mark.parametrize("solver", ["daqp", "osqp"])
def test_the_plant_delivers_what_the_allocator_planned(solver):
    allocator = _rate_aware(solver=solver, switching_penalty=0.5)
    bank = ThrusterBank(VESSEL, DYNAMICS)  # the plant's thrusters
    gaps, changes = [], 0
    for tau in _walk(600, 3):
        result = allocator.allocate(tau)
        assert result.status == STATUS_OPTIMAL, result.status_text
        assert bank.command(result.u, result.pieces) == 0  # every setpoint inside its piece
        bank.advance(DT)
        np.testing.assert_allclose(bank.actual, result.delivered, atol=1e-9)
        gaps.append(np.abs(bank.generalized_force() - result.tau_achieved).max())
    changes = sum(allocator.actual.mode_changes)
    print(f"\n{solver}: max |applied - planned| {max(gaps):.1e}, mode changes {changes}")
    assert max(gaps) <= 1e-6
    assert changes >= 2  # the walk took a propeller astern and back


@pytest.mark.parametrize("vessel", [VESSEL, SIX], ids=["cybership2", "six_thrusters"])
def test_bounded_search_equals_enumeration_over_what_is_reachable(vessel):
    dynamics = [ThrusterDynamics(0.24, 6.0, 40.0) for _ in vessel.thrusters]
    enumerate_ = _rate_aware(vessel, dynamics, solver="daqp", search="enumerate")
    bounded = _rate_aware(vessel, dynamics, solver="daqp", search="bounded")
    gaps, qps, closed = [], [], 0
    for tau in _walk(400, 11, (8.0, 8.0, 3.0)):
        a, b = enumerate_.allocate(tau), bounded.allocate(tau)
        gaps.append(abs(b.cost - a.cost) / max(abs(a.cost), 1e-12))
        qps.append(b.qp_solves)
        closed += len(enumerate_.combinations) - a.qp_solves  # left out by geometry, never solved
        # Both go on from the enumeration's answer (an exact tie may pick another combination).
        bounded.actual.actual[:] = enumerate_.actual.actual
        bounded._previous_k = a.combination - 1
    print(f"\n{vessel.name}: max relative cost gap {max(gaps):.1e}, QPs {np.mean(qps):.2f}, left out {closed}")
    assert max(gaps) <= 1e-9
    assert closed > 0 and min(qps) == 1


def test_clarabel_agrees_with_the_rate_aware_qp():
    allocator = _rate_aware(solver="daqp", search="enumerate")
    checked = 0
    for step, tau in enumerate(_walk(400, 5)):
        result = allocator.allocate(tau)
        if step % 40:
            continue
        solver = allocator._search.solvers[result.pieces]
        lower, upper, matrix = solver.rows_and_bounds()
        lower, upper = lower.copy(), upper.copy()
        lower[:3] = upper[:3] = tau
        form = solver.form
        reference = solve_standard_form(form.hessian, form.gradient, matrix, lower, upper)
        # The allocator reports eq. (38)'s cost (U'PU + S'QS + beta ubar) of the delivered forces.
        assert result.cost == pytest.approx(reference, rel=1e-6, abs=1e-8)
        checked += 1
    assert checked == 10


def test_a_reversal_runs_through_the_origin():
    # Both propellers at 3 N ahead are asked for astern thrust: a reverse piece is out of reach until
    # the force is within the force rate of zero (6.67 N/s x 0.01 s); the force decays at the lag's
    # pace (setpoint zero) or the rate's, and only then does the shaft reverse.
    allocator = _rate_aware(solver="daqp")
    allocator.actual.actual[1:] = [3.0, 0.0]
    r = DYNAMICS[1].max_step_n(DT)
    pieces, forces = [], []
    for _ in range(300):
        result = allocator.allocate(np.array([-3.0, 0.0, 0.0]))
        pieces.append(result.pieces[1])
        forces.append(result.delivered[1].copy())
    first = pieces.index(1)
    assert 10 < first < 300 and all(p == 1 for p in pieces[first:])
    before = forces[first - 1]
    assert np.hypot(*before) <= r + 1e-12  # within reach of the origin
    steps = np.linalg.norm(np.diff(np.array(forces), axis=0), axis=1)
    assert steps.max() <= r * (1 + 1e-12)
    assert forces[-1][0] < -0.5  # astern thrust, on the reverse axis
    assert abs(forces[-1][1]) <= 1e-12
    assert allocator.actual.mode_changes[1:] == [1, 1]  # one reversal each, counted once


def test_from_astern_the_forward_sector_holds_only_the_origin():
    sets = ReachableSets(VESSEL.thrusters, DYNAMICS, DT)
    actual = np.zeros((3, 2))
    actual[2] = [-0.05, 0.0]  # astern, within the rate of zero
    rows = sets.step(actual)
    assert rows.empty[2] == [False, False]
    block = sets.blocks[(2, 0)]
    normals = sets.normals[block].copy()
    normals[sets.kinds[block] == 4] = rows.cones[2]
    hi = rows.hi[block]
    assert np.all(normals @ np.zeros(2) <= hi + 1e-12)  # the origin is in the forward set
    for point in ([0.01, 0.0], [0.0, 0.01], [0.01, 0.005]):  # nothing else, so near the origin
        assert np.any(normals @ np.array(point) > hi + 1e-12), point
    actual[2] = [-0.5, 0.0]  # farther astern than the rate reaches: the sector is out of reach
    assert sets.step(actual).empty[2] == [True, False]


def test_the_sets_by_hand():
    # A segment along +y from -6 to 6 N (a tunnel), lag alpha, rate r, actual a = (0.3, 2): the axis
    # row's interval is [-6, 6] cut by (1 - alpha) d.a + alpha [-6, 6] and d.a -/+ sqrt(r^2 - 0.3^2).
    dyn = ThrusterDynamics(time_constant_s=0.1, force_rate_n_per_s=50.0)
    alpha, r = 1.0 - math.exp(-0.1), 0.5
    from marine_common.vessel import Thruster

    tunnel = Thruster("t", "fixed", np.zeros(2), (SegmentRegion("fixed", 90.0, -6.0, 6.0),), dyn)
    sector = PolygonRegion("s", np.array([[0.0, 0.0], [4.0, -1.0], [4.0, 1.0]]))
    rudder = Thruster("p", "propeller_rudder", np.zeros(2), (sector,), dyn)
    sets = ReachableSets([tunnel, rudder], [dyn, dyn], 0.01)
    actual = np.array([[0.3, 2.0], [2.0, 0.0]])
    rows = sets.step(actual)
    axis = sets.blocks[(0, 0)].start + 1
    expected_hi = min(6.0, (1 - alpha) * 2.0 + alpha * 6.0, 2.0 + math.sqrt(r * r - 0.09))
    expected_lo = max(-6.0, (1 - alpha) * 2.0 - alpha * 6.0, 2.0 - math.sqrt(r * r - 0.09))
    assert rows.hi[axis] == pytest.approx(expected_hi) and rows.lo[axis] == pytest.approx(expected_lo)
    # The sector's edge x <= 4 (row (1, 0), b = 4) at a = (2, 0): min(4, 4 alpha + (1 - alpha) 2).
    block = sets.blocks[(1, 0)]
    edge = block.start + int(np.flatnonzero(np.all(np.isclose(sets.normals[block], [1.0, 0.0]), axis=1))[0])
    assert rows.hi[edge] == pytest.approx(4.0 * alpha + (1 - alpha) * 2.0)
    # The rate polygon: RATE_SIDES rows m.(f - a) <= r cos(pi / RATE_SIDES).
    disc = block.start + 3 + np.arange(RATE_SIDES)
    np.testing.assert_allclose(rows.hi[disc], sets.normals[disc] @ actual[1] + r * math.cos(math.pi / RATE_SIDES))
    # Without the limits only the shape stays: the sector's sides through the origin.
    assert np.all(np.isinf(rows.relaxed_hi[disc])) and np.isinf(rows.relaxed_hi[edge])
    # Too far across its axis for the rate: a segment holds nothing within reach.
    assert sets.step(np.array([[0.6, 2.0], [2.0, 0.0]])).empty[0] == [True]


def test_polygon_emptiness_by_hand():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert not polygon_is_empty(np.array([[1.0, 0.0]]), np.array([0.5]), square)
    assert polygon_is_empty(np.array([[1.0, 0.0]]), np.array([-0.1]), square)
    assert not polygon_is_empty(np.array([[1.0, 0.0], [-1.0, 0.0]]), np.array([0.5, -0.5]), square)  # a line
    assert polygon_is_empty(np.array([[1.0, 1.0], [-1.0, -1.0]]), np.array([0.5, -0.6]), square)
    assert not polygon_is_empty(np.array([[1.0, 0.0]]), np.array([np.inf]), square)


def test_the_rate_rows_are_limits_the_anti_windup_sees():
    # From rest, 6 N ahead is easily attainable but not within one step: what the rate holds back is
    # limit-caused shortfall (B f - B f_free), not slack of the weights.
    allocator = _rate_aware(solver="daqp")
    result = allocator.allocate(np.array([6.0, 0.0, 0.0]))
    assert np.hypot(*result.delivered[1]) <= DYNAMICS[1].max_step_n(DT) + 1e-12
    assert result.limit_shortfall[0] < -5.0
    np.testing.assert_allclose(result.limit_shortfall, result.slack, atol=0.05)


def test_a_mode_time_holds_a_thruster_in_its_mode():
    dynamics = [ThrusterDynamics(0.0, 50.0)] + [ThrusterDynamics(0.0, 50.0, min_mode_time_s=0.5)] * 2
    allocator = _rate_aware(dynamics=dynamics, solver="daqp")
    times, count = [], 0
    for k in range(300):
        tau = np.array([2.0 if (k // 10) % 2 else -2.0, 0.0, 0.0])  # astern and ahead every 0.1 s
        allocator.allocate(tau)
        if allocator.actual.mode_changes[1] > count:  # a change: thrust >= 0.01 N in the other piece
            count = allocator.actual.mode_changes[1]
            times.append(k * DT)
    assert len(times) >= 3 and np.diff(times).min() >= 0.5 - 1e-9


def test_a_reconfiguration_keeps_the_actual_forces():
    from marine_common.thruster_health import with_capacity

    allocator = _rate_aware(solver="daqp")
    for tau in _walk(50, 2):
        allocator.allocate(tau)
    failed = with_capacity(VESSEL, {"main_port": 0.0})
    again = ThrustAllocator(failed, dynamics=[t.dynamics for t in failed.thrusters], dt=DT, solver="daqp")
    again.take_state(allocator)
    np.testing.assert_array_equal(again.actual.actual[[0, 2]], allocator.actual.actual[[0, 2]])
    np.testing.assert_array_equal(again.actual.actual[1], [0.0, 0.0])  # a failed thruster gives nothing
    result = again.allocate(np.array([1.0, 0.5, 0.0]))
    assert result.status == STATUS_OPTIMAL and np.array_equal(result.delivered[1], [0.0, 0.0])


def test_fault_detection_takes_a_lagging_thruster_for_a_whole_one():
    # The detector compares what the plant applied with B times the predicted actual forces: a lag
    # is no fault; a stuck thruster still is.
    allocator = _rate_aware(solver="daqp")
    bank = ThrusterBank(VESSEL, DYNAMICS)
    detector = FaultDetector(VESSEL, 0.05, 10)
    for tau in _walk(200, 7):
        result = allocator.allocate(tau)
        bank.command(result.u, result.pieces)
        bank.advance(DT)
        assert detector.observe(result.delivered, bank.generalized_force()) is None
    from marine_sim.faults import ThrusterFault

    bank.set_fault(0, ThrusterFault("stuck_zero", fixed_n=np.zeros(2)))
    named = None
    for _ in range(200):
        result = allocator.allocate(np.array([0.0, 3.0, 1.0]))
        bank.command(result.u, result.pieces)
        bank.advance(DT)
        named = named or detector.observe(result.delivered, bank.generalized_force())
    assert named == "tunnel"


def test_rate_limits_need_a_search_over_whole_pieces():
    with pytest.raises(ValueError, match="branch_and_bound"):
        _rate_aware(search="branch_and_bound")
    # Without dynamics there is nothing to plan: the paper's QP.
    assert not ThrustAllocator(VESSEL, dynamics=[ThrusterDynamics()] * 3).rate_limits
    assert not _rate_aware(rate_limits=False).rate_limits


def test_the_bounds_at_each_steps_rows_never_exceed_the_optimum():
    # Weak duality at rows that change every step: every combination's bound, at this step's
    # bounds and cone, is at most its optimum there (DAQP from a cold start on the same rows).
    from thrust_allocator.qp.solvers import RobustQp

    allocator = _rate_aware(solver="daqp", search="bounded")
    rows = allocator._sets.rows
    exact = [RobustQp(form) for form in allocator.forms]
    checked = tight = 0
    for step, tau in enumerate(_walk(200, 17)):
        chosen = allocator.allocate(tau).combination - 1
        if step % 10:
            continue
        bounds = rows.lower_bounds(list(range(len(allocator.forms))))
        assert not np.isnan(bounds).any()  # a bound or none (-inf)
        for k, solver in enumerate(exact):
            if not np.isfinite(bounds[k]):
                continue
            rows.prepare(k, solver)
            sol = solver.solve(tau)
            if sol.ok:  # a closed combination has no point: its QP is infeasible
                assert bounds[k] <= sol.objective * (1 + 1e-9) + 1e-9, (step, k)
                checked += 1
                cone = rows.dual._changing[k]
                if k == chosen and not np.abs(sol.y[cone]).any():
                    # its multipliers are this step's and none is dropped: the bound is the optimum
                    assert bounds[k] == pytest.approx(sol.objective, rel=1e-6, abs=1e-9), (step, k)
                    tight += 1
    assert checked > 20 and tight > 5


def test_a_lower_side_held_by_the_lag_is_a_limit_too():
    # The tunnel thruster at +3 N is asked for sway the other way: its force can fall only at the
    # rate's pace (the axis row's lower side), which the anti-windup must see. Both propellers are
    # out (their piece the origin: shape, no limit), so that no other row binds.
    from marine_common.actuator_model import NO_DYNAMICS
    from marine_common.thruster_health import with_capacity

    tunnel_only = with_capacity(VESSEL, {"main_port": 0.0, "main_starboard": 0.0})
    allocator = _rate_aware(tunnel_only, [DYNAMICS[0], NO_DYNAMICS, NO_DYNAMICS], solver="daqp")
    allocator.actual.actual[0] = [0.0, 3.0]
    result = allocator.allocate(np.array([0.0, -3.0, -3.4]))
    assert result.delivered[0][1] > 2.5  # still most of its 3 N
    assert result.limit_shortfall[1] > 2.0


def test_a_reversal_from_a_force_across_the_axis_is_delivered_as_planned():
    # Ahead with a little rudder (0.02 N across the axis), within the rate of zero: the reverse piece
    # is in reach, and its setpoint follows along the axis only (no force across a segment's axis);
    # the plant delivers exactly the reverse force planned.
    allocator = _rate_aware(solver="daqp")
    bank = ThrusterBank(VESSEL, DYNAMICS)
    for thrusters in (allocator.actual.actual, bank.actual):
        thrusters[1:] = [0.03, 0.02]
    bank.pieces = [0, 0, 0]
    result = allocator.allocate(np.array([-3.0, 0.0, 0.0]))
    assert result.pieces[1:] == (1, 1)
    assert bank.command(result.u, result.pieces) == 0
    bank.advance(DT)
    np.testing.assert_allclose(bank.actual, result.delivered, atol=1e-12)
    assert result.delivered[1][0] < 0.0 and result.delivered[1][1] == 0.0


def test_rate_unaware_the_prediction_is_the_plants_response():
    # The paper's QP with the dynamics only predicted: the setpoints may ask a rudder to turn faster
    # than it can; the predicted actual forces are what the plant's thrusters give, turn rate and all.
    allocator = _rate_aware(solver="daqp", rate_limits=False)
    bank = ThrusterBank(VESSEL, DYNAMICS)
    for tau in _walk(300, 23):
        result = allocator.allocate(tau)
        bank.command(result.u, result.pieces)
        bank.advance(DT)
        np.testing.assert_allclose(bank.actual, result.delivered, atol=1e-12)


def test_a_reconfiguration_keeps_the_modes_of_the_thrusters_left():
    from marine_common.thruster_health import with_capacity

    allocator = _rate_aware(solver="daqp")
    for tau in _walk(400, 3):
        allocator.allocate(tau)
    before = allocator.actual
    assert sum(before.mode_changes) > 0
    derated = with_capacity(VESSEL, {"tunnel": 0.0})  # the tunnel thruster fails: the propellers go on
    again = ThrustAllocator(derated, dynamics=[t.dynamics for t in derated.thrusters], dt=DT, solver="daqp")
    again.take_state(allocator)
    for i in (1, 2):
        assert again.actual.mode[i] == before.mode[i] and again.actual.changed_at[i] == before.changed_at[i]
        assert again.actual.mode_changes[i] == before.mode_changes[i]
    assert again.actual.step == before.step


def test_dynamics_are_one_per_thruster():
    with pytest.raises(ValueError, match=r"one per thruster \(3\), got 2"):
        ThrustAllocator(VESSEL, dynamics=DYNAMICS[:2])
