"""The graph's nodes: one registry of name, package, executable, node class and core config.

The topic registry (``topics.py``) names publishers and subscribers by these
names; the orchestrator starts each node from its executable or, composed,
from its class; preflight checks a node's parameters with the specs its
module declares; the configuration tests hold each node's YAML file and
declared parameters against its config dataclass. Classes are named as
``module:Class`` strings and imported only when asked for, so this registry
imports none of the packages above it.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

SIM, CONTROLLER, ALLOCATOR = "marine_sim", "ship_controller", "thrust_allocator"
RECORDER = "recorder"  # the recorder node takes every topic
LIVE_VIEW = "live_view"  # the Foxglove server of a run (--foxglove): takes every topic, publishes none
GUIDANCE = "guidance"  # the operator's guidance: off the loop, in every run
CONSEQUENCE = "consequence_analysis"  # the online consequence analysis: off the loop, with --consequence
LOOP_NODES = (SIM, CONTROLLER, ALLOCATOR)  # the nodes of the control loop, in the loop's order


def _load(path: str) -> Any:
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


@dataclass(frozen=True)
class GraphNode:
    name: str  # ROS node name
    package: str  # ROS package whose lib/<package>/ holds the executable
    executable: str  # console script
    node_class: str  # "module:Class" of the rclpy node, the same in its own process and composed
    config_class: str  # "module:Class" of the config dataclass: every parameter with its default
    params_file: str  # the package's parameter YAML, relative to its share directory

    def load_class(self) -> type:
        return _load(self.node_class)

    def load_config_class(self) -> type:
        return _load(self.config_class)

    def params_path(self) -> Path:
        """The installed parameter YAML of the node's package."""
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory(self.package)) / self.params_file

    def specs(self) -> dict[str, Any]:
        """The node's parameter specs by name, as it declares them (``executor`` included): the
        ``SPECS`` of its class's module."""
        from marine_common.ros.parameters import EXECUTOR_SPEC

        module = importlib.import_module(self.node_class.partition(":")[0])
        return {s.name: s for s in (*module.SPECS, EXECUTOR_SPEC)}


NODES: dict[str, GraphNode] = {
    n.name: n
    for n in (
        GraphNode(
            SIM,
            "marine_sim",
            "sim_node",
            "marine_sim.sim_node:SimNode",
            "marine_sim.config:SimConfig",
            "config/marine_sim.yaml",
        ),
        GraphNode(
            CONTROLLER,
            "ship_controller",
            "controller_node",
            "ship_controller.controller_node:ControllerNode",
            "ship_controller.config:ControllerConfig",
            "config/ship_controller.yaml",
        ),
        GraphNode(
            ALLOCATOR,
            "thrust_allocator",
            "allocator_node",
            "thrust_allocator.allocator_node:AllocatorNode",
            "thrust_allocator.config:AllocatorConfig",
            "config/thrust_allocator.yaml",
        ),
        GraphNode(
            RECORDER,
            "marine_bringup",
            "recorder",
            "marine_bringup.nodes.recorder:RecorderNode",
            "marine_bringup.nodes.recorder_config:RecorderConfig",
            "config/recorder.yaml",
        ),
        GraphNode(
            LIVE_VIEW,
            "marine_operator",
            "live_view",
            "marine_operator.live_view_node:LiveViewNode",
            "marine_operator.live_view.config:LiveViewConfig",
            "config/live_view.yaml",
        ),
        GraphNode(
            GUIDANCE,
            "marine_operator",
            "guidance_node",
            "marine_operator.guidance_node:GuidanceNode",
            "marine_operator.guidance.config:GuidanceConfig",
            "config/guidance.yaml",
        ),
        GraphNode(
            CONSEQUENCE,
            "marine_bringup",
            "consequence_analysis",
            "marine_bringup.nodes.consequence_node:ConsequenceNode",
            "marine_bringup.consequence.config:ConsequenceConfig",
            "config/consequence_analysis.yaml",
        ),
    )
}
