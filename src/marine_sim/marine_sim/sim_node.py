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

import time

import numpy as np
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from std_srvs.srv import Trigger
from visualization_msgs.msg import Marker, MarkerArray

from marine_common.configs import as_parameters, from_mapping
from marine_common.drawing import hull_outline, thrust_arrows, to_earth
from marine_common.finite import all_finite
from marine_common.frames import BODY_FRAME
from marine_common.ros.cdr import subscribe_decoded
from marine_common.ros.conversions import fill_odometry, fill_wrench, set_stamp, stamp_to_ns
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
    real,
    text,
    vector,
)
from marine_common.ros.runtime import NodeFatalError, main_exit, wall_timer
from marine_common.ros.topics import APPLIED_WRENCH, CLOCK, ODOM, THRUSTER_SETPOINTS, VISUALIZATION
from marine_common.vessel import VesselError, load_vessel_file
from marine_msgs.msg import ThrusterSetpoints
from marine_sim.config import SimConfig
from marine_sim.current import CURRENTS
from marine_sim.disturbance import make_disturbance
from marine_sim.faults import FaultSchedule
from marine_sim.plant import PlantDivergedError, build_plant
from marine_sim.stepping import CommandFreshness, LockstepGate, RealTimePacer, Wait

_D = as_parameters(SimConfig())  # the defaults, once (lists for vectors)
# The parameter that bounds each kind of lockstep wait (wall s).
WAIT_TIMEOUTS = {Wait.NORMAL: "lockstep_timeout", Wait.DEGRADED: "lockstep_degraded_timeout"}
HULL_RGBA, THRUST_RGBA = (0.1, 0.4, 0.8, 1.0), (0.9, 0.2, 0.1, 1.0)
SPECS = [
    ParamSpec(
        "vessel_file", _D["vessel_file"], "Vessel description YAML; empty: marine_common's Cybership II", text(), True
    ),
    ParamSpec("dt", _D["dt"], "Integration step (s), fixed-step RK4", real(1e-5, 1.0, strict_min=True), True),
    ParamSpec("mode", _D["mode"], "lockstep or realtime", one_of("lockstep", "realtime"), True),
    ParamSpec("real_time_factor", _D["real_time_factor"], "realtime mode: sim seconds per wall second", positive()),
    ParamSpec("autostart", _D["autostart"], "Start stepping at once; false: wait for ~/start", boolean(), True),
    ParamSpec("duration", _D["duration"], "Stop stepping at this sim time (s); 0: run until stopped", non_negative()),
    ParamSpec(
        "lockstep_timeout",
        _D["lockstep_timeout"],
        "lockstep: wall seconds to wait for the answer to a step",
        positive(),
    ),
    ParamSpec(
        "lockstep_degraded_timeout",
        _D["lockstep_degraded_timeout"],
        "lockstep: wall seconds to wait per step after a missed answer, until answers return",
        positive(),
    ),
    ParamSpec(
        "command_timeout", _D["command_timeout"], "Sim seconds after which a command is stale: zero thrust", positive()
    ),
    ParamSpec("initial_pose", _D["initial_pose"], "eta0 = [x, y, psi] (m, m, rad), NED", vector(3)),
    ParamSpec("initial_velocity", _D["initial_velocity"], "nu0 = [u, v, r] (m/s, m/s, rad/s)", vector(3)),
    ParamSpec(
        "disturbance", _D["disturbance"], "paper (section 4.1), none or constant", one_of("paper", "none", "constant")
    ),
    ParamSpec("disturbance_constant", _D["disturbance_constant"], "Constant Delta [X, Y, N] (N, N, Nm)", vector(3)),
    ParamSpec(
        "actuator_dynamics",
        _D["actuator_dynamics"],
        "Thrusters follow their commands by the vessel file's dynamics (lag, force and turn rates); "
        "false: at once, as in the paper",
        boolean(),
        True,
    ),
    ParamSpec("current", _D["current"], "Ocean current: none, constant or gauss_markov", one_of(*CURRENTS), True),
    ParamSpec(
        "current_speed", _D["current_speed"], "Current speed (m/s); gauss_markov: its mean", non_negative(), True
    ),
    ParamSpec(
        "current_direction",
        _D["current_direction"],
        "Direction the water flows toward (rad from north, clockwise); gauss_markov: its mean",
        real(),
        True,
    ),
    ParamSpec(
        "current_speed_sigma",
        _D["current_speed_sigma"],
        "gauss_markov: speed std deviation (m/s)",
        non_negative(),
        True,
    ),
    ParamSpec(
        "current_direction_sigma",
        _D["current_direction_sigma"],
        "gauss_markov: direction std deviation (rad)",
        non_negative(),
        True,
    ),
    ParamSpec(
        "current_time_constant", _D["current_time_constant"], "gauss_markov: correlation time (s)", positive(), True
    ),
    ParamSpec("current_seed", _D["current_seed"], "gauss_markov: random seed", integer(0), True),
    ParamSpec(
        "visualization_period",
        _D["visualization_period"],
        "Sim seconds between /visualization markers (hull, thrust arrows); 0: none",
        non_negative(),
    ),
    ParamSpec(
        "fault_events",
        _D["fault_events"],
        "Thruster faults 'T THRUSTER FAULT [ARGS]' separated by ';': stuck_zero, stuck_at FORCE_N ANGLE_DEG, "
        "reduced FACTOR, recover; applied when sim time reaches T (a past T: at the next step). Setting it "
        "replaces the pending events",
        text(),
    ),
]


def _shortest_wait_s(p: dict) -> float:
    """The shorter of the two lockstep waits (wall s): the deadline's checks are spaced by it."""
    return min(p["lockstep_timeout"], p["lockstep_degraded_timeout"])


class SimNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("marine_sim", **kwargs)
        self.params = ParameterSet(self, SPECS)
        p = self.params
        config = from_mapping(SimConfig, p.values)
        try:
            self.vessel = load_vessel_file(config.vessel_file)
            self.plant = build_plant(config, self.vessel)
            self.faults = FaultSchedule(self.vessel, config.fault_events)
        except (VesselError, ValueError) as exc:
            raise ConfigurationError(str(exc)) from None
        self.params.on_change = self._on_params
        self._names = self.vessel.thruster_names
        self._index = {n: i for i, n in enumerate(self._names)}
        self._zero = np.zeros((len(self._names), 2))
        self.gate = LockstepGate(p["mode"] == "lockstep", p["duration"])
        self.freshness = CommandFreshness(p["command_timeout"])
        self.health = NodeHealth(self)
        self._clock_pub = self.health.publisher(CLOCK)
        self._odom_pub = self.health.publisher(ODOM)
        self._wrench_pub = self.health.publisher(APPLIED_WRENCH)
        self._markers_pub = self.health.publisher(VISUALIZATION)
        self._marker_every = self._steps_between_markers(self.params.values)
        self._positions = self.vessel.positions_m
        self._hull = hull_outline()
        subscribe_decoded(
            self, THRUSTER_SETPOINTS, self._on_setpoints, lambda why: self.health.reject("setpoints", why)
        )
        self.create_service(Trigger, "~/start", self._on_start)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self._odom = Odometry()
        self._clock_msg = ClockMsg()
        self._wrench = WrenchStamped()
        self._wrench.header.frame_id = BODY_FRAME
        # Lockstep: the bounded wait for each step's answer (deadline.py: no timer cancelled or reset);
        # real time: the step timer, made when time starts.
        self._wait = WallDeadline(self, _shortest_wait_s(p), self._on_timeout) if self.gate.lockstep else None
        self._tick_timer = None
        self.pacer = RealTimePacer(p["dt"], p["real_time_factor"])
        self.get_logger().info(
            f"vessel '{self.vessel.name}' with thrusters {', '.join(self._names)}; mode {p['mode']}, "
            f"dt {p['dt']} s, disturbance {p['disturbance']}, eta0 {p['initial_pose']}"
        )
        if p["autostart"]:
            self._start()

    # --- parameters -----------------------------------------------------------
    def _on_params(self, values: dict) -> None:
        if values["fault_events"] != self.params["fault_events"]:
            self.faults.replace(values["fault_events"])  # raises ValueError: the update is refused
        if (
            values["disturbance"] != self.params["disturbance"]
            or values["disturbance_constant"] != self.params["disturbance_constant"]
        ):
            self.plant.disturbance = make_disturbance(values["disturbance"], np.array(values["disturbance_constant"]))
        self.plant.eta0 = np.array(values["initial_pose"])
        self.plant.nu0 = np.array(values["initial_velocity"])
        self.gate.duration_s = values["duration"]
        self.freshness.timeout_s = values["command_timeout"]
        self._marker_every = self._steps_between_markers(values)
        if self._wait is not None and _shortest_wait_s(values) != _shortest_wait_s(self.params):
            self._wait.set_shortest_timeout(_shortest_wait_s(values))
        if values["real_time_factor"] != self.params["real_time_factor"] and not self.gate.lockstep:
            if self._tick_timer is not None:
                self._tick_timer.timer_period_ns = round(values["dt"] / values["real_time_factor"] * 1e9)
            self.pacer.factor = values["real_time_factor"]
            self.pacer.start(time.monotonic(), self.plant.step_index)

    # --- services -------------------------------------------------------------
    def _on_start(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if self.gate.running:
            response.success, response.message = False, "already running"
        else:
            self._start()
            response.success, response.message = True, f"started at t = {self.plant.t:.3f} s"
        return response

    def _on_reset(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        self.plant.reset()
        self.freshness.reset()
        self.get_logger().info(f"reset to the initial state at t = {self.plant.t:.3f} s")
        response.success, response.message = True, f"reset at t = {self.plant.t:.3f} s"
        return response

    def _start(self) -> None:
        self.gate.start()
        self.get_logger().info("time starts")
        self._publish_state()
        self.pacer.start(time.monotonic(), self.plant.step_index)
        self._arm()

    # --- commands -------------------------------------------------------------
    def _on_setpoints(self, msg: ThrusterSetpoints) -> None:
        parsed = self._parse(msg)  # the forces and the pieces they are meant for
        if parsed is None:
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        decision = self.gate.on_command(stamp_ns, self.plant.t_ns, self.freshness.command_ns)
        if decision.reject is not None:
            self.health.reject("setpoints", decision.reject)
            return
        if decision.ignored:
            self.health.event("out_of_order", "setpoints older than the command in force ignored")
            return
        clipped = self.plant.command(*parsed)
        if clipped:
            self.health.event("clipped_commands", f"{clipped} thruster command(s) outside their region clipped")
        if self.freshness.accept(stamp_ns):
            self.get_logger().info("fresh thruster command: thrust restored")
        if decision.answers_back:
            self.get_logger().info("lockstep answers are back")
        if decision.advance:
            self._advance()

    def _parse(self, msg: ThrusterSetpoints) -> tuple[np.ndarray, list[int]] | None:
        """((h, 2) forces, the piece each is meant for) in vessel order, or None (rejected and counted)."""
        if len(msg.thrusters) != len(self._names):
            self.health.reject("setpoints", f"{len(msg.thrusters)} thrusters, expected {len(self._names)}")
            return None
        forces = np.empty((len(self._names), 2))
        pieces = [0] * len(self._names)
        seen = set()
        for sp in msg.thrusters:
            i = self._index.get(sp.name)
            if i is None or i in seen:
                self.health.reject("setpoints", f"unknown or repeated thruster name {sp.name!r}")
                return None
            seen.add(i)
            forces[i] = sp.force_surge_n, sp.force_sway_n
            pieces[i] = sp.region
        if not all_finite(forces):
            self.health.reject("setpoints", "non-finite force")
            return None
        return forces, pieces

    # --- stepping -------------------------------------------------------------
    def _on_tick(self) -> None:
        """Real time: the steps due by now (more than one when the tick came late)."""
        if self.gate.finished:
            return
        for _ in range(self.pacer.due(time.monotonic(), self.plant.step_index)):
            if self.gate.finished:
                return
            self._advance()

    def _advance(self) -> None:
        """Apply the command in force over one step, integrate, publish the new state."""
        if self._wait is not None:  # lockstep: the answer (or the timeout) is in
            self._wait.disarm()
        for event in self.faults.apply_due(self.plant.thrusters.set_fault, self.plant.t):
            self.health.event("thruster_faults")
            self.get_logger().warning(f"t = {self.plant.t:.3f} s: thruster fault '{event}' applied")
        zero, newly_stale = self.freshness.check(self.plant.t_ns)
        if zero:
            if newly_stale:
                self.get_logger().warning(
                    f"thruster command is {self.freshness.age_s(self.plant.t_ns):.3f} s old "
                    f"(> command_timeout {self.freshness.timeout_s} s): zero thrust until a fresh command arrives"
                )
            if self.freshness.command_ns is not None:
                self.health.event("stale_steps")
            self.plant.command(self._zero)
        try:
            self.plant.step()
        except PlantDivergedError as exc:
            raise NodeFatalError(str(exc)) from None
        finished = self.gate.after_step(self.plant.t)
        self._publish_state()
        # After the new state, which the controller waits for: the wrench applied over the step
        # (stamped with its start) goes out while the others compute.
        set_stamp(self._wrench.header.stamp, self.plant.t_ns - self.plant.dt_ns)
        fill_wrench(self._wrench.wrench, self.plant.applied_tau)
        self._wrench_pub.publish(self._wrench)
        if finished:
            self.get_logger().info(f"duration reached at t = {self.plant.t:.3f} s; stepping stopped")
        elif self.gate.lockstep:
            self._arm()

    def _publish_state(self) -> None:
        t_ns = self.plant.t_ns
        set_stamp(self._clock_msg.clock, t_ns)
        self._clock_pub.publish(self._clock_msg)
        fill_odometry(self._odom, t_ns, self.plant.eta, self.plant.nu)
        self._odom_pub.publish(self._odom)
        if self._marker_every > 0 and self.plant.step_index % self._marker_every == 0:
            self._publish_markers(t_ns)

    def _steps_between_markers(self, values: dict) -> int:
        """Plant steps between /visualization markers (0: none), once per parameter change, not per step."""
        return round(values["visualization_period"] / self.plant.dt)

    def _publish_markers(self, t_ns: int) -> None:
        eta = self.plant.eta
        markers = [marker("hull", 0, Marker.LINE_STRIP, to_earth(self._hull, eta), t_ns, HULL_RGBA, 0.02)]
        for i, arrow in enumerate(thrust_arrows(self._positions, self.plant.thrusters.actual, eta)):
            markers.append(marker("thrust", i, Marker.ARROW, arrow, t_ns, THRUST_RGBA, 0.02))
        self._markers_pub.publish(MarkerArray(markers=markers))

    def _arm(self) -> None:
        """Lockstep: start the bounded wait for the answer; real time: start the step timer (once)."""
        if self._wait is not None:
            self._wait.arm(self.params[WAIT_TIMEOUTS[self.gate.wait]])
        elif self._tick_timer is None:
            self._tick_timer = wall_timer(self, self.params["dt"] / self.params["real_time_factor"], self._on_tick)

    def _on_timeout(self) -> None:
        if self.gate.on_timeout():
            self.get_logger().warning(
                f"no thruster command answered t = {self.plant.t:.3f} s within "
                f"{self.params['lockstep_timeout']} s: stepping on with the last command (lockstep degraded)"
            )
        self.health.event("lockstep_timeouts")
        self._advance()

    def on_shutdown(self) -> None:
        self.health.finish(f"stopped at t = {self.plant.t:.3f} s after {self.plant.step_index} steps")


def main() -> None:
    main_exit(SimNode, "marine_sim")


if __name__ == "__main__":
    main()
