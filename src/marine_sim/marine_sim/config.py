"""marine_sim's configuration: every parameter with its default, written once.

Each field is a ``param``: its default and its description. The node
declares its ROS parameters from them, ``config/marine_sim.yaml`` is written
from them (``scripts/write_parameter_files.py``; a test checks it), the
plant's parts take their defaults from here, and
``plant.build_plant`` makes the plant from a config, in the node and in the
compute-only loop alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from marine_common.configs import PAPER_STEP_S, param
from marine_common.publisher_census import ForeignPublisherConfig

PAPER_INITIAL_POSE = (0.0, 0.0, math.pi / 3.0)  # eta0 (m, m, rad), paper section 4.1


@dataclass(frozen=True)
class SimConfig(ForeignPublisherConfig):
    """marine_sim parameters: the Cybership II plant of paper section 4.1, its disturbance and thrusters."""

    vessel_file: str = param("", "Vessel description YAML; empty: marine_common's Cybership II")
    dt: float = param(PAPER_STEP_S, "Integration step (s), fixed-step RK4")
    mode: str = param("lockstep", "lockstep or realtime")
    real_time_factor: float = param(1.0, "realtime mode: sim seconds per wall second")
    autostart: bool = param(True, "Start stepping at once; false: wait for ~/start")
    duration: float = param(0.0, "Stop stepping at this sim time (s); 0: run until stopped")
    lockstep_timeout: float = param(2.0, "lockstep: wall seconds to wait for the answer to a step")
    lockstep_degraded_timeout: float = param(
        0.01,
        "lockstep: wall seconds to wait per step after a missed answer, until answers return",
    )
    command_timeout: float = param(0.5, "Sim seconds after which a command is stale: zero thrust")
    initial_pose: tuple[float, float, float] = param(PAPER_INITIAL_POSE, "eta0 = [x, y, psi] (m, m, rad), NED")
    initial_velocity: tuple[float, float, float] = param((0.0, 0.0, 0.0), "nu0 = [u, v, r] (m/s, m/s, rad/s)")
    disturbance: str = param("paper", "paper (section 4.1), none or constant")
    disturbance_constant: tuple[float, float, float] = param((0.0, 0.0, 0.0), "Constant Delta [X, Y, N] (N, N, Nm)")
    actuator_dynamics: bool = param(
        False,
        "Thrusters follow their commands by the vessel file's dynamics (lag, force and turn rates); false: at "
        "once, as in the paper",
    )
    current: str = param("none", "Ocean current: none (the paper), constant or gauss_markov (current.py)")
    current_speed: float = param(0.0, "Current speed (m/s); gauss_markov: its mean")
    current_direction: float = param(
        0.0,
        "Direction the water flows toward (rad from north, clockwise); gauss_markov: its mean",
    )
    current_speed_sigma: float = param(0.0, "gauss_markov: speed std deviation (m/s)")
    current_direction_sigma: float = param(0.0, "gauss_markov: direction std deviation (rad)")
    current_time_constant: float = param(300.0, "gauss_markov: correlation time (s)")
    current_seed: int = param(0, "gauss_markov: random seed")
    visualization_period: float = param(
        0.5,
        "Sim seconds between /visualization markers (hull, thrust arrows); 0: none",
    )
    fault_events: str = param(
        "",
        "Thruster faults 'T THRUSTER FAULT [ARGS]' separated by ';': stuck_zero, stuck_at FORCE_N ANGLE_DEG, "
        "reduced FACTOR, recover; applied when sim time reaches T (a past T: at the next step). Setting it "
        "replaces the pending events",
    )
