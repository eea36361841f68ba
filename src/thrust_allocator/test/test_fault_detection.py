"""Fault detection from the applied wrench: the right thruster, after the stated steps, never a whole one."""

import numpy as np
import pytest

from marine_common.vessel import load_vessel_file
from thrust_allocator.supervision.fault_detection import FaultDetector

VESSEL = load_vessel_file("")
B = VESSEL.configuration_matrix


def applied(u: np.ndarray) -> np.ndarray:
    return B @ u.reshape(-1)


@pytest.mark.parametrize("failed", [0, 1, 2])
def test_a_stuck_thruster_is_named_after_the_stated_steps(failed):
    rng = np.random.default_rng(failed)
    detector = FaultDetector(VESSEL, threshold_n=0.01, steps=5)
    for _ in range(200):  # whole thrusters: nothing to notice
        u = rng.uniform(-1.0, 1.0, (3, 2))
        assert detector.observe(u, applied(u)) is None
    named = []
    for _ in range(6):
        u = rng.uniform(-1.0, 1.0, (3, 2))
        delivered = u.copy()
        delivered[failed] = 0.0  # stuck at zero
        named.append(detector.observe(u, applied(delivered)))
    assert named[:4] == [None] * 4 and named[4] == VESSEL.thruster_names[failed]
    assert detector.declared == {VESSEL.thruster_names[failed]}


def test_small_or_unexplained_residuals_name_no_one():
    detector = FaultDetector(VESSEL, threshold_n=0.05, steps=1)
    u = np.full((3, 2), 0.5)
    delivered = u.copy()
    delivered[0, 1] -= 0.01  # below the threshold
    assert detector.observe(u, applied(delivered)) is None
    # Two thrusters wrong at once: no single span explains the residual.
    delivered = u.copy()
    delivered[0] = 0.0
    delivered[1] = 0.0
    assert detector.observe(u, applied(delivered)) is None
    # A residual that changes suspect restarts the count.
    detector = FaultDetector(VESSEL, threshold_n=0.01, steps=3)
    for failed in (0, 1, 0, 1):
        delivered = u.copy()
        delivered[failed] = 0.0
        assert detector.observe(u, applied(delivered)) is None


def test_bad_settings_are_refused():
    for threshold, steps in ((0.0, 3), (0.1, 0), (float("nan"), 3)):
        with pytest.raises(ValueError):
            FaultDetector(VESSEL, threshold, steps)


def test_a_second_failure_after_a_declared_one_is_named_too():
    rng = np.random.default_rng(4)
    detector = FaultDetector(VESSEL, threshold_n=0.01, steps=2)
    names = []
    for failed in (0, 0, 2, 2):  # the tunnel fails, then main_starboard too
        u = rng.uniform(-1.0, 1.0, (3, 2))
        if failed == 2:
            u[0] = 0.0  # the tunnel is out: the allocator no longer asks it for anything
        delivered = u.copy()
        delivered[failed] = 0.0
        names.append(detector.observe(u, applied(delivered)))
    assert names == [None, "tunnel", None, "main_starboard"]
    assert detector.declared == {"tunnel", "main_starboard"}


def test_a_residual_is_explained_only_to_a_thousandth_of_its_size():
    detector = FaultDetector(VESSEL, threshold_n=0.01, steps=1)
    u = np.full((3, 2), 5.0)  # a residual of several N: a thousandth of it is not a thousandth of a newton
    delivered = u.copy()
    delivered[2] = 0.0
    residual = applied(delivered) - applied(u)
    off_span = np.cross(B[:, 4], B[:, 5])  # normal to main_starboard's span
    off_span *= 2e-3 * np.linalg.norm(residual) / np.linalg.norm(off_span)
    assert detector.observe(u, applied(u) + residual + off_span) is None  # 2/1000 unexplained: no one
    off_span *= 0.25
    assert detector.observe(u, applied(u) + residual + off_span) == "main_starboard"  # 0.5/1000: explained


def test_bad_settings_say_what_is_wrong():
    with pytest.raises(ValueError, match=r"^fault detection: threshold must be > 0 N and steps >= 1; got 0.0, 3$"):
        FaultDetector(VESSEL, 0.0, 3)
