"""A run's score sheet (marine_operator/guidance), from its bag: the guidance node's loop replayed.

The controller steps and thruster setpoints of the bag go through the same
``GuidanceLoop`` as the guidance node, in stamp order, with the thrusters in
use from /allocation_capacity and the consequence analysis's answers from
/consequence (a run with --consequence); the limits are the run's guidance
parameters. From the bag alone, so a run gives the same sheet every time.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from marine_common.vessel import Vessel
from marine_operator.guidance.config import GuidanceConfig
from marine_operator.guidance.consequence_reading import ConsequenceReading
from marine_operator.guidance.guidance import GuidanceCore
from marine_operator.guidance.guidance_loop import GuidanceLoop
from marine_operator.guidance.limits import limits_with
from marine_operator.guidance.score_sheet import ScoreSheet, score


def score_sheet(
    arrays: dict[str, Any],
    capacities: list[tuple[float, list[str]]],
    vessel: Vessel,
    config: GuidanceConfig,
    consequences: Sequence[ConsequenceReading] = (),
) -> ScoreSheet | None:
    """The sheet of a run's arrays (``bag.run_arrays``); ``capacities``: (sim s, thrusters in use) and
    ``consequences`` in time order. None without controller states or setpoints."""
    if "state_t" not in arrays or "setpoint_t" not in arrays:
        return None
    limits = limits_with(vessel.scale, config.limits_given())
    loop = GuidanceLoop(GuidanceCore(vessel, limits), config.publish_period_s, with_utilization=False)
    forces = np.stack([arrays[f"thruster_{n}"]["u"] for n in vessel.thruster_names], axis=1)  # (k, h, 2)
    setpoints = {round(t * 1e9): k for k, t in enumerate(arrays["setpoint_t"])}
    pending = list(capacities)
    answers = list(consequences)
    frames = []
    for i, t in enumerate(arrays["state_t"]):
        t_ns = round(t * 1e9)
        while pending and pending[0][0] <= t + 1e-9:
            loop.core.set_in_use(pending.pop(0)[1])
        while answers and answers[0].t_s <= t + 1e-9:
            loop.core.take_consequence(answers.pop(0))
        state = {
            "mode": arrays["state_mode"][i],
            "station": arrays["state_commanded_by"][i],
            "eta": arrays["state_eta"][i],
            "setpoint": arrays["state_setpoint"][i],
            "tau": arrays["tau_commanded"][i],
        }
        frame = loop.take_state(t_ns, **state)
        if frame is None and t_ns in setpoints:
            frame = loop.take_forces(t_ns, forces[setpoints[t_ns]])
        if frame is not None:
            frames.append(frame)
    return score(frames, config.publish_period_s, limits, loop.core.history)
