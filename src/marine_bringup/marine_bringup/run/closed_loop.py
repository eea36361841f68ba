"""The scenario's closed loop on the nodes' own loops and no ROS at all: the lockstep graph in fast time.

The three loop objects the nodes own (``SimLoop``, ``ControlLoop``,
``AllocationLoop``: every policy between the messages and the cores, faults,
thruster events, the scripted pilot and the allocation sync included) are
built from the same parameters (the nodes' parameter files and the scenario's
overrides) and called in the order the lockstep graph calls them, with the
messages' values as the messages carry them:

1. the plant's state of step k: /thruster_states (the actual forces) and
   /clock to the allocator, /odom to the controller (the heading wrapped and
   through the quaternion, ``odom_pose``);
2. the controller's /tau to the allocator, answered at t_k; a capacity that
   changed to the controller (/allocation_capacity);
3. /thruster_setpoints to the plant, /allocation_status to the controller;
4. the step; then /applied_wrench of step k to the allocator (its delivery
   check and fault detection), which the graph's allocator takes before the
   /tau of step k + 1, which waits for the controller.

So a lockstep run of the graph and this loop give the same numbers, to the
bit (``test/test_closed_loop_graph.py``). What it costs per step is the
mathematics; what the graph costs beyond it is messaging.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from marine_bringup.scenarios.scenario import Scenario
from marine_common.frames import quaternion_to_yaw, wrap_angle, yaw_to_quaternion
from marine_common.ros.graph_nodes import LOOP_NODES
from marine_common.thruster_pairs import Pair


def odom_pose(eta: np.ndarray) -> np.ndarray:
    """``eta`` (3,) as the controller reads it back from /odom: the heading wrapped and through
    the quaternion (``ros.conversions.fill_odometry`` and ``odometry_to_state``)."""
    psi = quaternion_to_yaw(*yaw_to_quaternion(wrap_angle(float(eta[2]))))
    return np.array([eta[0], eta[1], psi])


def force_pairs(names: tuple[str, ...], forces: np.ndarray, pieces) -> list[Pair]:
    """Per-thruster (name, surge N, sway N, piece) as /thruster_states and /thruster_setpoints carry them."""
    return [(n, float(f[0]), float(f[1]), int(p)) for n, f, p in zip(names, forces, pieces, strict=True)]


@dataclass
class StepRecord:
    """What one step of the loop shows (module docstring's order)."""

    t_s: float  # sim time of the state the controller answered (s)
    eta: np.ndarray  # (3,) that state's pose as /odom carries it [x, y, psi] (m, m, rad)
    nu: np.ndarray  # (3,) its velocity [u, v, r] (m/s, m/s, rad/s)
    controller: Any  # ship_controller.control_loop.LoopStep, or None: no measurement processed
    allocation: Any  # thrust_allocator.allocator.AllocationResult
    applied: np.ndarray  # (3,) the wrench the thrusters applied over the step (N, N, Nm), /applied_wrench


class ClosedLoop:
    """The three loops of one scenario (``preflight.build_loops``) stepped as the lockstep graph steps them."""

    def __init__(self, loops: Any) -> None:
        self.sim, self.control, self.allocation = loops.sim, loops.control, loops.allocation
        self.names = self.sim.vessel.thruster_names
        self.sim.start(0.0)
        self._tell_capacity(self.allocation.capacity_in_force)  # latched: the controller has it before step 0

    def _tell_capacity(self, capacity: Any) -> None:
        if capacity is not None:
            self.control.take_axis_forces(capacity.axis_max, capacity.axis_min)

    @property
    def t_ns(self) -> int:
        return self.sim.plant.t_ns

    def snapshots(self) -> dict[str, Any]:
        """Each loop's snapshot at the cut before the next step (docs/consequence.md), by node."""
        done_ns = self.sim.plant.t_ns - self.sim.plant.dt_ns  # the step every loop has finished
        return {
            "marine_sim": self.sim.snapshot(done_ns),
            "ship_controller": self.control.snapshot(done_ns),
            "thrust_allocator": self.allocation.snapshot(done_ns),
        }

    @classmethod
    def from_snapshots(cls, snapshots: dict[str, Any]) -> ClosedLoop:
        """The loop restored from the three snapshots of one cut (SnapshotError with the reason)."""
        from marine_bringup.run.preflight import Loops
        from marine_common.snapshot import SnapshotError
        from marine_sim.sim_loop import SimLoop
        from ship_controller.control_loop import ControlLoop
        from thrust_allocator.allocation_loop import AllocationLoop

        missing = sorted(set(LOOP_NODES) - set(snapshots))
        if missing:
            raise SnapshotError(f"no snapshot of {', '.join(missing)}")
        steps = {s.t_ns for s in snapshots.values()}
        if len(steps) != 1:
            raise SnapshotError(f"the snapshots are of different steps ({sorted(steps)} ns): not one cut")
        loop = cls(
            Loops(
                SimLoop.from_snapshot(snapshots["marine_sim"]),
                ControlLoop.from_snapshot(snapshots["ship_controller"]),
                AllocationLoop.from_snapshot(snapshots["thrust_allocator"]),
            )
        )
        done_ns = steps.pop()
        if loop.allocation.awaits_applied(done_ns):  # its snapshot came before that wrench: the plant has it
            capacity, _ = loop.allocation.take_applied(done_ns, loop.sim.plant.applied_tau)
            loop._tell_capacity(capacity)
        return loop

    def step(self) -> StepRecord:
        """One lockstep step (module docstring)."""
        plant = self.sim.plant
        t_ns = plant.t_ns
        bank = plant.thrusters
        self.allocation.take_states(t_ns, force_pairs(self.names, bank.actual, bank.pieces))
        self.allocation.take_clock(t_ns)
        eta, nu = odom_pose(plant.eta), plant.nu.copy()
        ready, _ = self.control.take_measurement(t_ns, eta, nu)
        done = self.control.step(ready) if ready is not None else None
        result = None
        if done is not None:
            command, answer_ns = self.allocation.take_tau(done.step.output.tau)
            if answer_ns is not None:
                result, capacity, _ = self.allocation.answer(command, answer_ns)
                self._tell_capacity(capacity)
                self.sim.take_setpoints(answer_ns, force_pairs(self.names, result.u, result.pieces))
                self.control.take_status(answer_ns, result.limit_shortfall)
        self.sim.advance()
        capacity, _ = self.allocation.take_applied(t_ns, plant.applied_tau)
        self._tell_capacity(capacity)
        return StepRecord(t_ns / 1e9, eta, nu, done, result, plant.applied_tau.copy())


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
    eta: np.ndarray  # (steps, 3) the pose [x, y, psi] (m, m, rad) the controller saw at each step, as /odom carries it

    @property
    def real_time_factor(self) -> float:
        return self.sim_s / self.wall_s


def run_closed_loop(scenario: Scenario, duration_s: float | None = None, solver: str | None = None) -> LoopResult:
    """The scenario's loop from t = 0 on the loops built as the nodes build them (``preflight.build_loops``)."""
    from marine_bringup.run.preflight import build_loops

    loop = ClosedLoop(build_loops(scenario, solver=solver))
    dt = loop.sim.plant.dt
    steps = round((duration_s or scenario.duration) / dt)
    errors, heading = np.zeros(steps), np.zeros(steps)
    zeta, shortfalls, taus, etas = (np.zeros((steps, 3)) for _ in range(4))
    combination = np.zeros(steps, dtype=int)
    started = time.perf_counter()
    for k in range(steps):
        record = loop.step()
        etas[k] = record.eta
        if record.controller is not None:
            out = record.controller.step.output
            errors[k] = float(np.hypot(out.eta_error[0], out.eta_error[1]))
            heading[k], zeta[k], taus[k] = out.eta_error[2], out.anti_windup_state, out.tau
        if record.allocation is not None:
            shortfalls[k], combination[k] = record.allocation.limit_shortfall, record.allocation.combination
    wall = time.perf_counter() - started
    return LoopResult(steps, wall, steps * dt, errors, heading, zeta, shortfalls, combination, taus, etas)
