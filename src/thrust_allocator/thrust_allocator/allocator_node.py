"""thrust_allocator node: /tau (geometry_msgs/Wrench, body frame) in, setpoints out.

Publishes /thruster_setpoints (marine_msgs/ThrusterSetpoints) and then
/allocation_status (marine_msgs/AllocationStatus), both stamped with the
sim time at which the /tau arrived (in lockstep, the time of the step the
command answers); and /allocation_capacity (marine_msgs/AllocationCapacity,
latched) at start and on every reconfiguration, stamped with the sim time
from which it holds. The node follows /clock with a subscription of its own, not
through rclpy's time source (use_sim_time stays false), which would take
every /clock a second time; its /diagnostics carry the same sim time.
With ``actuator_dynamics`` the allocator plans each step from the
thrusters' actual forces the plant reports (/thruster_states of the step it
answers), or where none came from its prediction; /applied_wrench is
checked against each step's plan (an alarm on /diagnostics when a gap
lasts, ``delivery.py``) and, with ``fault_detection``, against each
thruster's share of it.
"""

from __future__ import annotations

from typing import Any

from rclpy.node import Node

from marine_common.frames import BODY_FRAME
from marine_common.notices import RejectedInputError
from marine_common.polar import polar_setpoint
from marine_common.ros import publisher_watch
from marine_common.ros.cdr import Decoded, subscribe_decoded
from marine_common.ros.conversions import fill_wrench, set_stamp, stamp_to_ns, wrench_to_array
from marine_common.ros.deadline import WallDeadline
from marine_common.ros.health import NodeHealth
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
    APPLIED_WRENCH,
    CLOCK,
    SNAPSHOTS,
    TAU,
    THRUSTER_SETPOINTS,
    THRUSTER_STATES,
)
from marine_common.vessel import Vessel, VesselError
from marine_msgs.msg import AllocationCapacity, AllocationStatus, ThrusterSetpoint, ThrusterSetpoints
from marine_msgs.srv import SetThrusterState
from thrust_allocator.allocation_loop import AllocationLoop, Capacity, Command, status_notices
from thrust_allocator.allocator import SEARCHES, AllocationResult, ThrustAllocator
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.qp.solvers import SOLVERS
from thrust_allocator.supervision.delivery import PLAN_NOT_DELIVERED

spec = spec_maker(AllocatorConfig)  # a parameter's default and description: from the config
SPECS = [
    spec("vessel_file", text(), read_only=True),
    spec("solver", one_of(*SOLVERS)),
    spec("p_diag", vector(None, positive())),
    spec("q_diag", vector(3, positive())),
    spec("beta", non_negative()),
    spec("switching_penalty", non_negative()),
    spec("search", one_of(*SEARCHES)),
    spec("osqp_eps_abs", positive()),
    spec("osqp_eps_rel", positive()),
    spec("osqp_max_iter", integer(1)),
    spec("osqp_polishing", boolean()),
    spec("fault_detection", boolean(), read_only=True),
    spec("fault_detection_threshold", positive(), read_only=True),
    spec("fault_detection_steps", integer(1), read_only=True),
    spec("delivery_gap_threshold", positive()),
    spec("delivery_gap_time_constants", non_negative()),
    spec("delivery_gap_min_steps", integer(1)),
    spec("clock_wait", positive(), read_only=True),
    spec("actuator_dynamics", boolean()),
    spec("rate_limits", boolean()),
    spec("dt", positive()),
    spec("snapshot_period_s", non_negative()),
    spec("thruster_events", text()),
    *publisher_watch.SPECS,
]


def fill_setpoints(msg: ThrusterSetpoints, vessel: Vessel, result: AllocationResult, t_ns: int) -> None:
    """The /thruster_setpoints of one answer: each thruster's pair as angle and force (polar.py)."""
    set_stamp(msg.header.stamp, t_ns)
    for sp, thruster, piece, u in zip(msg.thrusters, vessel.thrusters, result.pieces, result.u, strict=True):
        polar = polar_setpoint(thruster, piece, u)
        sp.name, sp.type, sp.mode, sp.region = polar.name, polar.type, polar.mode, polar.region
        sp.angle_deg, sp.force_n = polar.angle_deg, polar.force_n
        sp.force_surge_n, sp.force_sway_n = polar.force_surge_n, polar.force_sway_n


def fill_status(s: AllocationStatus, result: AllocationResult, solver: str, rejected: int, t_ns: int) -> None:
    """The /allocation_status of one answer."""
    set_stamp(s.header.stamp, t_ns)
    fill_wrench(s.tau_achieved, result.tau_achieved)
    fill_wrench(s.slack, result.slack)
    s.slack_norm = result.slack_norm
    fill_wrench(s.limit_shortfall, result.limit_shortfall)
    s.combination = result.combination
    s.cost = result.cost
    s.solver = solver
    s.status = result.status
    s.status_text = result.status_text
    s.solve_time_us = result.solve_time_us
    s.solve_cpu_time_us = result.solve_cpu_us
    s.iterations = result.iterations
    s.max_region_violation_n = result.max_violation_n
    s.rejected_inputs = rejected


def capacity_message(capacity: Capacity) -> AllocationCapacity:
    msg = AllocationCapacity(thrusters_in_use=list(capacity.in_use), degraded=capacity.degraded)
    msg.header.frame_id = BODY_FRAME
    set_stamp(msg.header.stamp, capacity.t_ns)
    fill_wrench(msg.attainable_min, capacity.lower)
    fill_wrench(msg.attainable_max, capacity.upper)
    fill_wrench(msg.axis_min, capacity.axis_min)
    fill_wrench(msg.axis_max, capacity.axis_max)
    return msg


class AllocatorNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("thrust_allocator", **kwargs)
        self.params = ParameterSet(self, SPECS, AllocatorConfig)
        try:
            self.loop = AllocationLoop(self.params.config)
        except (VesselError, ValueError) as exc:
            raise ConfigurationError(str(exc)) from None
        self.vessel = self.loop.vessel
        self.params.on_change = self._on_params
        self.health = NodeHealth(self)
        self.health.watch_publishers(self.params.config)
        self.health.stamp_ns = lambda: self.loop.sim_time_ns
        self._status_pub = self.health.publisher(ALLOCATION_STATUS)
        self._setpoints_pub = self.health.publisher(THRUSTER_SETPOINTS)
        self._capacity_pub = self.health.publisher(ALLOCATION_CAPACITY)
        self._dt_ns = round(self.loop.config.dt * 1e9)
        self._snapshots = SnapshotPublisher(
            self, self.health, SNAPSHOTS["thrust_allocator"], self.loop.config.snapshot_period_s
        )
        subscribe_decoded(self, TAU, self._on_tau, lambda why: self.health.reject("tau", why))
        subscribe_decoded(self, CLOCK, self._on_clock, lambda why: self.health.reject("clock", why))
        # The bounded wait of a /tau for its /clock tick (deadline.py: no timer cancelled or reset).
        self._clock_wait = WallDeadline(self, self.loop.config.clock_wait, self._on_clock_wait_over)
        subscribe_decoded(self, APPLIED_WRENCH, self._on_applied, lambda why: self.health.reject("applied_wrench", why))
        subscribe_decoded(
            self, THRUSTER_STATES, self._on_states, lambda why: self.health.reject("thruster_states", why)
        )
        self._setpoints = ThrusterSetpoints()
        self._setpoints.header.frame_id = BODY_FRAME
        self._setpoints.thrusters = [ThrusterSetpoint() for _ in self.vessel.thrusters]
        self._status = AllocationStatus()
        self._status.header.frame_id = BODY_FRAME
        self._capacity_pub.publish(capacity_message(self.loop.capacity_in_force))
        self.create_service(SetThrusterState, "~/set_thruster_state", self._on_set_state)
        self.get_logger().info(
            f"{len(self.allocator.combinations)} region combinations, solver {self.loop.config.solver}, "
            f"Q = {list(self.loop.config.q_diag)}, beta = {self.loop.config.beta}"
        )

    @property
    def allocator(self) -> ThrustAllocator:
        return self.loop.allocator

    def _on_params(self, config: AllocatorConfig) -> None:
        self.loop.apply(config)  # ValueError with a reason: the update is refused, with nothing changed
        self.get_logger().info(
            f"allocator rebuilt: solver {config.solver}, Q = {list(config.q_diag)}, beta = {config.beta}"
        )

    def _announce(self, capacity: Capacity) -> None:
        """A reconfiguration: /allocation_capacity, counted and logged."""
        self._capacity_pub.publish(capacity_message(capacity))
        self.health.event("thruster_reconfigurations")
        self.get_logger().warning(
            f"t = {capacity.t_ns / 1e9:.3f} s: {capacity.why}: allocating with "
            f"{', '.join(capacity.in_use) or 'no thruster'} ({capacity.combinations} region combinations)"
        )

    def _on_set_state(
        self, request: SetThrusterState.Request, response: SetThrusterState.Response
    ) -> SetThrusterState.Response:
        """~/set_thruster_state: failed, derated or ok from the next /tau on."""
        try:
            capacity = self.loop.set_state(request.thruster, request.state, request.factor)
        except ValueError as exc:
            response.success, response.message = False, str(exc)
            self.get_logger().warning(f"set_thruster_state refused: {exc}")
        else:
            self._announce(capacity)
            response.success, response.message = True, capacity.why
        response.thrusters_in_use = list(self.loop.capacity_in_force.in_use)
        return response

    def _on_states(self, msg: Decoded) -> None:
        states = [(s.name, s.force_surge_n, s.force_sway_n, s.region) for s in msg.thrusters]
        try:
            self.loop.take_states(stamp_to_ns(msg.header.stamp), states)
        except RejectedInputError as exc:
            self.health.reject("thruster_states", str(exc))

    def _on_applied(self, msg: Decoded) -> None:
        try:
            capacity, notices = self.loop.take_applied(stamp_to_ns(msg.header.stamp), wrench_to_array(msg.wrench))
        except RejectedInputError as exc:
            self.health.reject("applied_wrench", str(exc))
            return
        self.health.tell(notices)
        self.health.set_alarm(PLAN_NOT_DELIVERED, self.loop.delivery.alarm)
        if capacity is not None:
            self.health.event("detected_faults")
            self._announce(capacity)
        self._snapshots.publish(stamp_to_ns(msg.header.stamp), self.loop.snapshot)  # the cut after that step

    def _on_tau(self, msg: Decoded) -> None:
        command, stamp = self.loop.take_tau(wrench_to_array(msg))
        if not command.finite:  # counted on arrival, whether or not it waits for its tick
            self.health.reject("tau", f"non-finite wrench {command.tau.tolist()}: previous setpoints repeated")
        if stamp is None:
            self.health.event("commands_ahead_of_clock")
            self._clock_wait.arm(self.loop.config.clock_wait)
        else:
            self._answer(command, stamp)

    def _on_clock(self, msg: Decoded) -> None:
        held = self.loop.take_clock(stamp_to_ns(msg.clock))
        if held is not None:
            self._clock_wait.disarm()
            self._answer(*held)

    def _on_clock_wait_over(self) -> None:
        held = self.loop.clock_wait_over()
        if held is not None:
            self.health.event(
                "clock_wait_timeouts",
                f"/tau arrived before its step's /clock, which did not come within {self.loop.config.clock_wait} s: "
                "answered at the current sim time",
            )
            self._answer(*held)

    def _answer(self, command: Command, now_ns: int) -> None:
        """Allocate and publish the setpoints and the status stamped ``now_ns`` (the step answered)."""
        # The cut after the step before, if the wrench applied over it has not come yet (real time:
        # this /tau overtook it); the restore then takes that wrench from the plant's snapshot.
        self._snapshots.publish(now_ns - self._dt_ns, self.loop.snapshot)
        result, capacity, notices = self.loop.answer(command, now_ns)
        if capacity is not None:
            self._announce(capacity)
        self.health.tell(notices)
        self.health.tell(status_notices(result))
        # The setpoints first: the plant waits for them, the status can follow while it steps
        # (in separate processes, the status is built and sent while the plant integrates).
        fill_setpoints(self._setpoints, self.vessel, result, now_ns)
        self._setpoints_pub.publish(self._setpoints)
        fill_status(self._status, result, self.allocator.solver, self.health.rejected_total, now_ns)
        self._status_pub.publish(self._status)

    def on_shutdown(self) -> None:
        self.health.finish()


def main() -> None:
    main_exit(AllocatorNode, "thrust_allocator")


if __name__ == "__main__":
    main()
