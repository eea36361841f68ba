"""The scenario's closed loop with the pure cores and no ROS at all: the compute-only ceiling.

Same cores, same parameters (the nodes' parameter files and the scenario's
overrides) and the same data flow as the graph in lockstep: the plant's
state goes to the controller with the allocator's answer to the previous
command, the command to the allocator with the thrusters' actual forces
(/thruster_states), its setpoints (in polar form, as published) to the
plant. What this loop costs per step is the mathematics; what the graph
costs beyond it is messaging.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from marine_bringup.scenarios.scenario import Scenario


@dataclass
class LoopResult:
    steps: int
    wall_s: float
    sim_s: float
    position_error_m: np.ndarray  # (steps,) |[x - x_d, y - y_d]| per controller step
    heading_error_rad: np.ndarray  # (steps,) psi - psi_d, wrapped
    anti_windup_state: np.ndarray  # (steps, 3) the law's anti_windup_state after each step
    limit_shortfall: np.ndarray  # (steps, 3) the allocator's limit-caused shortfall (N, N, Nm) per step
    combination: np.ndarray  # (steps,) the region combination chosen (paper Table 3 numbering, 1-based)
    tau: np.ndarray  # (steps, 3) the controller's command [X, Y, N] (N, N, Nm) per step

    @property
    def real_time_factor(self) -> float:
        return self.sim_s / self.wall_s


def run_closed_loop(scenario: Scenario, duration_s: float | None = None, solver: str | None = None) -> LoopResult:
    """The scenario's loop on the cores built as the nodes build them (``preflight.build_cores``)."""
    from marine_bringup.run.preflight import build_cores
    from marine_common.polar import polar_setpoint

    cores = build_cores(scenario, solver=solver)
    plant, controller, allocator, vessel = cores.plant, cores.controller, cores.allocator, cores.vessel
    steps = round((duration_s or scenario.duration) / plant.dt)
    errors, heading = np.empty(steps), np.empty(steps)
    zeta, shortfalls = np.empty((steps, 3)), np.empty((steps, 3))
    combination = np.empty(steps, dtype=int)
    taus = np.empty((steps, 3))
    shortfall = None
    forces = np.empty((len(vessel.thrusters), 2))
    started = time.perf_counter()
    for k in range(steps):
        step = controller.step(plant.t_ns / 1e9, plant.eta, plant.nu, shortfall)
        out = step.output
        errors[k] = float(np.hypot(out.eta_error[0], out.eta_error[1]))
        heading[k], zeta[k] = out.eta_error[2], out.anti_windup_state
        taus[k] = out.tau
        allocator.observe(plant.thrusters.actual)  # /thruster_states: the state the plan starts from
        result = allocator.allocate(out.tau)
        shortfall = shortfalls[k] = result.limit_shortfall
        combination[k] = result.combination
        for i, (thruster, piece, u) in enumerate(zip(vessel.thrusters, result.pieces, result.u, strict=True)):
            polar = polar_setpoint(thruster, piece, u)
            forces[i] = polar.force_surge_n, polar.force_sway_n
        plant.command(forces, result.pieces)  # each meant for its piece, as ThrusterSetpoint.region says
        plant.step()
    wall = time.perf_counter() - started
    return LoopResult(steps, wall, steps * plant.dt, errors, heading, zeta, shortfalls, combination, taus)
