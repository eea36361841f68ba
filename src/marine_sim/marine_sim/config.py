"""marine_sim's configuration: every parameter with its default, written once.

The node declares its ROS parameters from :class:`SimConfig`'s defaults,
``config/marine_sim.yaml`` repeats them for users (a test checks that they
agree), the plant's parts take their defaults from here, and
``plant.build_plant`` makes the plant from a config, in the node and in the
compute-only loop alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from marine_common.configs import PAPER_STEP_S
from marine_common.publisher_census import ForeignPublisherConfig

PAPER_INITIAL_POSE = (0.0, 0.0, math.pi / 3.0)  # eta0 (m, m, rad), paper section 4.1


@dataclass(frozen=True)
class SimConfig(ForeignPublisherConfig):
    vessel_file: str = ""  # vessel description YAML; empty: marine_common's Cybership II
    dt: float = PAPER_STEP_S  # s, fixed-step RK4
    mode: str = "lockstep"  # lockstep | realtime
    real_time_factor: float = 1.0  # realtime mode: sim s per wall s
    autostart: bool = True  # false: wait for ~/start
    duration: float = 0.0  # s of sim time; 0: run until stopped
    lockstep_timeout: float = 2.0  # wall s to wait for the answer to a step
    lockstep_degraded_timeout: float = 0.01  # wall s per step after a missed answer
    command_timeout: float = 0.5  # sim s after which a command is stale: zero thrust
    initial_pose: tuple[float, float, float] = PAPER_INITIAL_POSE  # eta0 [x, y, psi] (m, m, rad), NED
    initial_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)  # nu0 [u, v, r] (m/s, m/s, rad/s)
    disturbance: str = "paper"  # paper (section 4.1) | none | constant
    disturbance_constant: tuple[float, float, float] = (0.0, 0.0, 0.0)  # Delta [X, Y, N] (N, N, Nm)
    # true: each thruster's force follows its command by the vessel file's dynamics (lag, force and
    # turn rates; marine_common.actuator_model); false: at once (the paper has none)
    actuator_dynamics: bool = False
    current: str = "none"  # none (the paper) | constant | gauss_markov (current.py)
    current_speed: float = 0.0  # m/s (gauss_markov: the mean)
    current_direction: float = 0.0  # rad, toward which the water flows, from north clockwise (NED)
    current_speed_sigma: float = 0.0  # m/s, gauss_markov: stationary standard deviation of the speed
    current_direction_sigma: float = 0.0  # rad, gauss_markov: that of the direction
    current_time_constant: float = 300.0  # s, gauss_markov: correlation time of both
    current_seed: int = 0  # gauss_markov: random generator seed
    visualization_period: float = 0.5  # sim s between /visualization markers (hull, thrust); 0: none
    fault_events: str = ""  # "T THRUSTER FAULT [ARGS]; ..." (faults.py); empty: none
