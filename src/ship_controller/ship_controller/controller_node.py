"""ship_controller node: /odom in, /tau (geometry_msgs/Wrench, body frame) out.

Also publishes /controller_state (marine_msgs/ControllerState) and listens to
/allocation_status (marine_msgs/AllocationStatus) for the force the thrusters
actually produce (anti-windup). Outputs, /diagnostics included, are stamped with
the sim time of the odometry they answer: the node takes its time from those
stamps and does not follow /clock (rclpy's time source would take every /clock
for nothing, about 3 % of a composed lockstep step).

Lockstep ordering (``allocation_sync.py``): the answer to /odom at t_k needs
the allocator's status for the command of t_{k-1}; the odometry is held until
it arrives or ``allocation_wait_timeout`` (wall s) passes.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from geometry_msgs.msg import Wrench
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
    ParamSpec,
    boolean,
    integer,
    non_negative,
    one_of,
    positive,
    vector,
)
from marine_common.ros.runtime import main_exit
from marine_common.ros.topics import ALLOCATION_STATUS, CONTROLLER_STATE, ODOM, TAU, VISUALIZATION
from marine_msgs.msg import ControllerState
from ship_controller.allocation_sync import Measurement
from ship_controller.config import DEFAULT_PARAMETERS as DEFAULTS
from ship_controller.control_loop import ControlLoop, LoopStep
from ship_controller.controller import LAWS, REFERENCES, ShipController

_pos = vector(3, positive())
REFERENCE_RGBA = (0.2, 0.2, 0.2, 0.8)
SPECS = [
    ParamSpec("law", DEFAULTS["law"], "rbfnn (paper) or pid (baseline)", one_of(*LAWS)),
    ParamSpec("reference", DEFAULTS["reference"], "ellipse, station_keeping or waypoints", one_of(*REFERENCES)),
    ParamSpec(
        "ellipse_semi_axes",
        DEFAULTS["ellipse_semi_axes"],
        "[a_x, a_y] (m): x_d = a_x sin(w t), y_d = a_y cos(w t)",
        vector(2, positive()),
    ),
    ParamSpec("ellipse_rate", DEFAULTS["ellipse_rate"], "w (rad/s)", positive()),
    ParamSpec("ellipse_center", DEFAULTS["ellipse_center"], "[x, y] (m), NED", vector(2)),
    ParamSpec("station_target", DEFAULTS["station_target"], "[x, y, psi] (m, m, rad)", vector(3)),
    ParamSpec("station_omega", DEFAULTS["station_omega"], "Reference-model bandwidth (rad/s)", positive()),
    ParamSpec(
        "waypoints",
        DEFAULTS["waypoints"],
        "Flat list of [x, y, psi] triples (m, m, rad)",
        vector(None),
    ),
    ParamSpec("waypoint_transit", DEFAULTS["waypoint_transit"], "Time per transit (s)", positive()),
    ParamSpec("waypoint_hold", DEFAULTS["waypoint_hold"], "Hold time at each waypoint (s)", non_negative()),
    ParamSpec("hidden_nodes", DEFAULTS["hidden_nodes"], "n, hidden nodes (Table 1)", integer(1, 200000)),
    ParamSpec("sigma", DEFAULTS["sigma"], "Gaussian width (Table 1)", positive()),
    ParamSpec("seed", DEFAULTS["seed"], "Seed of the centers drawn in [-1, 1]^6", integer(0)),
    ParamSpec(
        "input_scale",
        DEFAULTS["input_scale"],
        "Normalization of X = [eta_c_ddot, eta_c_dot]: X_i / scale_i",
        vector(6, positive()),
    ),
    ParamSpec("k_eta", DEFAULTS["k_eta"], "K_eta diagonal (1/s), eq. (10)", _pos),
    ParamSpec("k_c", DEFAULTS["k_c"], "K_c diagonal, eq. (16)", _pos),
    ParamSpec("gamma", DEFAULTS["gamma"], "Gamma = gamma I_n, eq. (20)", positive()),
    ParamSpec("k_omega", DEFAULTS["k_omega"], "K_omega = k_omega I_n, eq. (20)", non_negative()),
    ParamSpec(
        "anti_windup",
        DEFAULTS["anti_windup"],
        "Feed the force the thrust limits cut (the box and the allocator's limit_shortfall) into the "
        "anti-windup state (rbfnn) or conditional integration (pid); required when force_limits_enabled",
        boolean(),
    ),
    ParamSpec(
        "anti_windup_inertia",
        DEFAULTS["anti_windup_inertia"],
        "Design parameter: nominal inertia m_hat of the anti-windup state (kg, kg, kg m^2); zeta follows a "
        "shortfall at rate K_c / m_hat. Not the ship's true M: +/-50 % changes the paper run's RMS by a few %",
        _pos,
    ),
    ParamSpec(
        "force_limits_enabled",
        DEFAULTS["force_limits_enabled"],
        "Clip tau to +/- force_limits before publishing; needs anti_windup true (refused otherwise)",
        boolean(),
    ),
    ParamSpec("force_limits", DEFAULTS["force_limits"], "Attainable-force box [X, Y, N] (N, N, Nm)", _pos),
    ParamSpec("pid_kp", DEFAULTS["pid_kp"], "PID proportional gains, body frame", vector(3, non_negative())),
    ParamSpec("pid_ki", DEFAULTS["pid_ki"], "PID integral gains, body frame", vector(3, non_negative())),
    ParamSpec("pid_kd", DEFAULTS["pid_kd"], "PID derivative gains, body frame", vector(3, non_negative())),
    ParamSpec(
        "visualization_period",
        DEFAULTS["visualization_period"],
        "Sim seconds between /visualization markers of the reference path; 0: none",
        non_negative(),
    ),
    ParamSpec(
        "visualization_horizon", DEFAULTS["visualization_horizon"], "Sim seconds of reference path drawn", positive()
    ),
    ParamSpec(
        "allocation_wait_timeout",
        DEFAULTS["allocation_wait_timeout"],
        "Wall s to hold odometry for the previous step's allocation status",
        positive(),
    ),
    *publisher_watch.SPECS,
]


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
        self.params = ParameterSet(self, SPECS)
        try:
            self.loop = ControlLoop(self.params.values)
        except ValueError as exc:
            raise ConfigurationError(str(exc)) from None
        self.params.on_change = self._on_params
        self.health = NodeHealth(self)
        self.health.watch_publishers(self.params.values)
        self._tau_pub = self.health.publisher(TAU)
        self._state_pub = self.health.publisher(CONTROLLER_STATE)
        self._markers_pub = self.health.publisher(VISUALIZATION)
        self._next_markers_ns = 0
        # Status first: when both are ready at once, the status is taken first.
        subscribe_decoded(
            self, ALLOCATION_STATUS, self._on_status, lambda why: self.health.reject("allocation_status", why)
        )
        subscribe_decoded(self, ODOM, self._on_odom, lambda why: self.health.reject("odometry", why))
        # The bounded wait for the previous step's allocation status (deadline.py: no timer cancelled or reset).
        self._wait = WallDeadline(self, self.params["allocation_wait_timeout"], self._on_wait_timeout)
        self.health.extra_values = lambda: self.loop.controller.tracking.as_values()
        self.health.stamp_ns = lambda: self.loop.last_odom_ns or 0
        self._state = ControllerState()
        self._state.header.frame_id = WORLD_FRAME
        self._tau = Wrench()
        self.get_logger().info(
            f"law {self.params['law']}, reference {self.params['reference']}, n = {self.params['hidden_nodes']}, "
            f"anti-windup {'on' if self.params['anti_windup'] else 'off'}"
        )

    @property
    def controller(self) -> ShipController:
        return self.loop.controller

    def _on_params(self, p: dict[str, Any]) -> None:
        change = self.loop.apply(p)  # ValueError with a reason: the update is refused
        self.health.tell(change.notices)
        if "allocation_wait_timeout" in change.changed:
            self._wait.set_shortest_timeout(p["allocation_wait_timeout"])

    def _on_status(self, msg: Decoded) -> None:
        try:
            ready, back = self.loop.take_status(stamp_to_ns(msg.header.stamp), wrench_to_array(msg.limit_shortfall))
        except RejectedInputError as exc:
            self.health.reject("allocation_status", str(exc))
            return
        if back:
            self.get_logger().info("allocation statuses are back")
        if ready is not None:
            self._wait.disarm()
            self._process(ready)

    def _on_odom(self, msg: Decoded) -> None:
        try:
            eta, nu = odometry_to_state(msg)
            ready, superseded = self.loop.take_measurement(stamp_to_ns(msg.header.stamp), eta, nu)
        except ValueError as exc:  # RejectedInputError, or odometry that does not convert
            self.health.reject("odometry", str(exc))
            return
        if superseded:
            self._wait.disarm()
            self.health.event("superseded_odometry")
        if ready is None:
            self._wait.arm(self.params["allocation_wait_timeout"])
        else:
            self._process(ready)

    def _on_wait_timeout(self) -> None:
        held = self.loop.sync.on_timeout()
        if held is None:
            return
        self.health.event(
            "missing_allocation_status",
            f"no allocation status for t = {self.loop.sync.last_command_ns / 1e9:.3f} s within "
            f"{self.params['allocation_wait_timeout']} s: using the force box only until statuses return",
        )
        self._process(held)

    def _process(self, m: Measurement) -> None:
        done = self.loop.step(m)
        if done.reset:
            self.health.event("non_finite_command", "law produced a non-finite command: law reset, zero force sent")
        fill_wrench(self._tau, done.step.output.tau)
        self._tau_pub.publish(self._tau)
        fill_state(self._state, m, done, self.loop.controller.law.law, self.health.rejected_total)
        self._state_pub.publish(self._state)
        period = self.params["visualization_period"]
        if period > 0.0 and m.stamp_ns >= self._next_markers_ns:
            self._next_markers_ns = m.stamp_ns + round(period * 1e9)
            path = self.loop.controller.path_ahead(m.stamp_ns / 1e9, self.params["visualization_horizon"])
            ref = marker("reference", 0, Marker.LINE_STRIP, path[:, :2], m.stamp_ns, REFERENCE_RGBA, 0.01)
            self._markers_pub.publish(MarkerArray(markers=[ref]))

    def on_shutdown(self) -> None:
        self.health.finish()


def main() -> None:
    main_exit(ControllerNode, "ship_controller")


if __name__ == "__main__":
    main()
