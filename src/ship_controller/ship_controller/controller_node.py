"""ship_controller node: /odom in, /tau (geometry_msgs/Wrench, body frame) out.

Also publishes /controller_state (marine_msgs/ControllerState) and listens to
/allocation_status (marine_msgs/AllocationStatus) for the force the thrusters
actually produce (anti-windup). Outputs, /diagnostics included, are stamped with
the sim time of the odometry they answer: the node takes its time from those
stamps and does not follow /clock (rclpy's time source would take every /clock
for nothing, about 3 % of a composed lockstep step).

The pilot (``modes.py``): /pilot/command (geometry_msgs/Twist, REP 103 body FLU:
linear.x surge, linear.y to port, angular.z counter-clockwise, each in [-1, 1];
turned into the project's FRD here), the mode service ~/set_mode
(marine_msgs/SetMode), and /allocation_capacity for the largest force of each axis.

Lockstep ordering (``allocation_sync.py``): the answer to /odom at t_k needs
the allocator's status for the command of t_{k-1}; the odometry is held until
it arrives or ``allocation_wait_timeout`` (wall s) passes.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from geometry_msgs.msg import Twist, Wrench
from rclpy.node import Node
from visualization_msgs.msg import Marker, MarkerArray

from marine_common.frames import WORLD_FRAME
from marine_common.notices import RejectedInputError
from marine_common.ros import publisher_watch
from marine_common.ros.cdr import Decoded, subscribe_decoded
from marine_common.ros.conversions import fill_wrench, odometry_to_state, set_stamp, stamp_to_ns, wrench_to_array
from marine_common.ros.deadline import WallDeadline
from marine_common.ros.health import NodeHealth
from marine_common.ros.markers import marker
from marine_common.ros.parameters import (
    ConfigurationError,
    ParameterSet,
    boolean,
    integer,
    non_negative,
    one_of,
    positive,
    spec_maker,
    text,
    vector,
)
from marine_common.ros.runtime import main_exit
from marine_common.ros.snapshot_msg import SnapshotPublisher
from marine_common.ros.topics import (
    ALLOCATION_CAPACITY,
    ALLOCATION_STATUS,
    CONTROLLER_STATE,
    ODOM,
    PILOT_COMMAND,
    SNAPSHOTS,
    TAU,
    VISUALIZATION,
)
from marine_msgs.msg import AllocationCapacity, ControllerState
from marine_msgs.srv import SetMode
from ship_controller.allocation_sync import Measurement
from ship_controller.config import ControllerConfig
from ship_controller.control_loop import ControlLoop, LoopStep
from ship_controller.controller import LAWS, REFERENCES, ShipController
from ship_controller.modes import ModeRequestError

PILOT_TOPIC_STATION = "pilot_topic"  # the station of /pilot/command (rclpy does not say which publisher sent)
RUN_MODES = ("lockstep", "realtime")

_pos = vector(3, positive())
REFERENCE_RGBA = (0.2, 0.2, 0.2, 0.8)
spec = spec_maker(ControllerConfig)  # a parameter's default and description: from the config
SPECS = [
    spec("law", one_of(*LAWS)),
    spec("reference", one_of(*REFERENCES)),
    spec("ellipse_semi_axes", vector(2, positive())),
    spec("ellipse_rate", positive()),
    spec("ellipse_center", vector(2)),
    spec("station_target", vector(3)),
    spec("station_omega", positive()),
    spec("waypoints", vector(None)),
    spec("waypoint_transit", positive()),
    spec("waypoint_hold", non_negative()),
    spec("hidden_nodes", integer(1, 200000)),
    spec("sigma", positive()),
    spec("seed", integer(0)),
    spec("input_scale", vector(6, positive())),
    spec("k_eta", _pos),
    spec("k_c", _pos),
    spec("gamma", positive()),
    spec("k_omega", non_negative()),
    spec("anti_windup", boolean()),
    spec("anti_windup_inertia", _pos),
    spec("force_limits_enabled", boolean()),
    spec("force_limits", _pos),
    spec("pid_kp", vector(3, non_negative())),
    spec("pid_ki", vector(3, non_negative())),
    spec("pid_kd", vector(3, non_negative())),
    spec("visualization_period", non_negative()),
    spec("snapshot_period_s", non_negative()),
    spec("visualization_horizon", positive()),
    spec("allocation_wait_timeout", positive()),
    spec("run_mode", one_of(*RUN_MODES)),
    spec("pilot_events", text()),
    spec("pilot_timeout_s", positive()),
    spec("pilot_ramp_per_s", positive()),
    spec("pilot_max_rate_hz", positive()),
    spec("jog_speed_m_s", positive()),
    spec("jog_yaw_rate_deg_s", positive()),
    spec("position_ref_omega", positive()),
    spec("position_ref_speed_m_s", positive()),
    spec("position_ref_yaw_rate_deg_s", positive()),
    spec("position_ref_accel_m_s2", positive()),
    spec("position_ref_yaw_accel_deg_s2", positive()),
    spec("rejoin_omega", positive()),
    spec("switch_window_s", positive()),
    spec("switch_growth", _pos),
    *publisher_watch.SPECS,
]


def fill_pilot(s: ControllerState, loop: ControlLoop, done: LoopStep) -> None:
    """The mode and the pilot's fields of /controller_state."""
    modes = loop.modes
    s.mode = modes.mode
    s.commanded_by = modes.station
    s.pilot_command = modes.pilot.used
    s.pilot_fresh = modes.pilot.fresh(done.step.t)
    setpoint = modes.setpoint
    s.setpoint = setpoint if setpoint is not None else done.step.reference.eta
    s.switch_transfer = modes.transfer.active
    s.pilot_refused = loop.pilot_refused
    s.pilot_ignored = loop.pilot_ignored
    s.pilot_clamped = modes.pilot.clamped


def fill_state(s: ControllerState, m: Measurement, done: LoopStep, law: str, rejected: int) -> None:
    """The /controller_state of one step."""
    out, ref = done.step.output, done.step.reference
    set_stamp(s.header.stamp, m.stamp_ns)
    s.law = law
    s.eta = m.eta
    s.eta_d = ref.eta
    s.eta_d_dot = ref.eta_dot
    s.eta_error = out.eta_error
    s.e_c = out.e_c
    s.eta_c_dot = out.eta_c_dot
    s.eta_c_ddot = out.eta_c_ddot
    s.f_hat = out.f_hat
    fill_wrench(s.tau_commanded, out.tau)
    s.limit_shortfall_known = done.shortfall is not None
    fill_wrench(s.limit_shortfall, done.shortfall if done.shortfall is not None else np.zeros(3))
    s.anti_windup_state = out.anti_windup_state
    s.weight_norm = out.weight_norm
    s.rejected_inputs = rejected


class ControllerNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("ship_controller", **kwargs)
        self.params = ParameterSet(self, SPECS, ControllerConfig)
        try:
            self.loop = ControlLoop(self.params.config)
        except ValueError as exc:
            raise ConfigurationError(str(exc)) from None
        self.params.on_change = self._on_params
        self.health = NodeHealth(self)
        self.health.watch_publishers(self.params.config)
        self._tau_pub = self.health.publisher(TAU)
        self._state_pub = self.health.publisher(CONTROLLER_STATE)
        self._markers_pub = self.health.publisher(VISUALIZATION)
        self._snapshots = SnapshotPublisher(
            self, self.health, SNAPSHOTS["ship_controller"], self.config.snapshot_period_s
        )
        self._next_markers_ns = 0
        # Status first: when both are ready at once, the status is taken first.
        subscribe_decoded(
            self, ALLOCATION_STATUS, self._on_status, lambda why: self.health.reject("allocation_status", why)
        )
        subscribe_decoded(self, ODOM, self._on_odom, lambda why: self.health.reject("odometry", why))
        self.create_subscription(Twist, PILOT_COMMAND.name, self._on_pilot, PILOT_COMMAND.qos())
        self.create_subscription(
            AllocationCapacity, ALLOCATION_CAPACITY.name, self._on_capacity, ALLOCATION_CAPACITY.qos()
        )
        self.create_service(SetMode, "~/set_mode", self._on_set_mode)
        self._odom_wall_s = 0.0  # wall clock (monotonic s) when the last measurement came
        # The bounded wait for the previous step's allocation status (deadline.py: no timer cancelled or reset).
        self._wait = WallDeadline(self, self.config.allocation_wait_timeout, self._on_wait_timeout)
        self.health.extra_values = lambda: self.loop.controller.tracking.as_values()
        self.health.stamp_ns = lambda: self.loop.last_odom_ns or 0
        self._state = ControllerState()
        self._state.header.frame_id = WORLD_FRAME
        self._tau = Wrench()
        self.get_logger().info(
            f"law {self.config.law}, reference {self.config.reference}, n = {self.config.hidden_nodes}, "
            f"anti-windup {'on' if self.config.anti_windup else 'off'}"
        )

    @property
    def controller(self) -> ShipController:
        return self.loop.controller

    @property
    def config(self) -> ControllerConfig:
        return self.loop.config

    def _on_params(self, config: ControllerConfig) -> None:
        change = self.loop.apply(config)  # ValueError with a reason: the update is refused
        self.health.tell(change.notices)
        if "allocation_wait_timeout" in change.changed:
            self._wait.set_shortest_timeout(self.config.allocation_wait_timeout)

    def _on_status(self, msg: Decoded) -> None:
        stamp = stamp_to_ns(msg.header.stamp)
        try:
            ready, back = self.loop.take_status(stamp, wrench_to_array(msg.limit_shortfall))
        except RejectedInputError as exc:
            self.health.reject("allocation_status", str(exc))
            return
        self._snapshots.publish(stamp, self.loop.snapshot)  # the cut after that step: before the next
        if back:
            self.get_logger().info("allocation statuses are back")
        if ready is not None:
            self._wait.disarm()
            self._process(ready)

    def _pilot_time_s(self, wall_s: float) -> float:
        """The pilot clock at wall time ``wall_s`` (control_loop.py): sim time of the last measurement,
        plus the wall time since it came in real time."""
        t_s = (self.loop.last_odom_ns or 0) / 1e9
        return t_s + (wall_s - self._odom_wall_s if self.config.run_mode == "realtime" else 0.0)

    def _on_pilot(self, msg: Twist) -> None:
        wall_s = time.monotonic()
        linear, angular = (msg.linear.x, msg.linear.y, msg.linear.z), (msg.angular.x, msg.angular.y, msg.angular.z)
        try:
            result = self.loop.take_twist(linear, angular, self._pilot_time_s(wall_s), wall_s, PILOT_TOPIC_STATION)
        except RejectedInputError as exc:
            self.health.reject("pilot_command", str(exc))
            return
        if result == "ignored":
            self.health.event(
                "pilot_ignored",
                f"/pilot/command ignored: {self.loop.modes.station or 'no station'} is in command "
                "(hand over with ~/set_mode)",
            )
        elif result == "clamped":
            self.health.event("pilot_clamped", "pilot command past +/-1: clamped")

    def _on_capacity(self, msg: AllocationCapacity) -> None:
        try:
            self.loop.take_axis_forces(wrench_to_array(msg.axis_max), wrench_to_array(msg.axis_min))
        except RejectedInputError as exc:
            self.health.reject("allocation_capacity", str(exc))

    def _on_set_mode(self, request: SetMode.Request, response: SetMode.Response) -> SetMode.Response:
        """~/set_mode: the mode from the next step on, the caller's station in command."""
        try:
            response.reason = self.loop.request_mode(request.mode, request.station or PILOT_TOPIC_STATION)
        except ModeRequestError as exc:
            response.accepted, response.reason = False, str(exc)
            self.health.reject("mode_request", str(exc))
        else:
            response.accepted = True
            self.get_logger().info(response.reason)
        response.mode = self.loop.modes.pending_or_mode
        return response

    def _on_odom(self, msg: Decoded) -> None:
        try:
            eta, nu = odometry_to_state(msg)
            ready, superseded = self.loop.take_measurement(stamp_to_ns(msg.header.stamp), eta, nu)
        except ValueError as exc:  # RejectedInputError, or odometry that does not convert
            self.health.reject("odometry", str(exc))
            return
        self._odom_wall_s = time.monotonic()
        if superseded:
            self._wait.disarm()
            self.health.event("superseded_odometry")
        if ready is None:
            self._wait.arm(self.config.allocation_wait_timeout)
        else:
            self._process(ready)

    def _on_wait_timeout(self) -> None:
        held = self.loop.sync.on_timeout()
        if held is None:
            return
        self.health.event(
            "missing_allocation_status",
            f"no allocation status for t = {self.loop.sync.last_command_ns / 1e9:.3f} s within "
            f"{self.config.allocation_wait_timeout} s: using the force box only until statuses return",
        )
        self._process(held)

    def _process(self, m: Measurement) -> None:
        done = self.loop.step(m)
        if done.reset:
            self.health.event("non_finite_command", "law produced a non-finite command: law reset, zero force sent")
        fill_wrench(self._tau, done.step.output.tau)
        self._tau_pub.publish(self._tau)
        self.health.tell(self.loop.script_notices)
        fill_state(self._state, m, done, self.loop.controller.law.law, self.health.rejected_total)
        fill_pilot(self._state, self.loop, done)
        self._state_pub.publish(self._state)
        period = self.config.visualization_period
        if period > 0.0 and m.stamp_ns >= self._next_markers_ns:
            self._next_markers_ns = m.stamp_ns + round(period * 1e9)
            path = self.loop.controller.path_ahead(m.stamp_ns / 1e9, self.config.visualization_horizon)
            ref = marker("reference", 0, Marker.LINE_STRIP, path[:, :2], m.stamp_ns, REFERENCE_RGBA, 0.01)
            self._markers_pub.publish(MarkerArray(markers=[ref]))

    def on_shutdown(self) -> None:
        self.health.finish()


def main() -> None:
    main_exit(ControllerNode, "ship_controller")


if __name__ == "__main__":
    main()
