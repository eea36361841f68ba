"""Check a run's node configuration before anything starts, and build the pure cores from it.

Each node's effective parameters (its parameter file, the scenario's
overrides, the run's own) are checked with the node's own parameter specs,
then the cores are built from them exactly as the nodes build them: a bad
value, a vessel file that does not load or a combination the controller
refuses is reported here, with the node's name, before a run folder, a
domain lock or a process exists. The compute-only loop builds its cores here
too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from marine_bringup.scenarios.scenario import Scenario, read_params_file
from marine_common.ros.graph_nodes import LOOP_NODES, NODES


class StartupRefusedError(ValueError):
    """A node could not start with this configuration; ``node`` names it."""

    def __init__(self, node: str, reason: str) -> None:
        super().__init__(f"{node}: {reason}")
        self.node = node


@dataclass
class Cores:
    plant: Any  # marine_sim.plant.Plant
    controller: Any  # ship_controller.controller.ShipController
    allocator: Any  # thrust_allocator.allocator.ThrustAllocator
    vessel: Any  # marine_common.vessel.Vessel (the allocator's)


@dataclass
class Loops:
    sim: Any  # marine_sim.sim_loop.SimLoop
    control: Any  # ship_controller.control_loop.ControlLoop
    allocation: Any  # thrust_allocator.allocation_loop.AllocationLoop


def node_values(scenario: Scenario, node: str, overrides: dict[str, dict[str, Any]] | None = None) -> dict[str, Any]:
    """The node's parameters for the run: its parameter file, the scenario's overrides, the run's."""
    return {
        **read_params_file(scenario.params_file(node)),
        **scenario.node_overrides(node),
        **((overrides or {}).get(node, {})),
    }


def checked_values(node: str, values: dict[str, Any]) -> dict[str, Any]:
    """``values`` normalized by the node's specs (defaults filled in); StartupRefusedError lists every bad one."""
    specs, out, errors = NODES[node].specs(), {}, []
    for name, spec in specs.items():
        try:
            out[name] = spec.check(values.get(name, spec.default))
        except ValueError as exc:
            errors.append(f"{name}: {exc}")
    if errors:
        raise StartupRefusedError(node, "invalid parameters: " + "; ".join(errors))
    return out


def build_cores(
    scenario: Scenario, overrides: dict[str, dict[str, Any]] | None = None, solver: str | None = None
) -> Cores:
    """The three cores of the run (StartupRefusedError naming the node that would not start)."""
    from marine_common.configs import from_mapping
    from marine_common.vessel import VesselError, load_vessel_file
    from marine_sim.config import SimConfig
    from marine_sim.faults import FaultSchedule
    from marine_sim.plant import build_plant
    from ship_controller.config import ControllerConfig
    from ship_controller.controller import build_controller
    from thrust_allocator.allocator import build_allocator
    from thrust_allocator.config import AllocatorConfig
    from thrust_allocator.supervision.capacity import CapacitySchedule

    values = loop_values(scenario, overrides, solver)
    node = "marine_sim"
    try:
        sim = from_mapping(SimConfig, values[node])
        plant = build_plant(sim, load_vessel_file(sim.vessel_file))
        FaultSchedule(plant.thrusters.vessel, sim.fault_events)  # the events parse and name its thrusters
        node = "ship_controller"
        controller = build_controller(from_mapping(ControllerConfig, values[node]))
        node = "thrust_allocator"
        config = from_mapping(AllocatorConfig, values[node])
        vessel = load_vessel_file(config.vessel_file)
        allocator = build_allocator(config, vessel)
        CapacitySchedule(vessel, config.thruster_events)
    except (VesselError, ValueError, OSError) as exc:
        raise StartupRefusedError(node, str(exc)) from None
    return Cores(plant, controller, allocator, vessel)


def loop_values(
    scenario: Scenario, overrides: dict[str, dict[str, Any]] | None = None, solver: str | None = None
) -> dict[str, dict[str, Any]]:
    """Each loop node's checked parameters for the run (StartupRefusedError naming a bad one)."""
    values = {node: checked_values(node, node_values(scenario, node, overrides)) for node in LOOP_NODES}
    if solver is not None:
        values["thrust_allocator"]["solver"] = solver
    return values


def build_loops(
    scenario: Scenario, overrides: dict[str, dict[str, Any]] | None = None, solver: str | None = None
) -> Loops:
    """The three nodes' loops (``SimLoop``, ``ControlLoop``, ``AllocationLoop``) of the run, as the
    nodes build them (StartupRefusedError naming the node that would not start)."""
    from marine_common.configs import from_mapping
    from marine_common.vessel import VesselError
    from marine_sim.config import SimConfig
    from marine_sim.sim_loop import SimLoop
    from ship_controller.config import ControllerConfig
    from ship_controller.control_loop import ControlLoop
    from thrust_allocator.allocation_loop import AllocationLoop
    from thrust_allocator.config import AllocatorConfig

    values = loop_values(scenario, overrides, solver)
    built = []
    for node, config_class, loop_class in (
        ("marine_sim", SimConfig, SimLoop),
        ("ship_controller", ControllerConfig, ControlLoop),
        ("thrust_allocator", AllocatorConfig, AllocationLoop),
    ):
        try:
            built.append(loop_class(from_mapping(config_class, values[node])))
        except (VesselError, ValueError, OSError) as exc:
            raise StartupRefusedError(node, str(exc)) from None
    return Loops(*built)
