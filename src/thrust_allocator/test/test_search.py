"""The bounded searches (dual bounds, branch and bound over the union regions) find the optimum that
enumeration finds (search.py)."""

import numpy as np
import pytest

from marine_common.thrust_regions import convex_hull
from marine_common.vessel import default_vessel_path, load_vessel, vessel_path
from thrust_allocator.allocator import ThrustAllocator

CYBERSHIP = load_vessel(default_vessel_path())
SIX = load_vessel(vessel_path("six_thrusters"))


def _taus(count, seed, scale):
    return np.random.default_rng(seed).uniform(-np.array(scale), np.array(scale), size=(count, 3))


@pytest.mark.parametrize("name", ["bounded", "branch_and_bound"])
@pytest.mark.parametrize(
    "vessel, combinations, taus",
    [(CYBERSHIP, 4, _taus(2000, 20261213, [8.0, 8.0, 3.0])), (SIX, 16, _taus(300, 7, [10.0, 8.0, 3.0]))],
    ids=["cybership2", "six_thrusters"],
)
def test_the_searches_equal_enumeration(vessel, combinations, taus, name):
    enumerate_ = ThrustAllocator(vessel, solver="daqp", search="enumerate")
    search = ThrustAllocator(vessel, solver="daqp", search=name)
    assert len(search.combinations) == combinations
    gaps, qps = [], []
    for tau in taus:
        a, b = enumerate_.allocate(tau), search.allocate(tau)
        assert a.qp_solves == combinations
        gaps.append(abs(b.cost - a.cost) / max(abs(a.cost), 1e-12))
        qps.append(b.qp_solves)
        assert b.max_violation_n <= 1e-9
    print(f"\n{vessel.name}: max relative cost gap {max(gaps):.1e}, QPs per step {np.mean(qps):.2f} of {combinations}")
    assert max(gaps) <= 1e-9
    assert min(qps) == 1  # often the relaxation lands in the pieces, or the bounds rule out the rest, at once


def test_switching_penalty_is_honoured_by_the_search():
    tau_a, tau_b = np.array([0.3, 0.0, 0.0]), np.array([-0.05, 0.0, 0.0])
    for search in ("enumerate", "bounded", "branch_and_bound"):
        sticky = ThrustAllocator(CYBERSHIP, solver="daqp", switching_penalty=100.0, search=search)
        assert sticky.allocate(tau_a).combination == 1
        assert sticky.allocate(tau_b).combination == 1, search
        plain = ThrustAllocator(CYBERSHIP, solver="daqp", search=search)
        plain.allocate(tau_a)
        assert plain.allocate(tau_b).combination != 1, search


def test_convex_hull_of_a_union_region():
    forward, reverse = CYBERSHIP.thrusters[1].regions
    hull = convex_hull((forward, reverse))
    for point in (*forward.vertices, reverse.t_max * reverse.direction):
        assert hull.contains(point, 1e-9)
    gap = np.array([-1.0, 0.3])  # astern and sideways: in the hull, in neither piece
    assert hull.contains(gap) and forward.violation(gap) > 0 and reverse.violation(gap) > 0
    assert convex_hull((forward,)) is forward
    line = convex_hull(CYBERSHIP.thrusters[0].regions * 2)  # pieces on one axis: a segment
    assert not line.planar and line.corners().shape == (2, 2)


@pytest.mark.parametrize("search", ["enumerate", "bounded", "branch_and_bound"])
def test_a_tie_keeps_the_first_combination(search):
    # At tau = 0 every combination's optimum is U = 0 at cost 0: a tie. The first combination (1 of
    # Table 3, both propellers forward) is kept, not the last one offered.
    result = ThrustAllocator(CYBERSHIP, solver="daqp", search=search).allocate(np.zeros(3))
    assert result.cost <= 1e-15 and result.combination == 1 and result.pieces == (0, 0, 0)


def _walk(count, seed):
    """A random walk of tau that keeps crossing between the combinations (steps up to 1 N, 0.4 Nm)."""
    rng = np.random.default_rng(seed)
    steps = rng.uniform([-1.0, -1.0, -0.4], [1.0, 1.0, 0.4], size=(count, 3))
    return np.clip(np.cumsum(steps, axis=0), [-7.0, -7.0, -3.0], [7.0, 7.0, 3.0])


def _ranked(result, previous, penalty):
    return result.cost + (penalty if result.combination != previous else 0.0)


@pytest.mark.parametrize("penalty", [0.05, 1.0, 3.0])
@pytest.mark.parametrize("name", ["bounded", "branch_and_bound"])
def test_the_searches_equal_enumeration_with_a_small_switching_penalty(name, penalty):
    # The previous combination wins by the penalty it does not pay; below 1 that margin is smaller
    # than most cost differences, the case a search that skipped it for small penalties got wrong.
    enumerate_ = ThrustAllocator(CYBERSHIP, solver="daqp", switching_penalty=penalty, search="enumerate")
    search = ThrustAllocator(CYBERSHIP, solver="daqp", switching_penalty=penalty, search=name)
    previous, switches = 1, 0
    for tau in _walk(400, 5):
        a, b = enumerate_.allocate(tau), search.allocate(tau)
        ra, rb = _ranked(a, previous, penalty), _ranked(b, previous, penalty)
        assert rb == pytest.approx(ra, rel=1e-9, abs=1e-12), (tau, a.combination, b.combination)
        switches += a.combination != previous
        previous = a.combination
        if b.combination != a.combination:  # an exact tie: follow the enumeration's history
            search._previous_k = a.combination - 1
    assert switches > 10  # the walk did cross between combinations


class CountingSolver:
    """A real solver that records the iterations of each of its solves."""

    def __init__(self, solver, log):
        self.form, self._solver, self._log = solver.form, solver, log

    def solve(self, tau):
        sol = self._solver.solve(tau)
        self._log.append(sol.iterations)
        return sol


@pytest.mark.parametrize("search", ["enumerate", "bounded", "branch_and_bound"])
def test_the_iterations_reported_are_the_sum_over_every_qp_solved(search):
    import itertools

    allocator = ThrustAllocator(SIX, solver="daqp", search=search)
    log = []
    if search == "branch_and_bound":  # every search node's solver made now (HULL = -1: relaxed)
        for node in itertools.product(
            *[(-1, *range(len(t.regions))) if len(t.regions) > 1 else (0,) for t in SIX.thrusters]
        ):
            allocator._search.solver_of(node)
    allocator._search.solvers.update({k: CountingSolver(v, log) for k, v in allocator._search.solvers.items()})
    for tau in _taus(20, 3, [10.0, 8.0, 3.0]):
        log.clear()
        result = allocator.allocate(tau)
        assert result.qp_solves == len(log) and result.iterations == sum(log) and sum(log) > len(log)


def test_branch_and_bound_on_a_thruster_of_three_pieces():
    import yaml

    from marine_common.vessel import parse_vessel

    data = yaml.safe_load(vessel_path("six_thrusters").read_text())
    # The azimuth's two halves become three pieces of 100 deg each (the forbidden sector kept).
    thirds = [
        {
            "mode": f"third_{k}",
            "shape": "sector",
            "angle_deg": a,
            "half_width_deg": 50.0,
            "radius": 3.0,
            "max_error": 0.02,
        }
        for k, a in enumerate((80.0, 180.0, 280.0))
    ]
    for thruster in data["thrusters"]:
        if thruster["type"] == "rotatable":
            thruster["regions"] = thirds
    vessel = parse_vessel(data)
    assert [len(t.regions) for t in vessel.thrusters] == [1, 1, 3, 3, 2, 2]
    enumerate_ = ThrustAllocator(vessel, solver="daqp", search="enumerate")
    bnb = ThrustAllocator(vessel, solver="daqp", search="branch_and_bound")
    for tau in _taus(60, 13, [10.0, 8.0, 3.0]):
        a, b = enumerate_.allocate(tau), bnb.allocate(tau)
        assert b.cost == pytest.approx(a.cost, rel=1e-9, abs=1e-12) and b.max_violation_n <= 1e-9


def test_a_large_switching_penalty_prunes_every_other_combination():
    # With a penalty of 100 no other combination can beat the previous one on a smooth sequence: the
    # bounds (each plus the penalty) rule them out, and the bounded search solves one QP per step.
    search = ThrustAllocator(CYBERSHIP, solver="daqp", switching_penalty=100.0, search="bounded")
    search.allocate(np.array([1.0, 0.0, 0.0]))
    for tau in _walk(300, 9)[:300] * 0.05 + [1.0, 0.0, 0.0]:
        result = search.allocate(tau)
        # every combination's bound is known after the first steps: then exactly one QP
        assert result.qp_solves == 1 or not np.isfinite(search._sets.bounds.bounds(tau)).all()
