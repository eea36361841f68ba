"""thrust_allocator node: /tau (geometry_msgs/Wrench, body frame) in, setpoints out.

Publishes /thruster_setpoints (marine_msgs/ThrusterSetpoints) and then
/allocation_status (marine_msgs/AllocationStatus), both stamped with the
sim time at which the /tau arrived (in lockstep, the time of the step the
command answers); and /allocation_capacity (marine_msgs/AllocationCapacity,
latched) at start and on every reconfiguration, stamped with the sim time
from which it holds. The node follows /clock with a subscription of its own, not
through rclpy's time source (use_sim_time stays false), which would take
every /clock a second time; its /diagnostics carry the same sim time.
With ``actuator_dynamics`` the allocator predicts the thrusters' actual
forces step by step, one answered /tau a step (lockstep's handshake), and
fault detection compares /applied_wrench with them.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from geometry_msgs.msg import Wrench, WrenchStamped
from rclpy.node import Node

from marine_common.configs import as_parameters, from_mapping
from marine_common.finite import all_finite
from marine_common.frames import BODY_FRAME
from marine_common.ros.cdr import subscribe_decoded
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
)
from marine_common.thruster_health import attainable_box, in_use
from marine_common.vessel import VesselError, load_vessel_file
from marine_msgs.msg import AllocationCapacity, AllocationStatus, ThrusterSetpoint, ThrusterSetpoints
from marine_msgs.srv import SetThrusterState
from thrust_allocator.allocator import (
    SEARCHES,
    STATUS_FALLBACK_PREVIOUS,
    STATUS_FALLBACK_PROJECTED,
    STATUS_SUBOPTIMAL,
    ThrustAllocator,
    build_allocator,
)
from thrust_allocator.capacity import CapacitySchedule
from thrust_allocator.command_stamps import CommandStamps
from thrust_allocator.config import AllocatorConfig
from thrust_allocator.fault_detection import FaultDetector
from thrust_allocator.polar import polar_setpoint
from thrust_allocator.solvers import SOLVERS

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
]


def _allocator(vessel, p: dict[str, Any]) -> ThrustAllocator:
    return build_allocator(from_mapping(AllocatorConfig, p), vessel)


class AllocatorNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("thrust_allocator", **kwargs)
        self.params = ParameterSet(self, SPECS)
        try:
            self.vessel = load_vessel_file(self.params["vessel_file"])
            self.capacity = CapacitySchedule(self.vessel, self.params["thruster_events"])
            self.allocator = _allocator(self.vessel, self.params.values)
        except (VesselError, ValueError) as exc:
            raise ConfigurationError(str(exc)) from None
        self.params.on_change = self._on_params
        self.health = NodeHealth(self)
        self.health.stamp_ns = self.sim_time_ns
        self._status_pub = self.health.publisher(ALLOCATION_STATUS)
        self._setpoints_pub = self.health.publisher(THRUSTER_SETPOINTS)
        self._capacity_pub = self.health.publisher(ALLOCATION_CAPACITY)
        subscribe_decoded(self, TAU, self._on_tau, lambda why: self.health.reject("tau", why))
        self._stamps: CommandStamps[tuple[np.ndarray, bool]] = CommandStamps()  # (tau, finite)
        # Sim time as the last /clock says, read here rather than through rclpy's time source: its
        # first message (t = 0, where the clock starts) changes no time, and a command that overtakes
        # a tick must wait for that tick, the first included (command_stamps.py).
        self._clock_ns: int | None = None
        subscribe_decoded(self, CLOCK, self._on_clock, lambda why: self.health.reject("clock", why))
        # The bounded wait of a /tau for its /clock tick (deadline.py: no timer cancelled or reset).
        self._clock_wait = WallDeadline(self, self.params["clock_wait"], self._on_clock_wait_over)
        self.detector: FaultDetector | None = None
        self._sent: dict[int, np.ndarray] = {}  # stamp (ns) -> pairs U (h, 2) sent, awaiting the applied wrench
        if self.params["fault_detection"]:
            self.detector = FaultDetector(
                self.vessel, self.params["fault_detection_threshold"], self.params["fault_detection_steps"]
            )
            subscribe_decoded(
                self, APPLIED_WRENCH, self._on_applied, lambda why: self.health.reject("applied_wrench", why)
            )
        self._setpoints = ThrusterSetpoints()
        self._setpoints.header.frame_id = BODY_FRAME
        self._setpoints.thrusters = [ThrusterSetpoint() for _ in self.vessel.thrusters]
        self._status = AllocationStatus()
        self._status.header.frame_id = BODY_FRAME
        self._in_use: list[str] = []
        self._announce_capacity(self.vessel, 0)
        self.create_service(SetThrusterState, "~/set_thruster_state", self._on_set_state)
        self.get_logger().info(
            f"{len(self.allocator.combinations)} region combinations, solver {self.params['solver']}, "
            f"Q = {self.params['q_diag']}, beta = {self.params['beta']}"
        )

    def _on_params(self, p: dict[str, Any]) -> None:
        # Each raises ValueError with a reason: the update is refused, with nothing changed.
        allocator = _allocator(self.capacity.vessel(), p)
        if p["thruster_events"] != self.params["thruster_events"]:
            self.capacity.replace(p["thruster_events"])
        allocator.take_state(self.allocator)
        self.allocator = allocator
        self.get_logger().info(f"allocator rebuilt: solver {p['solver']}, Q = {p['q_diag']}, beta = {p['beta']}")

    def _announce_capacity(self, vessel, t_ns: int) -> None:
        """/allocation_capacity: the thrusters in use and the attainable box from sim time ``t_ns`` on."""
        self._in_use = list(in_use(vessel))
        msg = AllocationCapacity(thrusters_in_use=self._in_use, degraded=self.capacity.degraded)
        msg.header.frame_id = BODY_FRAME
        set_stamp(msg.header.stamp, t_ns)
        lower, upper = attainable_box(vessel)
        fill_wrench(msg.attainable_min, lower)
        fill_wrench(msg.attainable_max, upper)
        self._capacity_pub.publish(msg)

    def _apply_capacity_events(self, t_ns: int) -> None:
        """Rebuild the allocator when announced thruster states come due (before this step's QPs)."""
        due = self.capacity.apply_due(t_ns / 1e9)
        if due:
            self._reconfigure(t_ns, "; ".join(str(e) for e in due))

    def _reconfigure(self, t_ns: int, why: str) -> None:
        vessel = self.capacity.vessel()
        allocator = _allocator(vessel, self.params.values)
        allocator.take_state(self.allocator)
        self.allocator = allocator
        self._announce_capacity(vessel, t_ns)
        self.health.event("thruster_reconfigurations")
        self.get_logger().warning(
            f"t = {t_ns / 1e9:.3f} s: {why}: allocating with {', '.join(self._in_use) or 'no thruster'} "
            f"({len(self.allocator.combinations)} region combinations)"
        )

    def _on_set_state(
        self, request: SetThrusterState.Request, response: SetThrusterState.Response
    ) -> SetThrusterState.Response:
        """~/set_thruster_state: failed, derated or ok from the next /tau on."""
        try:
            self.capacity.set_state(request.thruster, request.state, request.factor)
        except ValueError as exc:
            response.success, response.message = False, str(exc)
            self.get_logger().warning(f"set_thruster_state refused: {exc}")
        else:
            detail = f" {request.factor:g}" if request.state == "derated" else ""
            self._reconfigure(self.sim_time_ns(), f"{request.thruster} {request.state}{detail}")
            response.success, response.message = True, f"{request.thruster} {request.state}{detail}"
        response.thrusters_in_use = list(self._in_use)
        return response

    def _on_applied(self, msg: WrenchStamped) -> None:
        """Compare what the plant applied over a step with the pairs sent for it (fault detection)."""
        stamp = stamp_to_ns(msg.header.stamp)
        u = self._sent.pop(stamp, None)
        for old in [s for s in self._sent if s < stamp]:  # steps whose wrench will not come
            del self._sent[old]
        if u is None:
            return
        applied = wrench_to_array(msg.wrench)
        if not all_finite(applied):
            self.health.reject("applied_wrench", "non-finite wrench")
            return
        name = self.detector.observe(u, applied)
        if name is not None and name not in self.capacity.factors:
            self.capacity.set_state(name, "failed")
            self.health.event("detected_faults")
            self._reconfigure(
                stamp,
                f"thruster {name} did not deliver its command on {self.detector.steps} steps in a row: taken out",
            )

    def _on_tau(self, msg: Wrench) -> None:
        tau = wrench_to_array(msg)
        finite = all_finite(tau)
        if not finite:  # counted on arrival, whether or not it waits for its tick
            self.health.reject("tau", f"non-finite wrench {tau.tolist()}: previous setpoints repeated")
        stamp = self._stamps.on_command((tau, finite), self.sim_time_ns())
        if stamp is None:
            self.health.event("commands_ahead_of_clock")
            self._clock_wait.arm(self.params["clock_wait"])
        else:
            self._answer((tau, finite), stamp)

    def sim_time_ns(self) -> int:
        """Sim time (ns) of the last /clock; zero before any (where sim time starts)."""
        return self._clock_ns if self._clock_ns is not None else 0

    def _on_clock(self, msg: Any) -> None:
        self._clock_ns = stamp_to_ns(msg.clock)
        held = self._stamps.on_tick(self._clock_ns)
        if held is not None:
            self._clock_wait.disarm()
            self._answer(*held)

    def _on_clock_wait_over(self) -> None:
        held = self._stamps.release(self.sim_time_ns())
        if held is not None:
            self.health.event(
                "clock_wait_timeouts",
                f"/tau arrived before its step's /clock, which did not come within {self.params['clock_wait']} s: "
                "answered at the current sim time",
            )
            self._answer(*held)

    def _answer(self, command: tuple[np.ndarray, bool], now_ns: int) -> None:
        """Allocate the command's tau (3,) [N, N, Nm] and publish the setpoints and status stamped
        ``now_ns`` (the step answered); a non-finite tau (its flag False, rejected on arrival) repeats
        the previous setpoints."""
        tau, finite = command
        self._apply_capacity_events(now_ns)
        if finite:
            result = self.allocator.allocate(tau)
            self._count(result)
        else:
            result = self.allocator.hold(np.zeros(3))
        # The setpoints first: the plant waits for them, the status can follow while it steps
        # (in separate processes, the status is built and sent while the plant integrates).
        sp = self._setpoints
        set_stamp(sp.header.stamp, now_ns)
        for msg_sp, thruster, piece, u in zip(
            sp.thrusters, self.vessel.thrusters, result.pieces, result.u, strict=True
        ):
            polar = polar_setpoint(thruster, piece, u)
            msg_sp.name, msg_sp.type, msg_sp.mode, msg_sp.region = polar.name, polar.type, polar.mode, polar.region
            msg_sp.angle_deg, msg_sp.force_n = polar.angle_deg, polar.force_n
            msg_sp.force_surge_n, msg_sp.force_sway_n = polar.force_surge_n, polar.force_sway_n
        if self.detector is not None:  # what the thrusters give over the step, as the allocator predicts it
            self._sent[now_ns] = (result.u if result.delivered is None else result.delivered).copy()
        self._setpoints_pub.publish(sp)
        s = self._status
        set_stamp(s.header.stamp, now_ns)
        fill_wrench(s.tau_achieved, result.tau_achieved)
        fill_wrench(s.slack, result.slack)
        s.slack_norm = result.slack_norm
        fill_wrench(s.limit_shortfall, result.limit_shortfall)
        s.combination = result.combination
        s.cost = result.cost
        s.solver = self.allocator.solver
        s.status = result.status
        s.status_text = result.status_text
        s.solve_time_us = result.solve_time_us
        s.iterations = result.iterations
        s.max_region_violation_n = result.max_violation_n
        s.rejected_inputs = self.health.rejected_total
        self._status_pub.publish(s)

    def _count(self, result) -> None:
        """/diagnostics counts of the steps that were not plainly optimal (logged, throttled)."""
        if result.status in (STATUS_FALLBACK_PREVIOUS, STATUS_FALLBACK_PROJECTED):
            self.health.event("solver_fallbacks", f"allocation fallback: {result.status_text}")
        elif result.status == STATUS_SUBOPTIMAL:
            self.health.event("suboptimal_allocations", f"allocation not proven optimal: {result.status_text}")
        if result.robust_solves:
            self.health.event("robust_resolves")

    def on_shutdown(self) -> None:
        self.health.finish()


def main() -> None:
    main_exit(AllocatorNode, "thrust_allocator")


if __name__ == "__main__":
    main()
