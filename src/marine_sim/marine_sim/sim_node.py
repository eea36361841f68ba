"""marine_sim node: the plant on the ROS graph. It owns time.

Publishes /clock (rosgraph_msgs/Clock), /odom (nav_msgs/Odometry: pose in
world_ned, twist in base_link_frd) and /applied_wrench
(geometry_msgs/WrenchStamped: the generalized force applied to the hull over
the step that starts at its stamp). Subscribes /thruster_setpoints
(marine_msgs/ThrusterSetpoints). Services ~/start and ~/reset (std_srvs/Trigger).

Lockstep mode: publish step k, wait (bounded) for the setpoints stamped with
step k, integrate, publish step k+1. Real-time mode: integrate on a wall timer
with the latest valid command (zero-order hold). In both, a command older than
``command_timeout`` sim seconds gives zero thrust until a fresh one arrives.
"""

from __future__ import annotations

import math

import numpy as np
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from std_srvs.srv import Trigger

from marine_common.frames import BODY_FRAME
from marine_common.ros.conversions import fill_odometry, fill_wrench, ns_to_stamp, stamp_to_ns
from marine_common.ros.health import NodeHealth
from marine_common.ros.parameters import (
    ConfigurationError,
    ParameterSet,
    ParamSpec,
    boolean,
    non_negative,
    one_of,
    positive,
    real,
    text,
    vector,
)
from marine_common.ros.qos import control_qos
from marine_common.ros.runtime import NodeFatalError, main_exit
from marine_common.vessel import VesselError, default_vessel_path, load_vessel
from marine_msgs.msg import ThrusterSetpoints
from marine_sim.actuators import ActuatorDynamics
from marine_sim.disturbance import make_disturbance
from marine_sim.plant import Plant, PlantDivergedError

SPECS = [
    ParamSpec("vessel_file", "", "Vessel description YAML; empty: marine_common's Cybership II", text(), True),
    ParamSpec("dt", 0.01, "Integration step (s), fixed-step RK4", real(1e-5, 1.0, strict_min=True), True),
    ParamSpec("mode", "lockstep", "lockstep or realtime", one_of("lockstep", "realtime"), True),
    ParamSpec("real_time_factor", 1.0, "realtime mode: sim seconds per wall second", positive()),
    ParamSpec("autostart", True, "Start stepping at once; false: wait for ~/start", boolean(), True),
    ParamSpec("duration", 0.0, "Stop stepping at this sim time (s); 0: run until stopped", non_negative()),
    ParamSpec("lockstep_timeout", 2.0, "lockstep: wall seconds to wait for the answer to a step", positive()),
    ParamSpec(
        "lockstep_degraded_timeout",
        0.01,
        "lockstep: wall seconds to wait per step after a missed answer, until answers return",
        positive(),
    ),
    ParamSpec("command_timeout", 0.5, "Sim seconds after which a command is stale: zero thrust", positive()),
    ParamSpec("initial_pose", [0.0, 0.0, math.pi / 3.0], "eta0 = [x, y, psi] (m, m, rad), NED", vector(3)),
    ParamSpec("initial_velocity", [0.0, 0.0, 0.0], "nu0 = [u, v, r] (m/s, m/s, rad/s)", vector(3)),
    ParamSpec("disturbance", "paper", "paper (section 4.1), none or constant", one_of("paper", "none", "constant")),
    ParamSpec("disturbance_constant", [0.0, 0.0, 0.0], "Constant Delta [X, Y, N] (N, N, Nm)", vector(3)),
    ParamSpec("actuator_time_constant", 0.0, "Thruster first-order lag (s); 0: none", non_negative(), True),
    ParamSpec("actuator_force_rate", 0.0, "Thruster force rate limit (N/s); 0: none", non_negative(), True),
    ParamSpec("actuator_angle_rate", 0.0, "Rudder/azimuth angle rate limit (deg/s); 0: none", non_negative(), True),
]


class SimNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("marine_sim", **kwargs)
        self.params = ParameterSet(self, SPECS)
        p = self.params
        try:
            self.vessel = load_vessel(p["vessel_file"] or default_vessel_path())
            self.plant = Plant(
                self.vessel,
                dt=p["dt"],
                eta0=np.array(p["initial_pose"]),
                nu0=np.array(p["initial_velocity"]),
                disturbance=make_disturbance(p["disturbance"], np.array(p["disturbance_constant"])),
                actuator_dynamics=ActuatorDynamics(
                    p["actuator_time_constant"], p["actuator_force_rate"], p["actuator_angle_rate"]
                ),
            )
        except (VesselError, ValueError) as exc:
            raise ConfigurationError(str(exc)) from None
        self.params.on_change = self._on_params
        self._names = self.vessel.thruster_names
        self._index = {n: i for i, n in enumerate(self._names)}
        self.health = NodeHealth(self)
        qos = control_qos()
        self._clock_pub = self.health.publisher(ClockMsg, "/clock", qos)
        self._odom_pub = self.health.publisher(Odometry, "/odom", qos)
        self._wrench_pub = self.health.publisher(WrenchStamped, "/applied_wrench", qos)
        self.create_subscription(ThrusterSetpoints, "/thruster_setpoints", self._on_setpoints, qos)
        self.create_service(Trigger, "~/start", self._on_start)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self._odom = Odometry()
        self._clock_msg = ClockMsg()
        self._wrench = WrenchStamped()
        self._wrench.header.frame_id = BODY_FRAME
        self._command_ns: int | None = None  # stamp of the command in force
        self._stale = False
        self._running = False
        self._finished = False
        self._degraded = False
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        if p["mode"] == "lockstep":
            self._timer = self.create_timer(
                p["lockstep_timeout"], self._on_lockstep_timeout, clock=wall, autostart=False
            )
            self._degraded_timer = self.create_timer(
                p["lockstep_degraded_timeout"], self._on_lockstep_timeout, clock=wall, autostart=False
            )
        else:
            self._timer = self.create_timer(
                p["dt"] / p["real_time_factor"], self._on_realtime_tick, clock=wall, autostart=False
            )
            self._degraded_timer = None
        self.get_logger().info(
            f"vessel '{self.vessel.name}' with thrusters {', '.join(self._names)}; mode {p['mode']}, "
            f"dt {p['dt']} s, disturbance {p['disturbance']}, eta0 {p['initial_pose']}"
        )
        if p["autostart"]:
            self._start()

    # --- parameters -----------------------------------------------------------
    def _on_params(self, values: dict) -> None:
        if (
            values["disturbance"] != self.params["disturbance"]
            or values["disturbance_constant"] != self.params["disturbance_constant"]
        ):
            self.plant.disturbance = make_disturbance(values["disturbance"], np.array(values["disturbance_constant"]))
        self.plant.eta0 = np.array(values["initial_pose"])
        self.plant.nu0 = np.array(values["initial_velocity"])
        if values["real_time_factor"] != self.params["real_time_factor"] and self.params["mode"] == "realtime":
            self._timer.timer_period_ns = round(values["dt"] / values["real_time_factor"] * 1e9)

    # --- services -------------------------------------------------------------
    def _on_start(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if self._running:
            response.success, response.message = False, "already running"
        else:
            self._start()
            response.success, response.message = True, f"started at t = {self.plant.t:.3f} s"
        return response

    def _on_reset(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        self.plant.reset()
        self._command_ns = None
        self.get_logger().info(f"reset to the initial state at t = {self.plant.t:.3f} s")
        response.success, response.message = True, f"reset at t = {self.plant.t:.3f} s"
        return response

    def _start(self) -> None:
        self._running = True
        self.get_logger().info("time starts")
        self._publish_state()
        if self.params["mode"] == "lockstep":
            self._arm_wait()
        else:
            self._timer.reset()

    # --- commands -------------------------------------------------------------
    def _on_setpoints(self, msg: ThrusterSetpoints) -> None:
        forces = self._parse(msg)
        if forces is None:
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        now_ns = self.plant.t_ns
        if stamp_ns > now_ns:
            self.health.reject("setpoints", f"stamp {stamp_ns / 1e9:.3f} s is ahead of sim time {now_ns / 1e9:.3f} s")
            return
        if self._command_ns is not None and stamp_ns < self._command_ns:
            self.health.event("out_of_order", "setpoints older than the command in force ignored")
            return
        clipped = self.plant.command(forces)
        if clipped:
            self.health.event("clipped_commands", f"{clipped} thruster command(s) outside their region clipped")
        self._command_ns = stamp_ns
        if self._stale:
            self._stale = False
            self.get_logger().info("fresh thruster command: thrust restored")
        if self.params["mode"] == "lockstep" and self._running and not self._finished and stamp_ns == now_ns:
            if self._degraded:
                self._degraded = False
                self.get_logger().info("lockstep answers are back")
            self._advance()

    def _parse(self, msg: ThrusterSetpoints) -> np.ndarray | None:
        """(h, 2) forces in vessel order, or None (rejected and counted)."""
        if len(msg.thrusters) != len(self._names):
            self.health.reject("setpoints", f"{len(msg.thrusters)} thrusters, expected {len(self._names)}")
            return None
        forces = np.empty((len(self._names), 2))
        seen = set()
        for sp in msg.thrusters:
            i = self._index.get(sp.name)
            if i is None or i in seen:
                self.health.reject("setpoints", f"unknown or repeated thruster name {sp.name!r}")
                return None
            seen.add(i)
            forces[i] = sp.force_surge_n, sp.force_sway_n
        if not np.all(np.isfinite(forces)):
            self.health.reject("setpoints", "non-finite force")
            return None
        return forces

    # --- stepping -------------------------------------------------------------
    def _hold_or_zero(self) -> None:
        """Zero thrust when the command in force is older than command_timeout."""
        age = math.inf if self._command_ns is None else (self.plant.t_ns - self._command_ns) / 1e9
        if age > self.params["command_timeout"]:
            if not self._stale and self._command_ns is not None:
                self.get_logger().warning(
                    f"thruster command is {age:.3f} s old (> command_timeout {self.params['command_timeout']} s): "
                    "zero thrust until a fresh command arrives"
                )
            if self._command_ns is not None:
                self._stale = True
                self.health.event("stale_steps")
            self.plant.command(np.zeros((len(self._names), 2)))

    def _advance(self) -> None:
        """Apply the command in force over one step, integrate, publish the new state."""
        if self._degraded_timer is not None:  # lockstep: the answer (or the timeout) is in
            self._timer.cancel()
            self._degraded_timer.cancel()
        self._hold_or_zero()
        try:
            self.plant.step()
        except PlantDivergedError as exc:
            raise NodeFatalError(str(exc)) from None
        self._wrench.header.stamp = ns_to_stamp(self.plant.t_ns - self.plant.dt_ns)
        fill_wrench(self._wrench.wrench, self.plant.applied_tau)
        self._wrench_pub.publish(self._wrench)
        duration = self.params["duration"]
        if duration > 0.0 and self.plant.t >= duration - 1e-9:
            self._finished = True
        self._publish_state()
        if self._finished:
            self._timer.cancel()
            self.get_logger().info(f"duration reached at t = {self.plant.t:.3f} s; stepping stopped")
        elif self.params["mode"] == "lockstep":
            self._arm_wait()

    def _publish_state(self) -> None:
        t_ns = self.plant.t_ns
        self._clock_msg.clock = ns_to_stamp(t_ns)
        self._clock_pub.publish(self._clock_msg)
        fill_odometry(self._odom, t_ns, self.plant.eta, self.plant.nu)
        self._odom_pub.publish(self._odom)

    def _arm_wait(self) -> None:
        (self._degraded_timer if self._degraded else self._timer).reset()

    def _on_lockstep_timeout(self) -> None:
        if not self._degraded:
            self._degraded = True
            self.get_logger().warning(
                f"no thruster command answered t = {self.plant.t:.3f} s within "
                f"{self.params['lockstep_timeout']} s: stepping on with the last command (lockstep degraded)"
            )
        self.health.event("lockstep_timeouts")
        self._advance()

    def _on_realtime_tick(self) -> None:
        self._advance()

    def on_shutdown(self) -> None:
        self.health.finish(f"stopped at t = {self.plant.t:.3f} s after {self.plant.step_index} steps")


def main() -> None:
    main_exit(SimNode, "marine_sim")


if __name__ == "__main__":
    main()
