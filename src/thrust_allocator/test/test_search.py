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
    assert line.kind == "segment"
