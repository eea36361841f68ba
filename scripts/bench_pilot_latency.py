#!/usr/bin/env python3
"""Wall time from a Foxglove client's pilot message to the first /tau that uses it, in real time.

    scripts/bench_pilot_latency.py [--messages N] [--rate HZ]

A real-time run of the paper's hull holding station with ``--pilot``; a
Foxglove WebSocket client (``harness/foxglove_client.py``) takes command with
the run's token, switches to joystick and sends N Twists at HZ, each asking
another sway force. A listener of its own on the run's domain takes /tau. The
controller's pilot ramp is set very fast for the run, so the first /tau that
uses a message asks for its force exactly. The path: client, live view,
/pilot/command, controller, /tau. The goal: median at most 2 control
periods (20 ms at 100 Hz).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PERIOD_S = 0.01
GOAL_S = 2 * PERIOD_S
FRACTIONS = (0.2, 0.4)  # of the largest sway force, alternately


def start_run(messages: int, rate: float) -> tuple[int, threading.Thread, dict]:
    """A real-time run with --pilot in a thread, once its time runs: (port, thread, {orch, t, r})."""
    from graph_helpers import start_live_run

    tmp = Path(tempfile.mkdtemp(prefix="pilot_latency_"))
    fast_ramp = {"ship_controller": {"pilot_ramp_per_s": 1e6}}
    return start_live_run(tmp, "pilot_latency", messages / rate + 8.0, True, fast_ramp)


class Listener:
    """A node of its own on the run's domain: every /tau with its wall arrival, and the capacity."""

    def __init__(self, domain_id: int) -> None:
        from geometry_msgs.msg import Wrench
        from rclpy.executors import SingleThreadedExecutor

        from marine_bringup.harness.stranger import join_domain
        from marine_common.ros.topics import ALLOCATION_CAPACITY, TAU
        from marine_msgs.msg import AllocationCapacity

        self.context, self.node = join_domain(domain_id, "pilot_latency_listener")
        self.taus: list[tuple[float, float]] = []
        self.capacity: list = []
        self.node.create_subscription(
            Wrench, TAU.name, lambda m: self.taus.append((time.monotonic(), m.force.y)), TAU.qos()
        )
        self.node.create_subscription(
            AllocationCapacity, ALLOCATION_CAPACITY.name, self.capacity.append, ALLOCATION_CAPACITY.qos()
        )
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def close(self) -> None:
        from marine_bringup.harness.stranger import leave

        self.executor.shutdown()
        leave(self.context, self.node)


def drive(port: int, token: str, y_max: float, messages: int, rate: float) -> list[tuple[float, float]]:
    """Take command, switch to joystick, send the Twists: [(wall s sent, sway force it asks)]."""
    from marine_bringup.harness.foxglove_client import FoxgloveClient

    client = FoxgloveClient(f"ws://127.0.0.1:{port}", topics=[]).start()
    client.wait_for(lambda: client.server_info is not None, 10.0)
    client.advertise(1, "/pilot/command", "geometry_msgs/msg/Twist")
    client.call("/pilot/take_command", json.dumps({"token": token}).encode())
    client.call("/ship_controller/set_mode", json.dumps({"mode": "joystick"}).encode())
    time.sleep(2.0)  # the switch's transfer is over
    sends = []
    for k in range(messages):
        fraction = FRACTIONS[k % 2]
        body = {"linear": {"x": 0.0, "y": -fraction, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": 0.0}}
        sends.append((time.monotonic(), fraction * y_max))
        client.publish(1, json.dumps(body).encode())
        time.sleep(1.0 / rate)
    time.sleep(0.5)
    client.close()
    return sends


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--messages", type=int, default=200)
    parser.add_argument("--rate", type=float, default=10.0, help="messages per wall second")
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT / "test"))
    port, runner, held = start_run(args.messages, args.rate)
    listener = Listener(held["orch"].domain_id)
    end = time.monotonic() + 10.0
    while not listener.capacity and time.monotonic() < end:
        time.sleep(0.05)
    y_max = listener.capacity[-1].axis_max.force.y  # the largest pure sway force (N) the allocator announced
    sends = drive(port, held["orch"].pilot_token, y_max, args.messages, args.rate)
    latencies = []
    for sent, force in sends:
        first = next((t for t, y in listener.taus if t >= sent and abs(y - force) < 1e-6), None)
        if first is not None:
            latencies.append(first - sent)
    listener.close()
    runner.join(timeout=120.0)
    if len(latencies) < 2:
        print(f"only {len(latencies)} of {len(sends)} messages reached /tau; exit {held['r'].exit_code}")
        return 1
    latencies.sort()
    median = statistics.median(latencies)
    p99 = latencies[min(len(latencies) - 1, round(0.99 * (len(latencies) - 1)))]
    print(f"{len(latencies)} of {len(sends)} messages reached /tau (run exit {held['r'].exit_code})")
    print(
        f"latency client -> first /tau using it: median {median * 1e3:.1f} ms ({median / PERIOD_S:.2f} periods), "
        f"p99 {p99 * 1e3:.1f} ms ({p99 / PERIOD_S:.2f} periods), max {latencies[-1] * 1e3:.1f} ms"
    )
    print(f"goal: median <= {GOAL_S * 1e3:.0f} ms: {'met' if median <= GOAL_S else 'MISSED'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
