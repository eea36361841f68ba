"""marine_sim node: the plant on the ROS graph. It owns time.

Publishes /clock (rosgraph_msgs/Clock), /odom (nav_msgs/Odometry: pose in
world_ned, twist in base_link_frd), /thruster_states
(marine_msgs/ThrusterStates: each thruster's actual force at the step's
start, the feedback a drive gives, with the stamp of the command followed
over the step before) and /applied_wrench (geometry_msgs/WrenchStamped: the
generalized force applied to the hull over the step that starts at its
stamp). Subscribes /thruster_setpoints
(marine_msgs/ThrusterSetpoints). Services ~/start and ~/reset (std_srvs/Trigger).

Lockstep mode: publish step k, wait (bounded) for the setpoints stamped with
step k, integrate, publish step k+1. Real-time mode: integrate on a wall timer
with the latest valid command (zero-order hold): a due step goes once its
answer is in (at the tick, or when the answer comes), or a period late
without it; behind its pace, each next step as soon as its answer is in. In both, a command older than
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

from marine_common.drawing import hull_outline, thrust_arrows, to_earth
from marine_common.frames import BODY_FRAME
from marine_common.notices import RejectedInputError
from marine_common.polar import polar_setpoint
from marine_common.ros import publisher_watch
from marine_common.ros.cdr import Decoded, subscribe_decoded
from marine_common.ros.conversions import fill_odometry, fill_wrench, set_stamp, stamp_to_ns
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
    real,
    spec_maker,
    text,
    vector,
)
from marine_common.ros.runtime import NodeFatalError, main_exit, wall_timer
from marine_common.ros.snapshot_msg import SnapshotPublisher
from marine_common.ros.topics import (
    APPLIED_WRENCH,
    CLOCK,
    ODOM,
    SNAPSHOTS,
    THRUSTER_SETPOINTS,
    THRUSTER_STATES,
    VISUALIZATION,
)
from marine_common.vessel import VesselError
from marine_msgs.msg import ThrusterState, ThrusterStates
from marine_sim.config import SimConfig
from marine_sim.current import CURRENTS
from marine_sim.plant import Plant, PlantDivergedError
from marine_sim.sea import DRIFTS, GUSTS
from marine_sim.sim_loop import SimLoop, StepReport, shortest_wait_s

spec = spec_maker(SimConfig)  # a parameter's default and description: from the config
HULL_RGBA, THRUST_RGBA = (0.1, 0.4, 0.8, 1.0), (0.9, 0.2, 0.1, 1.0)
HULL = hull_outline()  # (k, 2) body-frame outline (m)
STEPS_LATE = "steps_late"  # event: real-time steps taken more than stepping.LATE_PERIODS periods late
STEPS_LATE_ONE = "steps_late_one_period"  # event: real-time steps taken more than one period late
SPECS = [
    spec("vessel_file", text(), read_only=True),
    spec("dt", real(1e-5, 1.0, strict_min=True), read_only=True),
    spec("mode", one_of("lockstep", "realtime"), read_only=True),
    spec("real_time_factor", positive()),
    spec("autostart", boolean(), read_only=True),
    spec("duration", non_negative()),
    spec("lockstep_timeout", positive()),
    spec("lockstep_degraded_timeout", positive()),
    spec("command_timeout", positive()),
    spec("initial_pose", vector(3)),
    spec("initial_velocity", vector(3)),
    spec("disturbance", one_of("paper", "none", "constant")),
    spec("disturbance_constant", vector(3)),
    spec("actuator_dynamics", boolean(), read_only=True),
    spec("current", one_of(*CURRENTS), read_only=True),
    spec("current_speed", non_negative(), read_only=True),
    spec("current_direction", real(), read_only=True),
    spec("current_speed_sigma", non_negative(), read_only=True),
    spec("current_direction_sigma", non_negative(), read_only=True),
    spec("current_time_constant", positive(), read_only=True),
    spec("current_seed", integer(0), read_only=True),
    spec("current_ramp_start", non_negative(), read_only=True),
    spec("current_ramp_duration", positive(), read_only=True),
    spec("wind_speed", non_negative(), read_only=True),
    spec("wind_direction", real(), read_only=True),
    spec("wind_gust", one_of(*GUSTS), read_only=True),
    spec("wind_seed", integer(0), read_only=True),
    spec("waves_hs", non_negative(), read_only=True),
    spec("waves_tp", positive(), read_only=True),
    spec("waves_gamma", positive(), read_only=True),
    spec("waves_direction", real(), read_only=True),
    spec("waves_seed", integer(0), read_only=True),
    spec("waves_drift", one_of(*DRIFTS), read_only=True),
    spec("sea_ramp_duration", non_negative(), read_only=True),
    spec("visualization_period", non_negative()),
    spec("snapshot_period_s", non_negative()),
    spec("fault_events", text()),
    *publisher_watch.SPECS,
]


def fill_thruster_states(msg: ThrusterStates, plant: Plant, t_ns: int, last: StepReport | None) -> None:
    """The /thruster_states of the state at ``t_ns``: each actual force in polar form (the piece the
    plant holds it in) and the command followed over ``last``, the step that ended there."""
    set_stamp(msg.header.stamp, t_ns)
    msg.commanded = last is not None and last.command_ns is not None
    set_stamp(msg.command_stamp, last.command_ns if msg.commanded else 0)
    msg.command_in_time = last is not None and last.in_time
    bank = plant.thrusters
    for state, thruster, piece, force in zip(
        msg.thrusters, bank.vessel.thrusters, bank.pieces, bank.actual, strict=True
    ):
        polar = polar_setpoint(thruster, piece, force)
        state.name, state.mode, state.region = polar.name, polar.mode, polar.region
        state.angle_deg, state.force_n = polar.angle_deg, polar.force_n
        state.force_surge_n, state.force_sway_n = polar.force_surge_n, polar.force_sway_n


def plant_markers(plant: Plant, positions_m: np.ndarray, t_ns: int) -> MarkerArray:
    """The hull outline and one arrow per thruster's actual force, in the earth frame."""
    eta = plant.eta
    markers = [marker("hull", 0, Marker.LINE_STRIP, to_earth(HULL, eta), t_ns, HULL_RGBA, 0.02)]
    for i, arrow in enumerate(thrust_arrows(positions_m, plant.thrusters.actual, eta)):
        markers.append(marker("thrust", i, Marker.ARROW, arrow, t_ns, THRUST_RGBA, 0.02))
    return MarkerArray(markers=markers)


class SimNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("marine_sim", **kwargs)
        self.params = ParameterSet(self, SPECS, SimConfig)
        try:
            self.loop = SimLoop(self.params.config)
        except (VesselError, ValueError) as exc:
            raise ConfigurationError(str(exc)) from None
        self.plant, self.vessel = self.loop.plant, self.loop.vessel
        self.params.on_change = self._on_params
        self.health = NodeHealth(self)
        self.health.stamp_ns = lambda: self.loop.plant.t_ns  # its reports in the sim time it makes
        self.health.watch_publishers(self.params.config)
        self._clock_pub = self.health.publisher(CLOCK)
        self._odom_pub = self.health.publisher(ODOM)
        self._wrench_pub = self.health.publisher(APPLIED_WRENCH)
        self._states_pub = self.health.publisher(THRUSTER_STATES)
        self._markers_pub = self.health.publisher(VISUALIZATION)
        self._snapshots = SnapshotPublisher(
            self, self.health, SNAPSHOTS["marine_sim"], self.loop.config.snapshot_period_s
        )
        subscribe_decoded(
            self, THRUSTER_SETPOINTS, self._on_setpoints, lambda why: self.health.reject("setpoints", why)
        )
        self.create_service(Trigger, "~/start", self._on_start)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self._odom = Odometry()
        self._clock_msg = ClockMsg()
        self._wrench = WrenchStamped()
        self._wrench.header.frame_id = BODY_FRAME
        self._states = ThrusterStates(thrusters=[ThrusterState() for _ in self.vessel.thrusters])
        self._states.header.frame_id = BODY_FRAME
        # Lockstep: the bounded wait for each step's answer (deadline.py: no timer cancelled or reset);
        # real time: the step timer, made when time starts.
        lockstep = self.loop.gate.lockstep
        self._wait = WallDeadline(self, shortest_wait_s(self.loop.config), self._on_timeout) if lockstep else None
        self._tick_timer = None
        self.get_logger().info(self.loop.describe())
        if self.loop.config.autostart:
            self._start()

    def _on_params(self, config: SimConfig) -> None:
        change = self.loop.apply(config, time.monotonic())  # ValueError with a reason: the update is refused
        if self._wait is not None and change.wait_s is not None:
            self._wait.set_shortest_timeout(change.wait_s)
        if self._tick_timer is not None and change.tick_period_s is not None:
            self._tick_timer.timer_period_ns = round(change.tick_period_s * 1e9)

    def _on_start(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if self.loop.gate.running:
            response.success, response.message = False, "already running"
        else:
            self._start()
            response.success, response.message = True, f"started at t = {self.plant.t:.3f} s"
        return response

    def _on_reset(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        self.loop.reset()
        self.get_logger().info(f"reset to the initial state at t = {self.plant.t:.3f} s")
        response.success, response.message = True, f"reset at t = {self.plant.t:.3f} s"
        return response

    def _start(self) -> None:
        self.loop.start(time.monotonic())
        self.get_logger().info("time starts")
        self._publish_state()
        self._arm()

    def _on_setpoints(self, msg: Decoded) -> None:
        setpoints = [(sp.name, sp.force_surge_n, sp.force_sway_n, sp.region) for sp in msg.thrusters]
        try:
            outcome = self.loop.take_setpoints(stamp_to_ns(msg.header.stamp), setpoints)
        except RejectedInputError as exc:
            self.health.reject("setpoints", str(exc))
            return
        self.health.tell(outcome.notices)
        if outcome.advance:
            self._advance()
        elif self.loop.overdue(now := time.monotonic()):  # real time: its step is due, the answer in
            self._paced_step(now)

    def _on_tick(self) -> None:
        """Real time: one step when one is due and answered, or a period overdue (``tick_steps``)."""
        now = time.monotonic()
        if self.loop.tick_steps(now):
            self._paced_step(now)

    def _paced_step(self, wall_s: float) -> None:
        """Real time: one step at ``wall_s``, its lateness counted."""
        pacer = self.loop.pacer
        late, late_one = pacer.late_steps, pacer.late_steps_one_period
        self.loop.paced(wall_s)
        if pacer.late_steps > late:
            self.health.events[STEPS_LATE] += 1
        if pacer.late_steps_one_period > late_one:
            self.health.events[STEPS_LATE_ONE] += 1
        self._advance()

    def _advance(self) -> None:
        """One step of the loop (``SimLoop.advance``), then the new state out."""
        if self._wait is not None:  # lockstep: the answer (or the timeout) is in
            self._wait.disarm()
        try:
            report = self.loop.advance()
        except PlantDivergedError as exc:
            raise NodeFatalError(str(exc)) from None
        self._publish_state()
        # After the new state, which the controller waits for: the wrench applied over the step
        # (stamped with its start) goes out while the others compute.
        set_stamp(self._wrench.header.stamp, self.plant.t_ns - self.plant.dt_ns)
        fill_wrench(self._wrench.wrench, self.plant.applied_tau)
        self._wrench_pub.publish(self._wrench)
        self._snapshots.publish(self.plant.t_ns - self.plant.dt_ns, self.loop.snapshot)  # the cut after that step
        self.health.tell(report.notices)
        if not report.finished and self.loop.gate.lockstep:
            self._arm()

    def _publish_state(self) -> None:
        t_ns = self.plant.t_ns
        # The thrusters' state first: the allocator has it before the tick (/clock) and the /tau of
        # this step, whichever of the two comes first (a /tau ahead of its tick waits for it).
        fill_thruster_states(self._states, self.plant, t_ns, self.loop.last_step)
        self._states_pub.publish(self._states)
        set_stamp(self._clock_msg.clock, t_ns)
        self._clock_pub.publish(self._clock_msg)
        fill_odometry(self._odom, t_ns, self.plant.eta, self.plant.nu)
        self._odom_pub.publish(self._odom)
        if self.loop.markers_due():
            self._markers_pub.publish(plant_markers(self.plant, self.vessel.positions_m, t_ns))

    def _arm(self) -> None:
        """Lockstep: start the bounded wait for the answer; real time: start the step timer (once)."""
        if self._wait is not None:
            self._wait.arm(self.loop.wait_s)
        elif self._tick_timer is None:
            self._tick_timer = wall_timer(self, self.loop.tick_period_s, self._on_tick)

    def _on_timeout(self) -> None:
        self.health.tell(self.loop.on_timeout())
        self._advance()

    def on_shutdown(self) -> None:
        self.health.finish(f"stopped at t = {self.plant.t:.3f} s after {self.plant.step_index} steps")


def main() -> None:
    main_exit(SimNode, "marine_sim")


if __name__ == "__main__":
    main()
