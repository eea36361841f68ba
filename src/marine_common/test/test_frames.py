import math

import numpy as np
import pytest

from marine_common.frames import (
    body_to_earth,
    earth_to_body,
    quaternion_to_yaw,
    rotation,
    wrap_angle,
    wrap_angles,
    yaw_to_quaternion,
)


def test_rotation_is_paper_eq5_and_orthogonal():
    psi = 0.7
    j = rotation(psi)
    assert j[0, 0] == pytest.approx(math.cos(psi)) and j[0, 1] == pytest.approx(-math.sin(psi))
    assert j[1, 0] == pytest.approx(math.sin(psi)) and j[2, 2] == 1.0
    np.testing.assert_allclose(j @ j.T, np.eye(3), atol=1e-15)
    v = np.array([0.3, -0.2, 0.1])
    np.testing.assert_allclose(body_to_earth(psi, v), j @ v)
    np.testing.assert_allclose(earth_to_body(psi, body_to_earth(psi, v)), v)


@pytest.mark.parametrize("angle", [0.0, 1.0, -1.0, math.pi, -math.pi, 3 * math.pi, -5.5, 100.0])
def test_wrap_angle_range(angle):
    w = wrap_angle(angle)
    assert -math.pi < w <= math.pi
    assert math.isclose(math.cos(w), math.cos(angle), abs_tol=1e-9)
    assert math.isclose(math.sin(w), math.sin(angle), abs_tol=1e-9)
    assert wrap_angles(np.array([angle]))[0] == pytest.approx(w)


def test_yaw_quaternion_round_trip_and_zero_norm():
    for psi in np.linspace(-3.1, 3.1, 13):
        assert quaternion_to_yaw(*yaw_to_quaternion(psi)) == pytest.approx(psi)
    assert quaternion_to_yaw(0.0, 0.0, 0.0, 2.0) == pytest.approx(0.0)  # not normalized: still fine
    with pytest.raises(ValueError):
        quaternion_to_yaw(0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError):
        quaternion_to_yaw(0.0, 0.0, float("nan"), 1.0)
