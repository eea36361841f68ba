"""Waves: the JONSWAP sea against its spectrum, the drift against Faltinsen's wall-sided formula,
Froude-scaled, repeatable, and bad input refused."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.signal import welch

from marine_common.froude import FroudeScale
from marine_common.vessel import VesselError, load_vessel, parse_vessel, vessel_path
from marine_common.wave_drift import G_M_S2, RHO_WATER_KG_M3, Waterline
from marine_sim.sea import SeaLoads, WaveSpec
from marine_sim.waves import JonswapSea, jonswap

VESSEL = load_vessel(vessel_path("cybership2"))
HALF_RHO_G = 0.5 * RHO_WATER_KG_M3 * G_M_S2
BOX = Waterline(np.array([[-1.0, -0.25], [1.0, -0.25], [1.0, 0.25], [-1.0, 0.25]]))  # L 2 m, B 0.5 m


def test_the_spectrum_has_its_hs_and_its_peak():
    w = np.linspace(0.01, 12.0, 200_000)
    for hs, tp, gamma in ((1.3, 6.5, 3.3), (3.1, 8.5, 1.0), (3.1, 8.5, 7.0)):
        s = jonswap(w, hs, tp, gamma)
        assert 4.0 * math.sqrt(np.trapezoid(s, w)) == pytest.approx(hs, rel=0.01)
        assert w[np.argmax(s)] == pytest.approx(2.0 * math.pi / tp, rel=1e-3)


def test_the_drift_of_a_box_is_faltinsens_closed_form():
    """Beam, head and quartering seas on a wall-sided box: 1/2 rho g zeta^2 times the length the
    waves meet, weighted by sin^2 of their angle to it."""
    np.testing.assert_allclose(BOX.drift_coefficients(math.pi / 2), [0.0, HALF_RHO_G * 2.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(BOX.drift_coefficients(math.pi), [-HALF_RHO_G * 0.5, 0.0, 0.0], atol=1e-9)
    quarter = BOX.drift_coefficients(math.pi / 4)  # toward the bow and starboard: stern and port faces lit
    np.testing.assert_allclose(quarter, [HALF_RHO_G * 0.5 * 0.5, HALF_RHO_G * 2.0 * 0.5, 0.0], atol=1e-9)
    reversed_box = Waterline(BOX.points_m[::-1])  # the polygon's orientation does not matter
    np.testing.assert_allclose(reversed_box.drift_coefficients(1.0), BOX.drift_coefficients(1.0), atol=1e-9)


def test_the_sea_has_the_jonswap_spectrum():
    """Welch (600 s Hann segments) over 3 seeds of 1800 s (full scale), in the band of 80 % of the
    energy: within 10 % of the target."""
    hs, tp, gamma = 3.1, 8.5, 3.3
    fs = 4.0
    t = np.arange(0.0, 1800.0, 1.0 / fs)
    runs = []
    for seed in (1, 2, 3):
        sea = JonswapSea(hs, tp, gamma, seed)
        runs.append(np.cos(np.outer(t, sea.w_rad_s) + sea.phase_rad) @ sea.amplitude_m)
    estimates = [welch(x, fs=fs, nperseg=len(t) // 3) for x in runs]
    f = estimates[0][0]
    p_per_rad = np.mean([e[1] for e in estimates], axis=0) / (2.0 * math.pi)  # S(w) = S(f) / 2 pi
    w = 2.0 * math.pi * f
    grid = np.linspace(0.05, 6.0, 20000)
    s = jonswap(grid, hs, tp, gamma)
    energy = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(grid))])
    energy /= energy[-1]
    low, high = np.interp(0.1, energy, grid), np.interp(0.9, energy, grid)
    inside = (w >= low) & (w < high)
    band = np.linspace(low, high, 4000)
    assert np.sum(p_per_rad[inside]) * (w[1] - w[0]) == pytest.approx(
        np.trapezoid(jonswap(band, hs, tp, gamma), band), rel=0.10
    )


def test_the_mean_drift_is_the_formulas_and_the_model_gets_it_froude_scaled():
    """Mean over 3 seeds of 3 h (full scale) of D |envelope|^2 against D Hs^2 / 8, within 2 %; and
    the plant's load at model scale is that of the full-scale sea scaled by Froude."""
    hs, tp = 3.1, 8.5
    froude = FroudeScale(VESSEL.scale)
    d = VESSEL.waterline.drift_coefficients(math.pi / 2)
    means = []
    for seed in (1, 2, 3):
        sea = JonswapSea(hs, tp, 3.3, seed)
        total, count = 0.0, 0
        for chunk in np.array_split(np.arange(0.0, 3 * 3600.0, 0.5), 20):
            z = np.exp(1j * (np.outer(chunk, sea.w_rad_s) + sea.phase_rad)) @ sea.amplitude_m
            total, count = total + float(np.sum(np.abs(z) ** 2)), count + chunk.size
        means.append(total / count)
    assert np.mean(means) == pytest.approx(hs**2 / 8.0, rel=0.02)
    loads = SeaLoads(VESSEL, waves=WaveSpec(hs, tp, 3.3, 270.0, 1))  # from the west: toward starboard at psi 0
    sea = JonswapSea(hs, tp, 3.3, 1)
    for t_model in (0.0, 3.7, 41.2):
        z = sea.envelope(froude.full_time_s(t_model))
        expected = d * froude.length_m(abs(z)) ** 2
        np.testing.assert_allclose(loads.load(t_model, 0.0, np.zeros(3)), expected, rtol=1e-12)


def test_the_waves_turn_with_the_ship():
    loads = SeaLoads(VESSEL, waves=WaveSpec(2.0, 7.0, 3.3, 270.0, 2))
    t = 5.0
    heading_east = loads.load(t, math.pi / 2, np.zeros(3))  # the same waves now come from astern
    astern = VESSEL.waterline.drift_coefficients(0.0) * loads.wave_envelope_m2(t)
    np.testing.assert_allclose(heading_east, astern, rtol=1e-12, atol=1e-15)


def test_the_sea_is_repeatable_for_a_seed():
    a, b, c = (JonswapSea(2.0, 7.0, 3.3, s) for s in (4, 4, 5))
    assert [a.elevation(t) for t in range(50)] == [b.elevation(t) for t in range(50)]
    assert [a.elevation(t) for t in range(50)] != [c.elevation(t) for t in range(50)]


@pytest.mark.parametrize(
    ("spec", "reason"),
    [
        (WaveSpec(2.0, 0.0), "Tp must be"),
        (WaveSpec(2.0, -3.0), "Tp must be"),
        (WaveSpec(2.0, 7.0, 0.5), "gamma must be 1-7"),
        (WaveSpec(2.0, 7.0, 7.5), "gamma must be 1-7"),
        (WaveSpec(-1.0, 7.0), "Hs must be"),
        (WaveSpec(2.0, 7.0, 3.3, math.nan), "direction"),
    ],
)
def test_a_bad_sea_is_refused_with_the_reason(spec, reason):
    with pytest.raises(ValueError, match=reason):
        SeaLoads(VESSEL, waves=spec)


def test_a_vessel_without_a_waterline_cannot_have_waves():
    with pytest.raises(ValueError, match="no 'waterline'"):
        SeaLoads(replace(VESSEL, waterline=None), waves=WaveSpec(2.0, 7.0))
    import yaml

    data = yaml.safe_load(vessel_path("cybership2").read_text())
    for bad in ([[0.0, 0.0], [1.0, 0.0]], [[0, 0], [1, 0], [2, 0]], "a box", [[0, 0, 0], [1, 0, 0], [0, 1, 0]]):
        with pytest.raises(VesselError, match="waterline"):
            parse_vessel({**data, "waterline": bad})


def test_the_plant_takes_the_drift_it_is_given():
    from marine_sim.config import SimConfig
    from marine_sim.plant import build_plant

    config = replace(SimConfig(), disturbance="none", waves_hs=3.1, waves_tp=8.5, waves_direction=270.0)
    newman = build_plant(config, VESSEL).sea
    mean = build_plant(replace(config, waves_drift="mean"), VESSEL).sea
    assert mean.waves.drift == "mean" and newman.waves.drift == "newman"
    loads = [mean.load(t, 0.0, np.zeros(3)) for t in (0.0, 1.3, 17.0)]
    expected = VESSEL.waterline.drift_coefficients(math.pi / 2) * FroudeScale(VESSEL.scale).length_m(3.1) ** 2 / 8
    for load in loads:
        np.testing.assert_allclose(load, loads[0], rtol=1e-12)  # constant: the mean alone
        np.testing.assert_allclose(load, expected, rtol=0.02)  # D Hs^2 / 8, to the harmonics' sum
    assert len({round(float(newman.load(t, 0.0, np.zeros(3))[1]), 12) for t in (0.0, 1.3, 17.0)}) == 3
