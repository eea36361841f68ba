"""A run's score sheet (marine_operator/guidance), from its bag: the guidance core at 10 Hz of sim time.

Every 0.1 s of sim time (the guidance's own period), the controller step and
the thruster setpoints of the same stamp go through the guidance core; the
thrusters in use follow /allocation_capacity. From the bag alone, so the same
run gives the same sheet.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from marine_common.vessel import Vessel
from marine_operator.guidance.guidance import GuidanceCore, GuidanceInput
from marine_operator.guidance.limits import OperationalLimits, limits_with
from marine_operator.guidance.score_sheet import ScoreSheet, score

PERIOD_S = 0.1  # the guidance's period (s of sim time)


def run_limits(scenario: dict[str, Any], vessel: Vessel) -> OperationalLimits:
    """The scenario's ``limits`` over IMCA M 220's sample limits at the vessel's scale."""
    return limits_with(vessel.scale, scenario.get("limits") or {})


def _stamps(t: np.ndarray) -> np.ndarray:
    return np.round(t * 1e9).astype(np.int64)


def score_sheet(
    arrays: dict[str, Any], capacities: list[tuple[float, list[str]]], vessel: Vessel, limits: OperationalLimits
) -> ScoreSheet | None:
    """The sheet of a run's arrays (``bag.run_arrays``); ``capacities``: (sim s, thrusters in use) in
    time order. None without controller states or setpoints."""
    if "state_t" not in arrays or "setpoint_t" not in arrays:
        return None
    tick = round(PERIOD_S * 1e9)
    state_ns, setpoint_ns = _stamps(arrays["state_t"]), _stamps(arrays["setpoint_t"])
    ticks = np.flatnonzero(state_ns % tick == 0)
    _, in_state, in_setpoints = np.intersect1d(state_ns[ticks], setpoint_ns, return_indices=True)
    core = GuidanceCore(vessel, limits)
    forces = np.stack([arrays[f"thruster_{n}"]["u"] for n in vessel.thruster_names], axis=1)  # (k, h, 2)
    pending = list(capacities)
    frames = []
    for i, j in zip(ticks[in_state], in_setpoints, strict=True):
        t = float(arrays["state_t"][i])
        if pending and pending[0][0] <= t + 1e-9:
            while pending and pending[0][0] <= t + 1e-9:
                in_use = pending.pop(0)[1]
            core.set_in_use(in_use)
        step = GuidanceInput(
            t,
            arrays["state_mode"][i],
            arrays["state_commanded_by"][i],
            arrays["state_eta"][i],
            arrays["state_setpoint"][i],
            arrays["tau_commanded"][i],
            forces[j],
        )
        frames.append(core.frame(step, with_utilization=False))
    return score(frames, PERIOD_S, limits, core.alarms.history)
