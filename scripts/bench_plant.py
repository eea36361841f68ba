#!/usr/bin/env python3
"""Plant steps per second: the core (RK4 of eqs. (3)-(5) with the thrusters) and through the node.

    scripts/bench_plant.py [--steps N] [--json FILE]

Core: Plant.step with a thruster command, in-process. Node: marine_sim in
lockstep over real DDS with an in-process responder that answers every /odom
with setpoints (one executor thread), so each step is a full publish /
take / integrate round. Both measured here, side by side, with their ratio.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np


def core(steps: int) -> float:
    from marine_common.vessel import default_vessel_path, load_vessel
    from marine_sim.plant import Plant

    plant = Plant(load_vessel(default_vessel_path()))
    command = np.array([[0.0, 1.0], [3.0, 0.5], [3.0, -0.5]])
    t0 = time.perf_counter()
    for _ in range(steps):
        plant.command(command)
        plant.step()
    return steps / (time.perf_counter() - t0)


def node(steps: int) -> float:
    from nav_msgs.msg import Odometry

    from marine_bringup.harness.inprocess import RosGraph
    from marine_common.ros.topics import ODOM, THRUSTER_SETPOINTS
    from marine_msgs.msg import ThrusterSetpoint, ThrusterSetpoints
    from marine_sim.sim_node import SimNode

    ros = RosGraph()
    try:
        pub = ros.publisher(ThrusterSetpoints, THRUSTER_SETPOINTS.name)
        answer = ThrusterSetpoints()
        answer.thrusters = [
            ThrusterSetpoint(name="tunnel", force_sway_n=1.0),
            ThrusterSetpoint(name="main_starboard", force_surge_n=3.0),
            ThrusterSetpoint(name="main_port", force_surge_n=3.0),
        ]
        marks = []

        def on_odom(msg):
            answer.header.stamp = msg.header.stamp
            marks.append(time.perf_counter())
            pub.publish(answer)

        ros.helper.create_subscription(Odometry, ODOM.name, on_odom, 100)
        ros.add(SimNode)
        ros.wait_for(lambda: len(marks) > steps + 100, timeout=600.0, what="steps")
        return steps / (marks[steps + 100] - marks[100])
    finally:
        ros.close()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    core_rate, node_rate = core(args.steps), node(args.steps)
    print(f"{'plant':>6} {'steps/s':>10} {'us/step':>9} {'x real time (dt = 0.01 s)':>26}")
    for name, rate in (("core", core_rate), ("node", node_rate)):
        print(f"{name:>6} {rate:10.0f} {1e6 / rate:9.1f} {rate * 0.01:26.1f}")
    print(f"node / core: {node_rate / core_rate:.2f}")
    if args.json:
        args.json.write_text(json.dumps({"core_steps_per_s": core_rate, "node_steps_per_s": node_rate}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
