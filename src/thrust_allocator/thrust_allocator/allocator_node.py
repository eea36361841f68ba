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

from marine_common.configs import as_parameters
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
    ParamSpec,
    boolean,
    integer,
    non_negative,
    one_of,
    positive,
    text,
    vector,
)
from marine_common.ros.runtime import main_exit
from marine_common.ros.topics import (
    ALLOCATION_CAPACITY,
    ALLOCATION_STATUS,
    APPLIED_WRENCH,
    CLOCK,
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

_D = as_parameters(AllocatorConfig())  # the defaults, once (lists for vectors)
SPECS = [
    ParamSpec(
        "vessel_file", _D["vessel_file"], "Vessel description YAML; empty: marine_common's Cybership II", text(), True
    ),
    ParamSpec("solver", _D["solver"], "osqp, daqp or pinv (unconstrained baseline)", one_of(*SOLVERS)),
    ParamSpec(
        "p_diag",
        _D["p_diag"],
        "P diagonal, eq. (38): one value p (P = p I, sized from the vessel) or one per force component (2h)",
        vector(None, positive()),
    ),
    ParamSpec("q_diag", _D["q_diag"], "Q diagonal, eq. (38): slack weights [X, Y, N]", vector(3, positive())),
    ParamSpec("beta", _D["beta"], "beta, eq. (38): weight of the largest force", non_negative()),
    ParamSpec(
        "switching_penalty",
        _D["switching_penalty"],
        "Cost added to a combination other than the previous one",
        non_negative(),
    ),
    ParamSpec(
        "search",
        _D["search"],
        "Combination search: bounded (enumeration pruned by dual bounds, usually one QP), enumerate (one QP per "
        "combination, the paper) or branch_and_bound (convex-hull relaxation); all give the same optimum",
        one_of(*SEARCHES),
    ),
    ParamSpec("osqp_eps_abs", _D["osqp_eps_abs"], "OSQP absolute tolerance", positive()),
    ParamSpec("osqp_eps_rel", _D["osqp_eps_rel"], "OSQP relative tolerance", positive()),
    ParamSpec("osqp_max_iter", _D["osqp_max_iter"], "OSQP iteration cap", integer(1)),
    ParamSpec("osqp_polishing", _D["osqp_polishing"], "OSQP solution polishing", boolean()),
    ParamSpec(
        "fault_detection",
        _D["fault_detection"],
        "Take out, without being told, a thruster whose delivered force (from /applied_wrench) differs "
        "from its command by more than fault_detection_threshold on fault_detection_steps steps in a row. "
        "The command is compared with what the allocator predicts the thruster gives (actuator_dynamics)",
        boolean(),
        True,
    ),
    ParamSpec(
        "fault_detection_threshold",
        _D["fault_detection_threshold"],
        "Pair error (N) that counts as not delivered",
        positive(),
        True,
    ),
    ParamSpec(
        "fault_detection_steps", _D["fault_detection_steps"], "Consecutive steps that declare a fault", integer(1), True
    ),
    ParamSpec(
        "delivery_gap_threshold",
        _D["delivery_gap_threshold"],
        "Largest component (N, Nm) of |applied - planned| wrench above which a step counts as not delivered",
        positive(),
    ),
    ParamSpec(
        "delivery_gap_time_constants",
        _D["delivery_gap_time_constants"],
        "How many of the slowest thruster's time constants a gap may last before it is an alarm",
        non_negative(),
    ),
    ParamSpec(
        "delivery_gap_min_steps",
        _D["delivery_gap_min_steps"],
        "Steps a gap may always last before it is an alarm",
        integer(1),
    ),
    ParamSpec(
        "clock_wait",
        _D["clock_wait"],
        "Wall seconds a /tau that arrived before its step's /clock (possible across hosts) waits for that "
        "tick before it is answered at the current sim time",
        positive(),
        True,
    ),
    ParamSpec(
        "actuator_dynamics",
        _D["actuator_dynamics"],
        "The thrusters follow their setpoints by the vessel file's dynamics (as the plant's actuator_dynamics): "
        "their actual forces are predicted",
        boolean(),
    ),
    ParamSpec(
        "rate_limits",
        _D["rate_limits"],
        "With actuator_dynamics: each step, plan forces the thrusters can reach from their actual ones "
        "(lag, force and turn rates); false: the paper's QP",
        boolean(),
    ),
    ParamSpec("dt", _D["dt"], "One allocation step (s): the plant's step", positive()),
    ParamSpec(
        "thruster_events",
        _D["thruster_events"],
        "Announced thruster states 'T THRUSTER failed|derated FACTOR|ok' separated by ';', taken when sim "
        "time reaches T (a past T: at the next /tau); the next QPs are formed without a failed thruster and "
        "with a derated one's region scaled. Setting it replaces the pending events",
        text(),
    ),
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
    return msg


class AllocatorNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("thrust_allocator", **kwargs)
        self.params = ParameterSet(self, SPECS)
        try:
            self.loop = AllocationLoop(self.params.values)
        except (VesselError, ValueError) as exc:
            raise ConfigurationError(str(exc)) from None
        self.vessel = self.loop.vessel
        self.params.on_change = self._on_params
        self.health = NodeHealth(self)
        self.health.watch_publishers(self.params.values)
        self.health.stamp_ns = lambda: self.loop.sim_time_ns
        self._status_pub = self.health.publisher(ALLOCATION_STATUS)
        self._setpoints_pub = self.health.publisher(THRUSTER_SETPOINTS)
        self._capacity_pub = self.health.publisher(ALLOCATION_CAPACITY)
        subscribe_decoded(self, TAU, self._on_tau, lambda why: self.health.reject("tau", why))
        subscribe_decoded(self, CLOCK, self._on_clock, lambda why: self.health.reject("clock", why))
        # The bounded wait of a /tau for its /clock tick (deadline.py: no timer cancelled or reset).
        self._clock_wait = WallDeadline(self, self.params["clock_wait"], self._on_clock_wait_over)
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
            f"{len(self.allocator.combinations)} region combinations, solver {self.params['solver']}, "
            f"Q = {self.params['q_diag']}, beta = {self.params['beta']}"
        )

    @property
    def allocator(self) -> ThrustAllocator:
        return self.loop.allocator

    def _on_params(self, p: dict[str, Any]) -> None:
        self.loop.apply(p)  # ValueError with a reason: the update is refused, with nothing changed
        self.get_logger().info(f"allocator rebuilt: solver {p['solver']}, Q = {p['q_diag']}, beta = {p['beta']}")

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

    def _on_tau(self, msg: Decoded) -> None:
        command, stamp = self.loop.take_tau(wrench_to_array(msg))
        if not command.finite:  # counted on arrival, whether or not it waits for its tick
            self.health.reject("tau", f"non-finite wrench {command.tau.tolist()}: previous setpoints repeated")
        if stamp is None:
            self.health.event("commands_ahead_of_clock")
            self._clock_wait.arm(self.params["clock_wait"])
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
                f"/tau arrived before its step's /clock, which did not come within {self.params['clock_wait']} s: "
                "answered at the current sim time",
            )
            self._answer(*held)

    def _answer(self, command: Command, now_ns: int) -> None:
        """Allocate and publish the setpoints and the status stamped ``now_ns`` (the step answered)."""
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
