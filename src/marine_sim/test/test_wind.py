"""Wind: Blendermann's coefficients at the tabulated angles, the NPD gusts against their spectrum,
the loads scaled by Froude, repeatable, and bad input refused."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.signal import welch

from marine_common.froude import FroudeScale
from marine_common.vessel import VesselError, load_vessel, parse_vessel, vessel_path
from marine_common.wind_load import WindArea
from marine_sim.config import SimConfig
from marine_sim.plant import Plant, build_plant
from marine_sim.sea import SeaLoads, WindSpec
from marine_sim.wind import GUST_BAND_HZ, NpdGust, npd_spectrum

VESSEL = load_vessel(vessel_path("cybership2"))
# Blendermann (1994), offshore supply vessel: CDt, CDl_AF head wind, CDl_AF stern wind.
CD_T, CD_L_BOW, CD_L_STERN = 0.90, 0.55, 0.80


def test_the_coefficients_are_blendermanns_at_the_tabulated_angles():
    area = VESSEL.wind
    lever = area.lateral_centroid_m / area.length_overall_m
    for gamma_deg, (cx, cy, cn) in {
        0.0: (-CD_L_BOW, 0.0, 0.0),  # head wind: the longitudinal resistance
        90.0: (0.0, CD_T, lever * CD_T),  # beam wind from port: the lateral, at the centroid
        180.0: (CD_L_STERN, 0.0, 0.0),  # stern wind
        -90.0: (0.0, -CD_T, -lever * CD_T),  # from starboard: the mirror
    }.items():
        got = area.coefficients(math.radians(gamma_deg))
        assert got == pytest.approx((cx, cy, cn), rel=0.02, abs=1e-12), gamma_deg


@pytest.mark.parametrize("gamma_deg", [10.0, 30.0, 60.0, 120.0, 150.0, 170.0])
def test_the_two_sides_are_mirrors_and_the_cross_force_peaks_off_the_beam(gamma_deg):
    area = VESSEL.wind
    cx, cy, cn = area.coefficients(math.radians(gamma_deg))
    assert area.coefficients(math.radians(-gamma_deg)) == pytest.approx((cx, -cy, -cn))
    assert cy > CD_T * math.sin(math.radians(gamma_deg))  # Blendermann's denominator below 1 off the axes


def test_a_beam_wind_pushes_the_ship_to_leeward():
    """Wind from the west (270 deg) on a ship heading north: the load is to starboard (east)."""
    load = SeaLoads(VESSEL, WindSpec(10.0, 270.0, "none")).load(0.0, 0.0, np.zeros(3))
    assert load[1] > 0.0 and abs(load[0]) < 1e-12 * load[1]
    head = SeaLoads(VESSEL, WindSpec(10.0, 0.0, "none")).load(0.0, 0.0, np.zeros(3))
    assert head[0] < 0.0 and abs(head[1]) < 1e-12 * -head[0]  # from ahead: astern


def test_the_model_load_is_the_full_scale_load_froude_scaled():
    froude = FroudeScale(VESSEL.scale)
    a = VESSEL.wind
    full = replace(
        a,
        frontal_area_m2=froude.scale**2 * a.frontal_area_m2,
        lateral_area_m2=froude.scale**2 * a.lateral_area_m2,
        length_overall_m=froude.full_length_m(a.length_overall_m),
        lateral_centroid_m=froude.full_length_m(a.lateral_centroid_m),
    )
    model = SeaLoads(VESSEL, WindSpec(12.0, 300.0, "none")).load(0.0, 0.3, np.zeros(3))
    full_load = full.load(0.3, np.zeros(3), 12.0, math.radians(300.0))
    np.testing.assert_allclose(model[:2], [froude.force_n(v) for v in full_load[:2]], rtol=1e-12)
    assert model[2] == pytest.approx(froude.moment_nm(full_load[2]), rel=1e-12)


def band_80(mean_m_s: float) -> tuple[float, float]:
    """The band holding the middle 80 % of the NPD spectrum's energy within GUST_BAND_HZ."""
    f = np.geomspace(*GUST_BAND_HZ, 20000)
    s = npd_spectrum(f, mean_m_s)
    energy = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(f))])
    energy /= energy[-1]
    return float(np.interp(0.1, energy, f)), float(np.interp(0.9, energy, f))


def test_the_gusts_have_the_npd_spectrum():
    """Welch (600 s Hann segments) over 3 seeds of 1800 s (full scale), in the band of 80 % of the
    energy: within 10 % of the target; and so in each of the upper two thirds of that band (log f),
    which 600 s segments resolve. Here: 0.988 over the band, 0.935 and 0.984 in its upper parts."""
    mean = 10.0
    fs = 4.0
    t = np.arange(0.0, 1800.0, 1.0 / fs)
    runs = [np.array([gust(tt) for tt in t]) for gust in (NpdGust(mean, seed) for seed in (1, 2, 3))]
    estimates = [welch(x, fs=fs, nperseg=len(t) // 3) for x in runs]
    f = estimates[0][0]
    p = np.mean([e[1] for e in estimates], axis=0)
    low, high = band_80(mean)
    edges = np.geomspace(low, high, 4)
    for a, b in [(low, high), *itertools.pairwise(edges[1:])]:
        inside = (f >= a) & (f < b)
        grid = np.geomspace(a, b, 2000)
        target = np.trapezoid(npd_spectrum(grid, mean), grid)
        assert np.sum(p[inside]) * (f[1] - f[0]) == pytest.approx(target, rel=0.10), (a, b)


def test_the_wind_is_repeatable_for_a_seed():
    a, b = SeaLoads(VESSEL, WindSpec(10.0, 45.0, "npd", 7)), SeaLoads(VESSEL, WindSpec(10.0, 45.0, "npd", 7))
    c = SeaLoads(VESSEL, WindSpec(10.0, 45.0, "npd", 8))
    times = np.arange(0.0, 60.0, 0.37)
    assert [a.wind_speed_m_s(t) for t in times] == [b.wind_speed_m_s(t) for t in times]
    assert [a.wind_speed_m_s(t) for t in times] != [c.wind_speed_m_s(t) for t in times]


def test_a_plant_in_wind_drifts_to_leeward_and_twice_gives_the_same_numbers():
    config = replace(SimConfig(), disturbance="none", wind_speed=12.0, wind_direction=270.0, wind_seed=3)

    def run(config: SimConfig = config) -> np.ndarray:
        plant = build_plant(config, VESSEL)
        for _ in range(2000):  # 20 s model scale
            plant.command(np.zeros((3, 2)))
            plant.step()
        return plant.state

    first = run()
    assert first[1] - run(replace(config, wind_speed=0.0))[1] > 0.01  # to the east of the same run in still air
    np.testing.assert_array_equal(first, run())
    assert build_plant(replace(config, wind_speed=0.0), VESSEL).sea is None  # no wind: the paper's plant
    assert Plant(VESSEL).sea is None


@pytest.mark.parametrize(
    ("spec", "reason"),
    [
        (WindSpec(41.0, 0.0), "0-40 m/s"),
        (WindSpec(-1.0, 0.0), "0-40 m/s"),
        (WindSpec(math.nan, 0.0), "0-40 m/s"),
        (WindSpec(10.0, math.inf), "direction"),
        (WindSpec(10.0, 0.0, "davenport"), "unknown gust"),
    ],
)
def test_a_bad_wind_is_refused_with_the_reason(spec, reason):
    with pytest.raises(ValueError, match=reason):
        SeaLoads(VESSEL, spec)


def test_a_vessel_without_the_areas_cannot_have_wind():
    with pytest.raises(ValueError, match="no 'wind' section"):
        SeaLoads(replace(VESSEL, wind=None), WindSpec(10.0, 0.0))


def test_a_bad_wind_section_is_refused_with_the_key():
    import yaml

    data = yaml.safe_load(vessel_path("cybership2").read_text())
    for change, reason in (
        ({"frontal_area_m2": -0.1}, "wind.frontal_area_m2"),
        ({"delta": 2.0}, "wind.delta"),
        ({"cd_t": "big"}, "wind.cd_t"),
        ({"kappa": 1.2}, "unknown key"),
    ):
        broken = {**data, "wind": {**data["wind"], **change}}
        with pytest.raises(VesselError, match=reason):
            parse_vessel(broken)
    assert isinstance(parse_vessel(data).wind, WindArea)
