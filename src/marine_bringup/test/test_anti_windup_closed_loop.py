"""The anti-windup in the closed loop of the pure cores (plant, controller, real allocator; no ROS).

Delta_tau holds only what the thrust limits cut (anti_windup.limit_delta_tau): when no limit
binds, zeta decays to zero and the law tracks as if the actuators were ideal; when the limits
bind for long, anti-windup on beats off. The figures are printed (pytest -s).
"""

import numpy as np
import pytest

from marine_bringup.run.closed_loop import run_closed_loop
from marine_bringup.scenarios.scenario import load_scenario

PAPER = "config/scenarios/paper_ellipse.yaml"
FAST = "config/scenarios/fast_ellipse.yaml"
DT = 0.01


def run(path, duration=None, **controller):
    scenario = load_scenario(path)
    scenario.overrides.setdefault("ship_controller", {}).update(controller)
    return run_closed_loop(scenario, duration, "daqp")


def rms_mm(result, t0, t1=None):
    e = result.position_error_m[round(t0 / DT) : None if t1 is None else round(t1 / DT)]
    return float(np.sqrt(np.mean(e**2)) * 1e3)


@pytest.fixture(scope="module")
def paper():
    return run(PAPER)


def test_no_binding_limit_means_no_drive_and_zeta_decays(paper):
    binding = np.nonzero(np.any(paper.limit_shortfall != 0.0, axis=1))[0]
    assert binding.size > 0 and binding[-1] * DT < 30.0  # the limits bind in the transient only
    # From then on Delta_tau is zero (the box never cuts on the ellipse, no limit binds) and zeta
    # decays at the rates K_c / m_hat: zero to 1e-9 well before the end.
    after = slice(binding[-1] + 1, None)
    assert np.abs(paper.limit_shortfall[after]).max() <= 1e-9
    zeta = np.abs(paper.anti_windup_state)
    assert zeta[: binding[-1] + 1].max() > 1e-3  # it did wind during the transient
    assert zeta[round(100.0 / DT) :].max() <= 1e-9
    print(
        f"\npaper run: limits bind until t = {binding[-1] * DT:.2f} s; max |zeta| after 100 s {zeta[10000:].max():.1e}"
    )
    # ... and the tracking is that of ideal actuators (0.42 mm with the cores and no allocator).
    assert rms_mm(paper, 100.0) <= 0.5
    assert rms_mm(paper, 30.0, 60.0) <= 2.0


def test_after_the_transient_combinations_1_and_2_are_used_as_in_fig10(paper):
    # Paper Fig. 10: combinations 1 and 2 only, i.e. (Table 3) No. 2 always in forward mode and
    # No. 3 switching between forward and reverse. The vessel file numbers the port propeller
    # No. 2 and the starboard one No. 3 (its comment says why); numbered the other way round,
    # the run would use combinations 1 and 3.
    after = paper.combination[round(30.0 / DT) :]
    used, counts = np.unique(after, return_counts=True)
    share = dict(zip(used.tolist(), (counts / after.size).tolist(), strict=True))
    print(f"\ncombination shares after 30 s: {share}")
    assert share[1] > 0.5 and share[2] > 0.25 and 4 not in share
    # Once a lap, where No. 3 goes astern at a surge demand near zero (all forces under 0.1 N),
    # combinations 2 and 3 cost nearly the same and No. 2 goes astern instead for up to 5 steps.
    assert share.get(3, 0.0) < 0.002
    runs = np.diff(np.flatnonzero(np.diff(np.concatenate(([0], after == 3, [0])))))[::2]
    assert runs.size == 0 or runs.max() <= 5


@pytest.mark.parametrize("search", ["bounded", "branch_and_bound"])
def test_the_searches_find_the_enumeration_optimum_along_the_closed_loop(paper, search):
    # The paper run's commands over its first 60 s (the saturated transient included), one after the
    # other as in the loop, so that warm starts and the bounds kept from step to step are exercised.
    from marine_common.vessel import default_vessel_path, load_vessel
    from thrust_allocator.allocator import ThrustAllocator

    vessel = load_vessel(default_vessel_path())
    full = ThrustAllocator(vessel, solver="daqp", search="enumerate")
    fast = ThrustAllocator(vessel, solver="daqp", search=search)
    gaps, qps = [], []
    for tau in paper.tau[: round(60.0 / DT)]:
        a, b = full.allocate(tau), fast.allocate(tau)
        gaps.append(abs(b.cost - a.cost) / max(abs(a.cost), 1e-12))
        qps.append(b.qp_solves)
        assert b.max_violation_n <= 1e-9
        assert np.allclose(b.limit_shortfall, a.limit_shortfall, atol=1e-6)
    print(f"\n{search} along the closed loop: max relative cost gap {max(gaps):.1e}, QPs per step {np.mean(qps):.2f}")
    assert max(gaps) <= 1e-9
    if search == "bounded":
        assert np.mean(qps) <= 1.1  # the previous combination, its optimum certified by the bounds


@pytest.mark.parametrize("scale", [0.5, 1.5])
def test_anti_windup_inertia_is_a_tolerant_design_parameter(paper, scale):
    # m_hat sets how fast zeta follows a shortfall, so it shapes the transient; by 100 s zeta has
    # decayed and the tracking is the same to a micrometre. Both windows move by at most 10 %.
    off_nominal = run(PAPER, anti_windup_inertia=[25.0 * scale, 25.0 * scale, 2.8 * scale])
    for t0, t1 in ((100.0, None), (30.0, 60.0)):
        nominal, changed = rms_mm(paper, t0, t1), rms_mm(off_nominal, t0, t1)
        print(f"\nm_hat x {scale}: RMS from {t0:.0f} s {changed:.4f} mm against {nominal:.4f} mm")
        assert abs(changed - nominal) <= 0.10 * nominal


def test_tight_limits_anti_windup_on_beats_off():
    on = run(FAST)
    off = run(FAST, anti_windup=False, force_limits_enabled=False)
    binding_off = float(np.mean(np.any(off.limit_shortfall != 0.0, axis=1)))
    print(
        f"\nfast ellipse, RMS 60-120 s: anti-windup on {rms_mm(on, 60.0):.2f} mm, off {rms_mm(off, 60.0):.0f} mm "
        f"(limits binding on {binding_off:.0%} of the steps without it)"
    )
    assert rms_mm(on, 60.0) <= 10.0
    assert rms_mm(off, 60.0) >= 100.0 * rms_mm(on, 60.0)
    assert binding_off >= 0.5  # without the anti-windup the law winds up and stays in the limits
