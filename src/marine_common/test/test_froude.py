"""Froude scaling: each quantity by its power of lambda, round trips, and the physics it keeps."""

import math

import pytest

from marine_common.froude import FroudeScale

G = 9.81  # m/s^2
RHO_AIR = 1.225  # kg/m^3


def test_each_quantity_scales_by_its_power_of_lambda():
    s = FroudeScale(70.0)
    assert s.length_m(70.0) == pytest.approx(1.0)
    assert s.speed_m_s(math.sqrt(70.0)) == pytest.approx(1.0)
    assert s.time_s(math.sqrt(70.0)) == pytest.approx(1.0)
    assert s.frequency(1.0) == pytest.approx(math.sqrt(70.0))
    assert s.area_m2(70.0**2) == pytest.approx(1.0)
    assert s.force_n(70.0**3) == pytest.approx(1.0)
    assert s.moment_nm(70.0**4) == pytest.approx(1.0)
    assert s.length_m(3.0) == pytest.approx(0.042857142857)  # IMCA M 220's 3 m warning at 1:70


@pytest.mark.parametrize("value", [0.0, 1e-3, 2.5, 12.1, 1e4])
def test_it_round_trips(value):
    s = FroudeScale(70.0)
    assert s.full_length_m(s.length_m(value)) == pytest.approx(value, rel=1e-15, abs=0)
    assert s.full_speed_m_s(s.speed_m_s(value)) == pytest.approx(value, rel=1e-15, abs=0)
    assert s.full_time_s(s.time_s(value)) == pytest.approx(value, rel=1e-15, abs=0)
    assert s.full_force_n(s.force_n(value)) == pytest.approx(value, rel=1e-15, abs=0)


def test_a_wave_scaled_is_still_a_wave_and_a_wind_load_scales_as_a_force():
    s = FroudeScale(70.0)
    period_s = 8.0
    length_m = G * period_s**2 / (2.0 * math.pi)  # deep water: L = g T^2 / (2 pi)
    assert s.length_m(length_m) == pytest.approx(G * s.time_s(period_s) ** 2 / (2.0 * math.pi))
    speed, area = 12.0, 400.0  # a full-scale wind (m/s) on an area (m^2)
    full_load = 0.5 * RHO_AIR * speed**2 * area
    assert 0.5 * RHO_AIR * s.speed_m_s(speed) ** 2 * s.area_m2(area) == pytest.approx(s.force_n(full_load))


@pytest.mark.parametrize("bad", [0.0, -70.0, math.nan, math.inf])
def test_a_scale_that_is_not_positive_is_refused(bad):
    with pytest.raises(ValueError, match="scale must be a positive number"):
        FroudeScale(bad)
