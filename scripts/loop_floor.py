#!/usr/bin/env python3
"""The framework's floor of the lockstep loop: the graph's topics passed by minimal rclpy nodes.

    scripts/loop_floor.py STEPS BAG_DIR

Three plain rclpy nodes (no project code but the message definitions and the
topic registry's names, types and QoS) pass, each lockstep step, the
messages the graph passes, in the same order and with the same sizes: the
plant /thruster_states, /clock and /odom; the controller, once the status answering its last
command is in, /tau and /controller_state; the allocator, at the last
/clock's time, /thruster_setpoints and /allocation_status; the plant, on the
setpoints of its step, /applied_wrench and the next /clock and /odom. The
project's recorder records every topic, and all four share one
EventsExecutor in one process, as in the composed runtime. No mathematics:
what the loop costs beyond this is the project's own. Prints one JSON line:
``{"ms_per_step": ..., "steps": ...}`` (steps 100 on, wall time).
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
import time
from pathlib import Path

WARM_UP_STEPS = 100


DT_NS = 10_000_000  # one step of the paper (ns)
THRUSTERS = ("tunnel", "main_port", "main_starboard")  # Cybership II's


def make_nodes(steps: int, done: list[float]):
    """The plant, controller and allocator stand-ins; ``done`` gets the ms per step after ``steps``."""
    return make_plant(steps, done), make_controller(), make_allocator()


def make_plant(steps: int, done: list[float]):
    """/thruster_states, /clock, /odom and /applied_wrench each step, the next step when its setpoints come."""
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock

    from marine_common.ros import topics as t
    from marine_msgs.msg import ThrusterSetpoints, ThrusterState, ThrusterStates

    dt_ns = DT_NS
    plant = Node("marine_sim")
    clock_pub = plant.create_publisher(Clock, t.CLOCK.name, t.CLOCK.qos())
    odom_pub = plant.create_publisher(Odometry, t.ODOM.name, t.ODOM.qos())
    wrench_pub = plant.create_publisher(WrenchStamped, t.APPLIED_WRENCH.name, t.APPLIED_WRENCH.qos())
    states_pub = plant.create_publisher(ThrusterStates, t.THRUSTER_STATES.name, t.THRUSTER_STATES.qos())
    states = ThrusterStates(thrusters=[ThrusterState(name=n, mode="forward") for n in THRUSTERS])
    state = {"k": 0, "t0": 0.0}

    def publish_state() -> None:
        k = state["k"]
        clock = Clock()
        clock.clock.sec, clock.clock.nanosec = divmod(k * dt_ns, 1_000_000_000)
        states.header.stamp = clock.clock
        states_pub.publish(states)  # first, as the plant: the allocator has them before the tick
        clock_pub.publish(clock)
        odom = Odometry()
        odom.header.stamp = clock.clock
        odom.pose.pose.position.x = float(k)
        odom_pub.publish(odom)

    def on_setpoints(msg: ThrusterSetpoints) -> None:
        if msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec != state["k"] * dt_ns:
            return
        state["k"] += 1
        if state["k"] == WARM_UP_STEPS:
            state["t0"] = time.perf_counter()
        if state["k"] >= steps:
            done.append((time.perf_counter() - state["t0"]) / (steps - WARM_UP_STEPS))
            return
        publish_state()
        applied = WrenchStamped()
        applied.header.stamp = msg.header.stamp
        wrench_pub.publish(applied)

    plant.create_subscription(ThrusterSetpoints, t.THRUSTER_SETPOINTS.name, on_setpoints, t.THRUSTER_SETPOINTS.qos())
    plant.start = publish_state

    return plant


def make_controller():
    """A /tau and a /controller_state for each /odom, held until the previous step's status came."""
    from geometry_msgs.msg import Wrench
    from nav_msgs.msg import Odometry
    from rclpy.node import Node

    from marine_common.ros import topics as t
    from marine_msgs.msg import AllocationStatus, ControllerState

    controller = Node("ship_controller")
    tau_pub = controller.create_publisher(Wrench, t.TAU.name, t.TAU.qos())
    state_pub = controller.create_publisher(ControllerState, t.CONTROLLER_STATE.name, t.CONTROLLER_STATE.qos())
    sync = {"commanded": None, "answered": None, "held": None}

    def answer(odom: Odometry) -> None:
        tau_pub.publish(Wrench())
        s = ControllerState()
        s.header.stamp = odom.header.stamp
        s.law = "rbfnn"
        state_pub.publish(s)
        sync["commanded"] = odom.header.stamp.sec * 1_000_000_000 + odom.header.stamp.nanosec

    def on_odom(odom: Odometry) -> None:
        if sync["commanded"] is not None and sync["answered"] != sync["commanded"]:
            sync["held"] = odom  # the status answering the last command is not in yet
            return
        answer(odom)

    def on_status(status: AllocationStatus) -> None:
        sync["answered"] = status.header.stamp.sec * 1_000_000_000 + status.header.stamp.nanosec
        if sync["held"] is not None and sync["answered"] == sync["commanded"]:
            held, sync["held"] = sync["held"], None
            answer(held)

    controller.create_subscription(AllocationStatus, t.ALLOCATION_STATUS.name, on_status, t.ALLOCATION_STATUS.qos())
    controller.create_subscription(Odometry, t.ODOM.name, on_odom, t.ODOM.qos())

    return controller


def make_allocator():
    """Setpoints and a status for each /tau, stamped with the last /clock; /thruster_states taken."""
    from geometry_msgs.msg import Wrench
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock

    from marine_common.ros import topics as t
    from marine_msgs.msg import AllocationStatus, ThrusterSetpoint, ThrusterSetpoints, ThrusterStates

    allocator = Node("thrust_allocator")
    setpoints_pub = allocator.create_publisher(ThrusterSetpoints, t.THRUSTER_SETPOINTS.name, t.THRUSTER_SETPOINTS.qos())
    status_pub = allocator.create_publisher(AllocationStatus, t.ALLOCATION_STATUS.name, t.ALLOCATION_STATUS.qos())
    now = {"clock": None}
    setpoints = ThrusterSetpoints()
    setpoints.thrusters = [
        ThrusterSetpoint(name=n, type="tunnel" if n == "tunnel" else "propeller_rudder", mode="forward")
        for n in THRUSTERS
    ]

    def on_clock(clock: Clock) -> None:
        now["clock"] = clock.clock

    def on_tau(_tau: Wrench) -> None:
        setpoints.header.stamp = now["clock"]
        setpoints_pub.publish(setpoints)
        status = AllocationStatus(solver="daqp", status_text="optimal")
        status.header.stamp = now["clock"]
        status_pub.publish(status)

    def on_states(states: ThrusterStates) -> None:
        now["states"] = states  # the thrusters' state the plan starts from

    allocator.create_subscription(Clock, t.CLOCK.name, on_clock, t.CLOCK.qos())
    allocator.create_subscription(Wrench, t.TAU.name, on_tau, t.TAU.qos())
    allocator.create_subscription(ThrusterStates, t.THRUSTER_STATES.name, on_states, t.THRUSTER_STATES.qos())
    return allocator


def main() -> int:
    steps, bag = int(sys.argv[1]), Path(sys.argv[2])
    import rclpy
    from rclpy.experimental import EventsExecutor

    from marine_bringup.nodes.recorder import RecorderNode

    rclpy.init()
    done: list[float] = []
    plant, controller, allocator = make_nodes(steps, done)
    with contextlib.redirect_stdout(io.StringIO()):  # the recorder's JSON events are for an orchestrator
        recorder = RecorderNode(cli_args=["--ros-args", "-p", f"output:={bag}"])
    executor = EventsExecutor()
    for node in (plant, controller, allocator, recorder):
        executor.add_node(node)
    end = time.monotonic() + 10.0
    while time.monotonic() < end and not (
        plant.count_subscribers("/odom") >= 2 and allocator.count_subscribers("/thruster_setpoints") >= 2
    ):
        executor.spin_once(timeout_sec=0.05)
    time.sleep(0.2)
    plant.start()
    with contextlib.redirect_stdout(io.StringIO()):
        while not done:
            executor.spin_once(timeout_sec=1.0)
        recorder.drain(executor)
        recorder.on_shutdown()
    print(json.dumps({"ms_per_step": done[0] * 1e3, "steps": steps - WARM_UP_STEPS}), flush=True)
    executor.shutdown()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
