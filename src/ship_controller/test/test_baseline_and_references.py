"""The PID baseline and the other references, closed loop with the core plant (ideal actuators)."""

import math
from dataclasses import replace

import numpy as np
import pytest

from marine_common.vessel import default_vessel_path, load_vessel
from marine_sim.plant import Plant
from ship_controller.config import ControllerConfig
from ship_controller.controller import build_controller

VESSEL = load_vessel(default_vessel_path())


def run(law: str, reference: str, duration: float = 120.0) -> np.ndarray:
    config = replace(ControllerConfig(), law=law, reference=reference, station_target=(1.0, -0.5, 0.5))
    controller = build_controller(config)
    plant = Plant(VESSEL)
    errors = []
    for _ in range(round(duration / 0.01) + 1):
        step = controller.step(plant.t, plant.eta.copy(), plant.nu.copy(), None)
        errors.append(math.hypot(step.output.eta_error[0], step.output.eta_error[1]))
        plant.step(step.output.tau)
    return np.array(errors)


@pytest.mark.parametrize("reference", ["station_keeping", "waypoints", "ellipse"])
def test_pid_baseline_converges_and_the_paper_law_is_better(reference):
    pid, rbfnn = run("pid", reference), run("rbfnn", reference)
    late = slice(8000, None)  # 80-120 s
    rms_pid, rms_nn = (float(np.sqrt(np.mean(e[late] ** 2))) for e in (pid, rbfnn))
    print(f"\n{reference}: RMS position error 80-120 s, PID {rms_pid * 1e3:.1f} mm, RBF-NN {rms_nn * 1e3:.2f} mm")
    assert rms_pid < 0.1
    assert rms_nn < 0.1 * rms_pid
