import math

import numpy as np
import pytest

from marine_common.frames import wrap_angle
from ship_controller.references import EllipseReference, StationKeepingReference, WaypointReference


def _check_derivatives(ref, times, h=1e-5):
    for t in times:
        s, before, after = ref.sample(t), ref.sample(t - h), ref.sample(t + h)
        np.testing.assert_allclose(s.eta_dot, (after.eta - before.eta) / (2 * h), atol=1e-6)
        np.testing.assert_allclose(s.eta_ddot, (after.eta_dot - before.eta_dot) / (2 * h), atol=1e-6)


def test_ellipse_is_section_4_1():
    ref = EllipseReference()
    for t in np.linspace(0.0, 200.0, 401):
        s = ref.sample(t)
        assert s.eta[0] == pytest.approx(3 * math.sin(0.1 * t))
        assert s.eta[1] == pytest.approx(2 * math.cos(0.1 * t))
        heading = math.atan2(-0.2 * math.sin(0.1 * t), 0.3 * math.cos(0.1 * t))
        assert wrap_angle(s.eta[2] - heading) == pytest.approx(0.0, abs=1e-12)
    _check_derivatives(ref, np.linspace(0.5, 120.0, 37))
    # Continuous heading: one turn per lap, no jumps.
    psi = np.array([ref.sample(t).eta[2] for t in np.linspace(0, 2 * math.pi / 0.1, 2001)])
    assert np.max(np.abs(np.diff(psi))) < 0.01
    assert psi[-1] - psi[0] == pytest.approx(-2 * math.pi, abs=1e-9)


def test_station_keeping_is_smooth_from_the_start_pose():
    ref = StationKeepingReference(np.array([2.0, -1.0, 3.0]), omega=0.3)
    ref.start(5.0, np.array([0.0, 0.0, -3.0]))
    s0 = ref.sample(5.0)
    np.testing.assert_allclose(s0.eta, [0.0, 0.0, -3.0])
    np.testing.assert_allclose(s0.eta_dot, 0.0)
    np.testing.assert_allclose(s0.eta_ddot, 0.0)
    _check_derivatives(ref, np.linspace(5.5, 60.0, 23))
    end = ref.sample(200.0)
    np.testing.assert_allclose(end.eta[:2], [2.0, -1.0], atol=1e-9)
    assert wrap_angle(end.eta[2] - 3.0) == pytest.approx(0.0, abs=1e-9)
    assert abs(end.eta[2] - (-3.0)) < math.pi  # turned the short way


def test_waypoints_rest_at_each_pose():
    box = np.array([[2.0, 0.0, 0.0], [2.0, 2.0, math.pi / 2], [0.0, 2.0, math.pi], [0.0, 0.0, -math.pi / 2]])
    ref = WaypointReference(box, transit_s=20.0, hold_s=5.0)
    ref.start(0.0, np.array([0.0, 0.0, 0.0]))
    for k, wp in enumerate(box):
        s = ref.sample(25.0 * k + 22.0)  # in the hold after transit k
        np.testing.assert_allclose(s.eta[:2], wp[:2], atol=1e-12)
        assert wrap_angle(s.eta[2] - wp[2]) == pytest.approx(0.0, abs=1e-12)
        np.testing.assert_allclose(s.eta_dot, 0.0, atol=1e-12)
    _check_derivatives(ref, [3.0, 10.0, 31.0, 44.0, 57.0, 90.0])
    with pytest.raises(ValueError):
        WaypointReference(np.zeros((2, 2)))
