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
    current: str = param("none", "Ocean current: none (the paper), constant, gauss_markov or ramp (current.py)")
    current_speed: float = param(0.0, "Current speed (m/s); gauss_markov: its mean; ramp: its final speed")
    current_direction: float = param(
        0.0,
        "Direction the water flows toward (rad from north, clockwise); gauss_markov: its mean",
    )
    current_speed_sigma: float = param(0.0, "gauss_markov: speed std deviation (m/s)")
    current_direction_sigma: float = param(0.0, "gauss_markov: direction std deviation (rad)")
    current_time_constant: float = param(300.0, "gauss_markov: correlation time (s)")
    current_seed: int = param(0, "gauss_markov: random seed")
    current_ramp_start: float = param(0.0, "ramp: sim time the current starts to build (s)")
    current_ramp_duration: float = param(60.0, "ramp: time from still water to current_speed (s)")
    wind_speed: float = param(
        0.0, "Wind: full-scale 1-hour mean at 10 m (m/s), Froude-scaled to the vessel (sea.py); 0: no wind"
    )
    wind_direction: float = param(0.0, "Wind: where it comes from (deg from north, clockwise)")
    wind_gust: str = param("npd", "Wind gusts: npd (ISO 19901-1's spectrum, wind.py) or none")
    wind_seed: int = param(0, "Wind gusts: random seed")
    waves_hs: float = param(0.0, "Waves: full-scale significant height (m), Froude-scaled (sea.py); 0: no waves")
    waves_tp: float = param(8.0, "Waves: full-scale JONSWAP peak period (s)")
    waves_gamma: float = param(3.3, "Waves: JONSWAP peak enhancement (1-7)")
    waves_direction: float = param(0.0, "Waves: where they come from (deg from north, clockwise)")
    waves_seed: int = param(0, "Waves: random seed of the phases")
    sea_ramp_duration: float = param(
        0.0, "Wind and waves build linearly from nothing over this model-scale time (s); 0: at full strength at once"
    )
    waves_drift: str = param(
        "newman", "Waves: newman (mean and slowly varying drift, Newman's approximation) or mean (its mean only)"
    )
    snapshot_period_s: float = param(
        0.0,
        "Sim seconds between snapshots of the loop on /snapshot/NODE for the consequence analysis "
        "(docs/consequence.md); 0: none",
    )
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
