"""Bad pilot input through the graph, in lockstep: each message refused or ignored and counted, and
the ship's motion the same as a run without them."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from geometry_msgs.msg import Twist

from graph_helpers import odom_poses, read_with_rosbags, scenario
from marine_bringup.run.orchestrator import RunOptions, run_scenario

pytestmark = pytest.mark.graph

STATION = {"type": "station_keeping", "station_target": [0.0, 0.0, 0.0]}


def twist(y: float) -> Twist:
    msg = Twist()
    msg.linear.y = y
    return msg


class BadPilot:
    """A node on the run's domain: a station that asks for another, then sends bad and good input."""

    def __init__(self, domain_id: int) -> None:
        from marine_bringup.harness.stranger import join_domain
        from marine_common.ros.topics import PILOT_COMMAND
        from marine_msgs.srv import SetMode

        self.context, self.node = join_domain(domain_id, "bad_pilot")
        self.pub = self.node.create_publisher(Twist, PILOT_COMMAND.name, PILOT_COMMAND.qos())
        self.client = self.node.create_client(SetMode, "/ship_controller/set_mode")
        self.SetMode = SetMode
        self.sent = 0

    def call(self, mode: str, station: str):
        from rclpy.executors import SingleThreadedExecutor

        assert self.client.wait_for_service(timeout_sec=10.0)
        future = self.client.call_async(self.SetMode.Request(mode=mode, station=station))
        executor = SingleThreadedExecutor(context=self.context)
        executor.add_node(self.node)
        executor.spin_until_future_complete(future, timeout_sec=10.0)
        executor.remove_node(self.node)
        executor.shutdown()
        return future.result()

    def burst(self, values, gap_s: float) -> None:
        for y in values:
            self.pub.publish(twist(y))
            self.sent += 1
            time.sleep(gap_s)

    def close(self) -> None:
        from marine_bringup.harness.stranger import leave

        leave(self.context, self.node)


def test_bad_pilot_input_changes_nothing(tmp_path):
    path = scenario(
        tmp_path,
        name="bad_pilot",
        # Long enough that the run outlasts the injection (two service calls and 0.42 s of bursts, in wall
        # time): at 20 s a fast lockstep run could end before the last command was taken.
        duration=60.0,
        initial_pose=[0.0, 0.0, 0.0],
        reference=STATION,
        nodes={"thrust_allocator": {"solver": "daqp"}},
    )
    clean = run_scenario(RunOptions(path, out_dir=tmp_path / "clean", quiet=True, plots=False))
    assert clean.exit_code == 0, clean.reason
    done: dict = {}

    def inject(orch, progress) -> None:
        if done or (progress.get("t") or 0.0) < 2.0:
            return
        pilot = done["pilot"] = BadPilot(orch.domain_id)
        done["sail"] = pilot.call("sail", "")  # a mode that does not exist
        done["bridge"] = pilot.call("auto_track", "bridge")  # another station takes command, by name
        pilot.burst([math.nan, math.inf, -math.inf, 1e9, -1e9], 0.02)  # non-finite, then far past 1
        pilot.burst([0.5] * 10, 0.002)  # a 500 Hz burst, from a station not in command
        pilot.burst([-0.3] * 3, 0.1)  # plain commands of the second station, without a hand-over

    result = run_scenario(RunOptions(path, out_dir=tmp_path / "bad", quiet=True, plots=False, on_progress=inject))
    done["pilot"].close()
    assert result.exit_code == 0, result.reason
    assert not done["sail"].accepted and "unknown mode" in done["sail"].reason
    assert done["bridge"].accepted
    assert done["pilot"].sent == 18  # with the two calls: 20 bad inputs
    last = read_with_rosbags(result.out_dir / "bag")["/controller_state"][-1][1]
    assert last.commanded_by == "bridge" and last.mode == "auto_track"
    assert last.pilot_refused == 1 + 3  # the unknown mode, the three non-finite commands
    assert last.pilot_ignored == 18 - 3  # everything else of the station not in command
    np.testing.assert_array_equal(odom_poses(result.out_dir / "bag"), odom_poses(clean.out_dir / "bag"))
