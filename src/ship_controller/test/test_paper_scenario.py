"""The controller on the paper's scenario (section 4.1) with the core plant, dt = 0.01 s.

The figures measured here are printed (pytest -s) and asserted against the
issue's bounds; see also the DESIGN figures: about 0.4 mm unlimited, about
1.1 m with a clipped command and no anti-windup, about 0.4 mm with it.
"""

import math

import numpy as np
import pytest

from marine_common.frames import body_to_earth
from marine_common.vessel import default_vessel_path, load_vessel
from marine_sim.plant import Plant
from ship_controller.backstepping import BacksteppingGains, RbfnnBackstepping
from ship_controller.controller import ShipController
from ship_controller.rbf_network import RbfNetwork
from ship_controller.references import EllipseReference

VESSEL = load_vessel(default_vessel_path())
BOX = np.array([6.0, 5.0, 3.0])


def run(force_limits=None, anti_windup=False, duration=200.0, dt=0.01):
    plant = Plant(VESSEL, dt=dt)  # eta0 = [0, 0, pi/3], nu0 = 0, Delta(t) of section 4.1
    gains = BacksteppingGains()
    law = RbfnnBackstepping(
        RbfNetwork(1000, sigma=5.0, seed=0),
        gains,
        np.array([25.0, 25.0, 2.8]) if anti_windup else None,
        force_limits,
    )
    controller = ShipController(law, EllipseReference())
    t, pos, head, f_hat, f_true, tau_max = [], [], [], [], [], np.zeros(3)
    for k in range(round(duration / dt) + 1):
        step = controller.step(plant.t, plant.eta.copy(), plant.nu.copy(), None)
        out = step.output
        t.append(plant.t)
        pos.append(math.hypot(out.eta_error[0], out.eta_error[1]))
        head.append(out.eta_error[2])
        f_hat.append(out.f_hat.copy())
        f_true.append(
            plant.hull.true_f(
                out.eta_c_dot, out.eta_c_ddot, plant.eta[2], plant.nu[2], plant.nu, np.array(plant.disturbance(plant.t))
            )
        )
        tau_max = np.maximum(tau_max, np.abs(out.tau))
        if k < round(duration / dt):
            plant.step(out.tau)
    t, pos, head = np.array(t), np.array(pos), np.array(head)
    late = t >= 100.0
    return {
        "rms_pos": float(np.sqrt(np.mean(pos[late] ** 2))),
        "rms_head_deg": float(np.degrees(np.sqrt(np.mean(head[late] ** 2)))),
        "t": t,
        "f_hat": np.array(f_hat),
        "f_true": np.array(f_true),
        "tau_max": tau_max,
        "eta_dot_final": body_to_earth(plant.eta[2], plant.nu),
    }


@pytest.fixture(scope="module")
def unlimited():
    return run()


def test_unlimited_force_tracks_to_a_millimetre(unlimited):
    print(
        f"\nunlimited: RMS position error 100-200 s = {unlimited['rms_pos'] * 1e3:.3f} mm, heading "
        f"{unlimited['rms_head_deg']:.4f} deg, peak |tau| = {unlimited['tau_max']}"
    )
    assert unlimited["rms_pos"] <= 1e-3
    assert unlimited["rms_head_deg"] <= 0.05


def test_network_learns_f_of_eq15(unlimited):
    late = unlimited["t"] >= 50.0
    diff = unlimited["f_hat"][late] - unlimited["f_true"][late]
    relative = np.sqrt(np.mean(np.sum(diff**2, axis=1))) / np.sqrt(
        np.mean(np.sum(unlimited["f_true"][late] ** 2, axis=1))
    )
    print(f"\nf_hat vs true f (t >= 50 s): relative RMS error {relative:.2%}")
    assert relative < 0.05


def test_force_box_needs_the_anti_windup_state():
    with_aw = run(force_limits=BOX, anti_windup=True)
    without = run(force_limits=BOX, anti_windup=False)
    print(
        f"\nbox {BOX.tolist()}: anti-windup on {with_aw['rms_pos'] * 1e3:.3f} mm, "
        f"off {without['rms_pos'] * 1e3:.1f} mm (RMS position error 100-200 s)"
    )
    assert np.all(with_aw["tau_max"] <= BOX + 1e-12)
    assert with_aw["rms_pos"] <= 5e-3
    assert without["rms_pos"] > 100 * with_aw["rms_pos"]
    assert without["rms_pos"] > 0.1
