import numpy as np
import pytest
from solver_stubs import FailingQp, fail_combination, fail_everything

from marine_common.polar import polar_setpoint
from marine_common.vessel import default_vessel_path, load_vessel
from thrust_allocator.allocator import ThrustAllocator
from thrust_allocator.qp.problem import AllocationWeights, QpForm, combinations, paper_weights
from thrust_allocator.status import (
    STATUS_FALLBACK_PREVIOUS,
    STATUS_FALLBACK_PROJECTED,
    STATUS_OPTIMAL,
    STATUS_SUBOPTIMAL,
    STATUS_UNCONSTRAINED,
)

VESSEL = load_vessel(default_vessel_path())


def test_table3_order():
    combos = combinations(VESSEL)
    assert [c.number for c in combos] == [1, 2, 3, 4]
    planar = [tuple(r.planar for r in c.regions) for c in combos]
    assert planar == [
        (False, True, True),  # 1: line, sector, sector
        (False, True, False),  # 2: line, sector, line
        (False, False, True),  # 3: line, line, sector
        (False, False, False),  # 4: line, line, line
    ]
    assert combos[1].modes == ("fixed", "forward", "reverse")


def test_standard_form_is_eq38():
    form = QpForm(VESSEL.configuration_matrix, combinations(VESSEL)[0], paper_weights(3))
    z = np.concatenate([np.arange(6) * 0.1, [0.1, -0.2, 0.3], [0.5]])
    u, s = z[:6], z[6:9]
    # 0.5 z' H z + g' z is the paper's objective U'PU + S'QS + beta ubar.
    objective = 0.5 * z @ form.hessian @ z + form.gradient @ z
    assert objective == pytest.approx(u @ u + s @ (np.array([100, 100, 1000]) * s) + 0.5)
    np.testing.assert_allclose(form.constraints[:3] @ z, VESSEL.configuration_matrix @ u - s)
    lower, upper = form.bounds(np.array([1.0, 2.0, 3.0]))
    np.testing.assert_allclose(lower[:3], [1, 2, 3])
    np.testing.assert_allclose(upper[:3], [1, 2, 3])
    assert form.equality[:3].all() and form.equality[3]  # the tunnel's zero-width row is an equality


def test_polar_output_hand_made():
    tunnel, propeller = VESSEL.thrusters[0], VESSEL.thrusters[1]
    p = polar_setpoint(tunnel, 0, np.array([0.0, -3.0]))
    assert (p.angle_deg, p.force_n, p.mode) == (90.0, -3.0, "fixed")
    ahead = polar_setpoint(propeller, 0, np.array([4.0, 0.0]))
    assert ahead.angle_deg == pytest.approx(180.0) and ahead.force_n == pytest.approx(4.0)
    # A force with a starboard component: from the stern direction counter-clockwise, less than 180 deg.
    turned = polar_setpoint(propeller, 0, np.array([4.0, 4.0 * np.tan(np.radians(30.0))]))
    assert turned.angle_deg == pytest.approx(150.0)
    reverse = polar_setpoint(propeller, 1, np.array([-2.5, 0.0]))
    assert (reverse.angle_deg, reverse.force_n, reverse.mode) == (0.0, pytest.approx(2.5), "reverse")
    assert polar_setpoint(propeller, 0, np.zeros(2)).angle_deg == pytest.approx(180.0)  # at rest: ahead


def test_cheapest_combination_wins_and_pure_surge_uses_forward_mode():
    allocator = ThrustAllocator(VESSEL, solver="daqp")
    forward = allocator.allocate(np.array([6.0, 0.0, 0.0]))
    assert forward.combination == 1 and forward.status == STATUS_OPTIMAL
    astern = allocator.allocate(np.array([-6.0, 0.0, 0.0]))
    assert astern.combination == 4
    np.testing.assert_allclose(astern.u[1], astern.u[2], atol=1e-6)  # symmetric


def test_switching_penalty_holds_the_combination():
    tau_a, tau_b = np.array([0.3, 0.0, 0.0]), np.array([-0.05, 0.0, 0.0])
    plain = ThrustAllocator(VESSEL, solver="daqp")
    sticky = ThrustAllocator(VESSEL, solver="daqp", switching_penalty=100.0)
    assert plain.allocate(tau_a).combination == sticky.allocate(tau_a).combination == 1
    assert plain.allocate(tau_b).combination != 1
    assert sticky.allocate(tau_b).combination == 1


def test_solver_failure_falls_back_inside_the_regions():
    tau = np.array([2.0, 3.0, -1.0])
    failing = ThrustAllocator(VESSEL, solver="osqp")
    fail_everything(failing)  # every solve fails, on both paths (solver_stubs.py)
    first = failing.allocate(tau)
    assert first.status == STATUS_FALLBACK_PROJECTED and "projected" in first.status_text
    # every combination named with its solver status, one after the other
    assert first.status_text.startswith("all combinations failed ((0, 0, 0): ")
    assert first.status_text.count(", (") == 3 and first.qp_solves == 4 and first.iterations >= 4
    assert first.max_violation_n <= 1e-9
    good = ThrustAllocator(VESSEL, solver="osqp")
    good.allocate(tau)
    fail_everything(good)  # from now on every solve fails
    second = good.allocate(np.array([1.0, 1.0, 0.0]))
    assert second.status == STATUS_FALLBACK_PREVIOUS
    np.testing.assert_allclose(second.u, good.allocate(tau).u)


def test_pinv_ignores_regions():
    result = ThrustAllocator(VESSEL, solver="pinv").allocate(np.array([0.0, 12.0, 0.0]))
    assert result.status == STATUS_UNCONSTRAINED
    np.testing.assert_allclose(result.tau_achieved, [0.0, 12.0, 0.0], atol=1e-12)
    assert result.max_violation_n > 1.0


@pytest.mark.parametrize("kwargs", [{"solver": "cplex"}, {"switching_penalty": -1.0}])
def test_bad_configuration(kwargs):
    with pytest.raises(ValueError):
        ThrustAllocator(VESSEL, **kwargs)
    with pytest.raises(ValueError):
        AllocationWeights(np.ones(6), np.array([1.0, -1.0, 1.0]), 1.0)


def test_a_p_of_the_wrong_size_says_what_it_needs():
    weights = AllocationWeights(np.ones(4), np.ones(3), 1.0)
    with pytest.raises(ValueError, match=r"^weights: P needs 6 diagonal values for 3 thrusters$"):
        QpForm(VESSEL.configuration_matrix, combinations(VESSEL)[0], weights)


@pytest.mark.parametrize("number", [1, 2, 3, 4])
def test_which_rows_are_thrust_limits_from_the_vessel_file(number):
    # Row by row from the regions (qp_problem's docstring): a segment gives its zero-width row (an
    # equality, never a limit) and its thrust row (a limit on each side whose bound is not zero); a
    # polygon one row per edge (a limit where the edge does not pass through the origin); the tau
    # rows before and the ubar box rows after are never limits.
    combination = combinations(VESSEL)[number - 1]
    form = QpForm(VESSEL.configuration_matrix, combination, paper_weights(3))
    upper, lower, equality = [False] * 3, [False] * 3, [True] * 3
    for region in combination.regions:
        if not region.planar:  # a segment
            upper += [False, region.t_max != 0.0]
            lower += [False, region.t_min != 0.0]
            equality += [True, region.t_min == region.t_max]
        else:
            _, b = region.inequalities()
            upper += [abs(v) > 1e-12 for v in b]
            lower += [False] * b.size
            equality += [False] * b.size
    box = 2 * form.n_u
    np.testing.assert_array_equal(form.upper_limits, upper + [False] * box)
    np.testing.assert_array_equal(form.lower_limits, lower + [False] * box)
    np.testing.assert_array_equal(form.equality, equality + [False] * box)


def test_a_result_says_what_was_asked_how_long_it_took_and_how_many_iterations():
    tau = np.array([1.5, -0.7, 0.3])
    for solver in ("osqp", "daqp"):
        result = ThrustAllocator(VESSEL, solver=solver).allocate(tau)
        np.testing.assert_array_equal(result.tau_desired, tau)
        assert 1.0 <= result.solve_time_us < 1e6  # microseconds
        assert isinstance(result.iterations, int) and result.iterations >= 1
    held = ThrustAllocator(VESSEL, solver="daqp").hold(np.array([0.1, 0.2, 0.3]))
    np.testing.assert_array_equal(held.tau_desired, [0.1, 0.2, 0.3])
    assert 0.1 <= held.solve_time_us < 1e6
    assert ThrustAllocator(VESSEL).solver == "osqp"  # the paper's solver by default


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"solver": "cplex"}, r"^unknown solver 'cplex' \(osqp, daqp, pinv\)$"),
        ({"search": "greedy"}, r"^unknown search 'greedy' \(enumerate, bounded, branch_and_bound\)$"),
        ({"switching_penalty": -1.0}, r"^switching penalty must be finite and >= 0$"),
    ],
)
def test_bad_configuration_says_why(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ThrustAllocator(VESSEL, **kwargs)


def test_pinv_reports_how_far_outside_its_pairs_are():
    from marine_common.thrust_regions import nearest_piece

    # The Euclidean distance to the nearest piece, not a constraint residual (which is smaller where a
    # polygon's corner is nearest): over seeded random commands, one of which has such a corner.
    allocator = ThrustAllocator(VESSEL, solver="pinv")
    for tau in np.random.default_rng(8).uniform([-8, -8, -3], [8, 8, 3], size=(20, 3)):
        result = allocator.allocate(tau)
        u = (np.linalg.pinv(VESSEL.configuration_matrix) @ tau).reshape(3, 2)
        nearest = [nearest_piece(t.regions, u[i]) for i, t in enumerate(VESSEL.thrusters)]
        assert result.max_violation_n == pytest.approx(max(n[2] for n in nearest), rel=1e-12)
        clipped = np.array([n[1] for n in nearest])
        np.testing.assert_allclose(
            result.limit_shortfall, VESSEL.configuration_matrix @ (clipped - u).reshape(-1), atol=1e-12
        )
        assert 0.1 <= result.solve_time_us < 1e6


def test_bounded_search_solves_about_one_qp_per_step_on_a_slowly_varying_command():
    t = 50.0 + 0.01 * np.arange(300)
    taus = np.column_stack([3 * np.sin(0.1 * t) + 1.0, 2 * np.cos(0.13 * t), 0.5 * np.sin(0.2 * t)])
    qps = {}
    for search in ("bounded", "branch_and_bound"):
        allocator = ThrustAllocator(VESSEL, solver="daqp", search=search)
        results = [allocator.allocate(tau) for tau in taus]
        qps[search] = np.mean([r.qp_solves for r in results])
        assert all(isinstance(r.iterations, int) and r.iterations >= 1 for r in results)
    assert qps["bounded"] <= 1.1  # the previous combination, certified by the other ones' bounds
    assert qps["branch_and_bound"] > 2.0  # relaxations and branches: a different search


def test_a_failed_thruster_is_commanded_exactly_zero():
    from marine_common.thruster_health import with_capacity

    failed = with_capacity(VESSEL, {"tunnel": 0.0})
    for solver in ("osqp", "daqp"):
        allocator = ThrustAllocator(failed, solver=solver)
        for tau in ([0.2, 0.6, 0.1], [1.0, -0.5, 0.3], [-0.4, 0.2, -0.2]):
            assert allocator.allocate(np.array(tau)).u[0].tolist() == [0.0, 0.0]


def test_with_every_thruster_failed_nothing_is_commanded_and_the_whole_tau_is_slack():
    # No thrust limit is left (every bound passes through the origin): the limit test has no row.
    from marine_common.thruster_health import with_capacity

    none_left = with_capacity(VESSEL, {name: 0.0 for name in VESSEL.thruster_names})
    for solver in ("osqp", "daqp"):
        result = ThrustAllocator(none_left, solver=solver).allocate(np.array([1.0, -2.0, 0.5]))
        assert result.status == STATUS_OPTIMAL and not result.u.any()
        np.testing.assert_allclose(result.slack, [-1.0, 2.0, -0.5], atol=1e-9)
        np.testing.assert_array_equal(result.limit_shortfall, np.zeros(3))  # shape, not saturation


def test_pinv_distance_past_a_sector_apex_is_the_distance_to_the_apex():
    # Three propellers with rudders and no reverse mode, commanded astern: every pinv pair points
    # astern, behind its sector's apex, so the nearest point is the apex (the origin) and the
    # distance is |u|, larger than any one edge's residual there.
    import yaml

    from marine_common.vessel import parse_vessel

    data = yaml.safe_load(default_vessel_path().read_text())
    sector = {"mode": "forward", "shape": "sector", "angle_deg": 180.0, "half_width_deg": 35.0, "radius": 8.0}
    data["thrusters"] = [
        {"name": f"p{i}", "type": "propeller_rudder", "position": position, "regions": [{**sector, "max_error": 0.05}]}
        for i, position in enumerate(([0.9, 0.0], [-0.5, -0.1], [-0.5, 0.1]))
    ]
    vessel = parse_vessel(data)
    result = ThrustAllocator(vessel, solver="pinv").allocate(np.array([-3.0, 0.0, 0.0]))
    assert np.all(result.u[:, 0] < 0.0)
    assert result.max_violation_n == pytest.approx(np.linalg.norm(result.u, axis=1).max(), rel=1e-12)
    assert result.max_violation_n > max(
        r.constraint_violation(u) for r, u in zip((t.regions[0] for t in vessel.thrusters), result.u, strict=True)
    )


def test_a_combination_that_fails_is_named_and_a_failing_relaxed_qp_counts_the_whole_slack():
    tau = np.array([2.0, 3.0, -1.0])
    allocator = ThrustAllocator(VESSEL, solver="osqp", search="enumerate")
    for pieces in ((0, 1, 0), (0, 1, 1)):  # two combinations whose solvers always fail, on both paths
        fail_combination(allocator, pieces, robust_too=True)
    result = allocator.allocate(tau)
    assert result.status == STATUS_SUBOPTIMAL  # enumeration has no bound to rule them out
    assert result.status_text.startswith("suboptimal: not solved and not ruled out (0, 1, 0): ")
    assert ", (0, 1, 1): " in result.status_text
    # Far beyond the limits, a thrust limit binds: the shortfall needs the relaxed QP; when it fails
    # on both paths, the whole slack counts as limit-caused.
    big = np.array([40.0, 0.0, 0.0])
    number = allocator.allocate(big).combination
    relaxed = allocator._sets.relaxed[number - 1]
    allocator._sets.relaxed[number - 1] = stub = FailingQp(relaxed.form)
    allocator._robust[stub] = FailingQp(relaxed.form)
    again = allocator.allocate(big)
    assert again.combination == number
    np.testing.assert_allclose(again.limit_shortfall, again.slack, atol=1e-12)


def test_polar_setpoint_carries_the_thruster_and_pair_and_the_resting_angle_of_its_piece():
    from marine_common.thrust_regions import PolygonRegion, SegmentRegion, disk_vertices, sector_vertices
    from marine_common.vessel import Thruster

    propeller = VESSEL.thrusters[2]
    p = polar_setpoint(propeller, 0, np.array([3.0, -1.0]))
    assert (p.name, p.type, p.mode, p.region) == (propeller.name, propeller.type, "forward", 0)
    assert (p.force_surge_n, p.force_sway_n) == (3.0, -1.0)
    assert p.force_n == pytest.approx(np.hypot(3.0, 1.0))  # the magnitude, sway included
    assert p.angle_deg == pytest.approx(180.0 + np.degrees(np.arctan2(1.0, 3.0)))  # toward port
    assert polar_setpoint(propeller, 1, np.array([-2.0, 0.0])).region == 1
    # At rest a polygon mode shows its piece's own direction (a sector toward starboard: 90 deg),
    # a piece around the origin (an azimuth's disk) 0 deg.
    starboard, _ = sector_vertices(90.0, 30.0, 4.0, 0.01)
    disk, _ = disk_vertices(4.0, 0.01)
    side = Thruster("side", "rotatable", np.zeros(2), (PolygonRegion("sector", starboard),))
    azimuth = Thruster("azimuth", "rotatable", np.zeros(2), (PolygonRegion("disk", disk),))
    assert polar_setpoint(side, 0, np.zeros(2)).angle_deg == pytest.approx(90.0)
    assert polar_setpoint(azimuth, 0, np.zeros(2)).angle_deg == 0.0
    assert polar_setpoint(azimuth, 0, np.array([0.0, 2.0])).angle_deg == pytest.approx(90.0)
    # A segment mode reports its axis angle in [0, 360), whatever way the file wrote it.
    port = Thruster("port", "fixed", np.zeros(2), (SegmentRegion("fixed", -90.0, -3.0, 3.0),))
    q = polar_setpoint(port, 0, np.array([0.0, -2.0]))
    assert (q.angle_deg, q.force_n) == (270.0, pytest.approx(2.0))
