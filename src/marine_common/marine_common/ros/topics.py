"""The graph's topics: one registry of name, type, QoS and who publishes and subscribes.

The nodes create their publishers and subscriptions from it, the recorder
records every entry, the orchestrator waits for its publishers and
subscribers before time starts, and the bag reader decodes by it.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from rclpy.qos import DurabilityPolicy, QoSProfile

from marine_common.ros.graph_nodes import ALLOCATOR, CONTROLLER, LOOP_NODES, SIM
from marine_common.ros.graph_nodes import CONSEQUENCE as CONSEQUENCE_NODE
from marine_common.ros.graph_nodes import GUIDANCE as GUIDANCE_NODE
from marine_common.ros.qos import control_qos, diagnostics_qos, status_qos


def message_class(type_name: str) -> type:
    """The Python class of a 'pkg/msg/Type' name (ValueError for another kind)."""
    package, kind, name = type_name.split("/")
    if kind != "msg":
        raise ValueError("not a message type")
    return getattr(importlib.import_module(f"{package}.msg"), name)


@dataclass(frozen=True)
class Topic:
    name: str
    type_name: str  # "pkg/msg/Type"
    publishers: tuple[str, ...]  # graph nodes that publish it
    subscribers: tuple[str, ...]  # graph nodes that subscribe to it (the recorder takes every topic)
    per_step: bool = True  # one message per lockstep step: the "nothing lost" set
    latched: bool = False  # transient local: a reader that joins later gets the latest (status_qos)
    latched_depth: int = 10  # latched: how many of the latest a reader that joins later gets
    recorded_latched: bool = False  # the recorder also takes what was published before it matched
    open_publishers: bool = False  # any node may publish it (a pilot's station): no stranger census there
    optional: bool = False  # published only when a run asks for it: the start does not wait for its publishers

    def msg_class(self) -> type:
        return message_class(self.type_name)

    def qos(self, depth: int | None = None) -> QoSProfile:
        """The topic's QoS; ``depth`` given (a recorder's deep queue): reliable with that depth."""
        if depth is not None:
            qos = control_qos(depth)
            if self.recorded_latched:  # what was published before this reader matched reaches it too
                qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
            return qos
        if self.latched:
            return status_qos(self.latched_depth)
        return control_qos() if self.per_step else diagnostics_qos()


# The controller takes its time from the /odom stamps, not from /clock.
CLOCK = Topic("/clock", "rosgraph_msgs/msg/Clock", (SIM,), (ALLOCATOR,))
ODOM = Topic("/odom", "nav_msgs/msg/Odometry", (SIM,), (CONTROLLER,))
# What the plant applied over each step: the allocator holds it against its plan (delivery, faults).
APPLIED_WRENCH = Topic("/applied_wrench", "geometry_msgs/msg/WrenchStamped", (SIM,), (ALLOCATOR,))
TAU = Topic("/tau", "geometry_msgs/msg/Wrench", (CONTROLLER,), (ALLOCATOR,))
CONTROLLER_STATE = Topic("/controller_state", "marine_msgs/msg/ControllerState", (CONTROLLER,), ())
ALLOCATION_STATUS = Topic("/allocation_status", "marine_msgs/msg/AllocationStatus", (ALLOCATOR,), (CONTROLLER,))
# What the allocator may use: at start and on every reconfiguration, latched: a reader that joins
# later gets the one in force (AllocationCapacity.msg).
ALLOCATION_CAPACITY = Topic(
    "/allocation_capacity",
    "marine_msgs/msg/AllocationCapacity",
    (ALLOCATOR,),
    (CONTROLLER,),  # the largest axis forces: what a joystick's full deflection asks for
    per_step=False,
    latched=True,
    latched_depth=1,
    recorded_latched=True,  # the capacity of the start is in the bag, whenever the recorder joined
)
THRUSTER_SETPOINTS = Topic("/thruster_setpoints", "marine_msgs/msg/ThrusterSetpoints", (ALLOCATOR,), (SIM,))
# The thrusters' actual forces at each step's start, with /odom: the allocator plans from them.
THRUSTER_STATES = Topic("/thruster_states", "marine_msgs/msg/ThrusterStates", (SIM,), (ALLOCATOR,))
# Latched: the orchestrator, joining late, reads each node's endpoints_matched (readiness.py).
DIAGNOSTICS = Topic("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", LOOP_NODES, (), per_step=False, latched=True)
# Hull and thrust arrows (marine_sim), the reference path (ship_controller), every visualization_period.
VISUALIZATION = Topic("/visualization", "visualization_msgs/msg/MarkerArray", (SIM, CONTROLLER), (), per_step=False)

# The pilot's command (Twist, REP 103 body FLU, each in [-1, 1]): from stations outside the graph
# (Foxglove's Teleop panel, teleop_twist_keyboard, the console), so any publisher is expected.
PILOT_COMMAND = Topic(
    "/pilot/command", "geometry_msgs/msg/Twist", (), (CONTROLLER,), per_step=False, open_publishers=True
)

# The operator's guidance (marine_operator), every 0.1 s of sim time; it reads /controller_state,
# /thruster_setpoints and /allocation_capacity off the loop (the loop's matching does not wait for it).
GUIDANCE = Topic("/guidance", "marine_msgs/msg/Guidance", (GUIDANCE_NODE,), (), per_step=False)

# Each loop node's snapshot at the cuts on its snapshot_period_s grid (marine_msgs/LoopSnapshot), and the
# consequence analysis they feed (docs/consequence.md); both off the loop.
SNAPSHOTS = {
    node: Topic(f"/snapshot/{node}", "marine_msgs/msg/LoopSnapshot", (node,), (), per_step=False, optional=True)
    for node in LOOP_NODES
}
CONSEQUENCE = Topic(
    "/consequence",
    "marine_msgs/msg/ConsequenceAnalysis",
    (CONSEQUENCE_NODE,),
    (GUIDANCE_NODE,),
    per_step=False,
    optional=True,
)

TOPICS: tuple[Topic, ...] = (
    CLOCK,
    ODOM,
    APPLIED_WRENCH,
    TAU,
    CONTROLLER_STATE,
    ALLOCATION_STATUS,
    THRUSTER_SETPOINTS,
    THRUSTER_STATES,
    ALLOCATION_CAPACITY,
    PILOT_COMMAND,
    GUIDANCE,
    *SNAPSHOTS.values(),
    CONSEQUENCE,
    DIAGNOSTICS,
    VISUALIZATION,
)
BY_NAME = {t.name: t for t in TOPICS}
LOOP_TOPICS = tuple(t.name for t in TOPICS if t.per_step)
