"""Thruster feedback: the deadlock of a plan made from predictions only, and its end (no ROS).

The nodes' own loops (``SimLoop``, ``AllocationLoop``) and the controller core run the
actuator scenario in lockstep order, with setpoints messages lost on the way to the plant: over
such a step the thrusters follow the step before's command. The allocator then predicts an
actual force the plant does not have. Without the plant's /thruster_states nothing brings the
two back: the rate-aware plan is never delivered again and the ship is lost (real time, as a
vessel runs, loses such steps as a matter of course). With them, each step is planned from the
measured state, and every step whose command arrives is delivered exactly.
"""

from dataclasses import replace

import numpy as np
import pytest

from marine_bringup.run.preflight import build_cores, checked_values, node_values
from marine_bringup.scenarios.scenario import load_scenario
from marine_common.configs import from_mapping
from marine_common.polar import polar_setpoint
from marine_sim.config import SimConfig
from marine_sim.sim_loop import SimLoop
from thrust_allocator.allocation_loop import AllocationLoop
from thrust_allocator.config import AllocatorConfig

SCENARIO = "config/scenarios/paper_ellipse_actuators.yaml"
LOST = set(range(700, 901, 3))  # steps whose setpoints never reach the plant (7-9 s)
STEPS = 2500  # 25 s
ONE_STEP = 10_000_000  # ns


def run(feedback: bool) -> dict[str, np.ndarray]:
    """The loop with the ``LOST`` setpoints dropped; per step the gap |applied - planned| (largest
    component, N or Nm) and the position error (m)."""
    scenario = load_scenario(SCENARIO)
    values = {n: checked_values(n, node_values(scenario, n)) for n in ("marine_sim", "thrust_allocator")}
    allocator = replace(from_mapping(AllocatorConfig, values["thrust_allocator"]), solver="daqp")
    sim, allocation = SimLoop(from_mapping(SimConfig, values["marine_sim"])), AllocationLoop(allocator)
    controller = build_cores(scenario).controller
    plant, vessel = sim.plant, allocation.vessel
    sim.start(0.0)
    gap, error = np.empty(STEPS), np.empty(STEPS)
    shortfall = None
    for k in range(STEPS):
        t_ns = plant.t_ns
        if feedback:  # /thruster_states, published with /odom
            bank = plant.thrusters
            states = [
                (t.name, f[0], f[1], p) for t, f, p in zip(vessel.thrusters, bank.actual, bank.pieces, strict=True)
            ]
            allocation.take_states(t_ns, states)
        out = controller.step(t_ns / 1e9, plant.eta, plant.nu, shortfall).output
        error[k] = np.hypot(*out.eta_error[:2])
        command, stamp = allocation.take_tau(out.tau)
        result, _, _ = allocation.answer(command, t_ns if stamp is None else stamp)
        shortfall = result.limit_shortfall
        if k not in LOST:
            setpoints = [
                polar_setpoint(t, p, u) for t, p, u in zip(vessel.thrusters, result.pieces, result.u, strict=True)
            ]
            sim.take_setpoints(t_ns, [(s.name, s.force_surge_n, s.force_sway_n, s.region) for s in setpoints])
        report = sim.advance()
        assert report.in_time == (k not in LOST)
        allocation.take_clock(plant.t_ns)
        gap[k] = np.max(np.abs(plant.applied_tau - result.tau_achieved))
        allocation.take_applied(t_ns, plant.applied_tau)
    return {"gap": gap, "error": error, "alarm": allocation.delivery.alarm}


@pytest.fixture(scope="module")
def without():
    return run(feedback=False)


@pytest.fixture(scope="module")
def with_feedback():
    return run(feedback=True)


def test_without_feedback_a_few_lost_setpoints_leave_a_plan_that_is_never_delivered_again(without):
    after = slice(max(LOST) + 1, None)
    assert np.all(without["gap"][:700] <= 1e-6)  # exact until the first loss
    # Long after the last loss the gap has not closed: a deadlock, and the ship is lost.
    assert np.min(without["gap"][-500:]) > 1.0
    assert np.max(without["error"][after]) > 1.0
    assert without["alarm"] is not None and without["alarm"].startswith("plan not delivered since")


def test_with_feedback_every_step_whose_command_arrives_is_delivered_exactly(with_feedback):
    gap = with_feedback["gap"]
    arrived = np.array([k not in LOST for k in range(STEPS)])
    assert np.all(gap[arrived] <= 1e-6)
    assert np.max(gap[~arrived]) > 1e-3  # a lost one is not: the thrusters followed the step before
    assert with_feedback["alarm"] is None
    error = with_feedback["error"]
    assert error[-1] < 0.1 and error[-1] < error[-500] / 2  # the ship is kept, converging again
