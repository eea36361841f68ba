"""consequence_analysis node: /odom, /applied_wrench, /allocation_capacity and the loop nodes'
/snapshot/* in; /consequence and /diagnostics out (docs/consequence.md).

Off the loop: a process of its own, at the idle CPU priority, whose dynamic
runs go to its own worker processes or a Dask cluster (``consequence/pool.py``).
No callback waits on a run: a wall timer polls them. /consequence goes out
with each static check (every ``static_period_s`` of sim time) and when a
dynamic update ends. /diagnostics: ERROR while a case fails the static
check, WARN while a case's dynamic verdict is alarm.
"""

from __future__ import annotations

import gc
import math
from typing import Any

import numpy as np
from rclpy.node import Node

from marine_bringup.consequence.analysis import VERDICT, ConsequenceAnalysis
from marine_bringup.consequence.config import DETECTIONS, ConsequenceConfig
from marine_bringup.consequence.dynamic_check import Limits
from marine_bringup.consequence.pool import AnalysisPool
from marine_bringup.consequence.static_check import StaticResult
from marine_common.finite import all_finite
from marine_common.frames import BODY_FRAME
from marine_common.ros.cdr import Decoded, subscribe_decoded
from marine_common.ros.conversions import odometry_velocity, set_stamp, stamp_to_ns, wrench_to_array
from marine_common.ros.health import WORKERS_READY_KEY, NodeHealth
from marine_common.ros.parameters import (
    ConfigurationError,
    ParameterSet,
    integer,
    non_negative,
    positive,
    real,
    spec_maker,
    text,
)
from marine_common.ros.runtime import main_exit
from marine_common.ros.snapshot_msg import snapshot_of
from marine_common.ros.topics import ALLOCATION_CAPACITY, APPLIED_WRENCH, CONSEQUENCE, ODOM, SNAPSHOTS
from marine_common.snapshot import vessel_file_hash
from marine_common.vessel import VesselError, load_vessel_file
from marine_msgs.msg import AllocationCapacity, ConsequenceCase, LoopSnapshot
from marine_msgs.msg import ConsequenceAnalysis as AnalysisMsg
from marine_operator.guidance.limits import LIMIT_NAMES, limits_with

spec = spec_maker(ConsequenceConfig)
SPECS = [
    spec("vessel_file", text(), read_only=True),
    spec("static_period_s", positive(), read_only=True),
    spec("load_window_s", positive(), read_only=True),
    spec("load_lead_s", non_negative(), read_only=True),
    spec("static_margin", positive(), read_only=True),
    spec("min_load_fraction", positive(), read_only=True),
    spec("dynamic_period_s", non_negative(), read_only=True),
    spec("horizon_s", positive(), read_only=True),
    spec("detections", text(), read_only=True),
    spec("workers", integer(1), read_only=True),
    spec("scheduler", text(), read_only=True),
    spec("cpu_share", real(0.0, 1.0, strict_min=True), read_only=True),
    spec("max_cut_age_s", positive(), read_only=True),
    *(spec(n, non_negative(), read_only=True) for n in LIMIT_NAMES),
]
POLL_PERIOD_S = 0.05  # wall s between looks at the dynamic runs


def loop_finite() -> dict[str, tuple[str, ...]]:
    """Each loop node's state paths that must be finite (their loops' ``FINITE``)."""
    from marine_sim.sim_loop import SimLoop
    from ship_controller.control_loop import ControlLoop
    from thrust_allocator.allocation_loop import AllocationLoop

    return {
        "marine_sim": SimLoop.FINITE,
        "ship_controller": ControlLoop.FINITE,
        "thrust_allocator": AllocationLoop.FINITE,
    }


class ConsequenceNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("consequence_analysis", **kwargs)
        self.params = ParameterSet(self, SPECS, ConsequenceConfig)
        config = self.params.config
        try:
            vessel = load_vessel_file(config.vessel_file)
            given = limits_with(vessel.scale, config.limits_given())
            unknown = set(config.detection_list()) - set(DETECTIONS)
            if unknown or not config.detection_list():
                raise ValueError(f"detections: expected some of {', '.join(DETECTIONS)}, got {config.detections!r}")
        except (VesselError, ValueError) as exc:
            raise ConfigurationError(str(exc)) from None
        limits = Limits.of(given)
        self.pool = AnalysisPool(config.workers, config.scheduler) if config.dynamic_period_s > 0.0 else None
        self.analysis = ConsequenceAnalysis(
            vessel,
            config,
            limits,
            None if self.pool is None else self.pool.submit,
            (lambda f: None) if self.pool is None else self.pool.failed,
            vessel_file_hash(config.vessel_file),
            loop_finite(),
        )
        self.health = NodeHealth(self)
        self.health.stamp_ns = lambda: self.analysis.newest_ns
        self.health.extra_values = self._values
        self._said_ready = False
        self._nu: dict[int, np.ndarray] = {}  # the last few /odom velocities by stamp (ns)
        subscribe_decoded(self, ODOM, self._on_odom, lambda why: self.health.reject("odometry", why))
        subscribe_decoded(self, APPLIED_WRENCH, self._on_applied, lambda why: self.health.reject("applied_wrench", why))
        self.create_subscription(
            AllocationCapacity, ALLOCATION_CAPACITY.name, self._on_capacity, ALLOCATION_CAPACITY.qos()
        )
        for topic in SNAPSHOTS.values():
            self.create_subscription(LoopSnapshot, topic.name, self._on_snapshot, topic.qos())
        self._pub = self.health.publisher(CONSEQUENCE)
        self.create_timer(POLL_PERIOD_S, self._poll)
        # Start-up's objects (imports, the vessel, the capability LPs) are never garbage: frozen, a full
        # collection walks only what the run made (12 ms of a static update otherwise, measured).
        gc.freeze()
        cases = ", ".join(c.name for c in self.analysis.static.cases)
        self.get_logger().info(
            f"cases {cases}; static every {config.static_period_s} s (margin {config.static_margin}), "
            + (
                f"dynamic on each snapshot, {config.horizon_s} s ahead, {config.detections}, on {self.pool.where}"
                if self.pool is not None
                else "no dynamic check"
            )
        )

    def _on_odom(self, msg: Decoded) -> None:
        nu = odometry_velocity(msg)
        if not all_finite(nu):
            self.health.reject("odometry", "non-finite velocity")
            return
        self._nu[stamp_to_ns(msg.header.stamp)] = nu
        while len(self._nu) > 8:
            del self._nu[min(self._nu)]

    def _on_applied(self, msg: Decoded) -> None:
        t_ns = stamp_to_ns(msg.header.stamp)  # the step's start: the velocity of that state
        nu = self._nu.pop(t_ns, None)
        if nu is None:
            return  # its /odom not in: the filter takes the next step
        tau = wrench_to_array(msg.wrench)
        if not all_finite(tau):
            self.health.reject("applied_wrench", "non-finite wrench")
            return
        result = self.analysis.take_motion(t_ns, tau, nu)
        if result is not None:
            self._publish(result)

    def _on_capacity(self, msg: AllocationCapacity) -> None:
        self.analysis.set_in_use(list(msg.thrusters_in_use))

    def _on_snapshot(self, msg: LoopSnapshot) -> None:
        try:
            snap = snapshot_of(msg)
        except ValueError as exc:
            self.health.reject("snapshot", f"malformed snapshot: {exc}")
            return
        refused, skipped = self.analysis.cuts.refused, self.analysis.skipped
        self.analysis.take_snapshot(snap)
        if self.analysis.cuts.refused != refused:
            self.health.reject("snapshot", self.analysis.cuts.why)
        if self.analysis.skipped != skipped:
            self.health.event(
                "cuts_skipped",
                f"the cut after t = {self.analysis.skipped_ns / 1e9:.3f} s skipped: an update was running and a "
                "newer cut came",
            )

    @property
    def _workers_ready(self) -> bool:
        return self.pool is None or self.pool.ready

    def _values(self) -> dict[str, str]:
        return {WORKERS_READY_KEY: str(self._workers_ready).lower()}

    def _poll(self) -> None:
        if not self._said_ready and self._workers_ready:
            self._said_ready = True  # the orchestrator starts time once it reads this (readiness.py)
            self.health.publish()
        if self.analysis.poll():
            if self.analysis.dynamic.state != VERDICT:
                self.get_logger().warning(self.analysis.dynamic.state, throttle_duration_sec=5.0)
            if self.analysis.static_result is not None:
                self._publish(self.analysis.static_result)

    def _publish(self, result: StaticResult) -> None:
        a = self.analysis
        msg = analysis_message(a, result)
        self._pub.publish(msg)
        worst = result.worst
        static_text = None
        if result.alarm and worst is not None:
            static_text = f"after a failure of {worst.case.name} the thrusters hold {worst.margin:.2f} x the load"
        dynamic_text = None
        if a.dynamic.alarm and (w := a.dynamic.worst) is not None:
            dynamic_text = (
                f"after a failure of {w.case} ({w.detection}) the ship is predicted {w.peak_position_m * 1e3:.1f} mm "
                f"off at {w.peak_position_after_s:.1f} s"
            )
        self.health.set_alarm("consequence_static", static_text)
        self.health.set_warning("consequence_dynamic", dynamic_text)

    def on_shutdown(self) -> None:
        if self.pool is not None:
            self.pool.close()
        self.health.finish()


def analysis_message(a: ConsequenceAnalysis, result: StaticResult) -> AnalysisMsg:
    """/consequence of the static ``result`` and the dynamic verdicts in force."""
    msg = AnalysisMsg()
    msg.header.frame_id = BODY_FRAME
    set_stamp(msg.header.stamp, a.newest_ns)
    msg.load = result.load.tolist()
    msg.load_ahead, msg.load_lead_s = result.ahead.tolist(), a.config.load_lead_s
    msg.load_has_direction = result.has_direction
    msg.static_alarm_margin = a.static.margin
    msg.static_alarm = result.alarm
    worst = result.worst
    msg.static_worst = "" if worst is None else worst.case.name
    d = a.dynamic
    msg.dynamic_cut_s = -1.0 if d.cut_ns is None else d.cut_ns / 1e9
    msg.dynamic_age_s = a.dynamic_age_s if d.cut_ns is not None else -1.0
    msg.dynamic_load, msg.dynamic_load_rate = d.load.now.tolist(), d.load.rate.tolist()
    msg.dynamic_load_lead_s, msg.dynamic_wall_s = d.load.lead_s, d.wall_s
    msg.dynamic_late, msg.dynamic_state, msg.dynamic_alarm = d.late, d.state, d.alarm
    msg.dynamic_worst = "" if d.worst is None else d.worst.case
    msg.cuts_analysed, msg.cuts_skipped, msg.cuts_refused = a.analysed, a.skipped, a.cuts.refused
    for margin in result.cases:
        case = ConsequenceCase(name=margin.case.name, thrusters=list(margin.case.thrusters))
        case.static_margin, case.worst_direction_capability = margin.margin, margin.worst_direction_capability
        case.static_holds = margin.holds
        p = d.worst_by_case.get(margin.case.name) if d.state == VERDICT else None
        case.dynamic_known = p is not None
        if p is not None:
            case.detection, case.verdict = p.detection, p.verdict
            case.peak_position_m, case.peak_position_after_s = p.peak_position_m, p.peak_position_after_s
            case.peak_heading_deg, case.peak_heading_after_s = p.peak_heading_deg, p.peak_heading_after_s
            case.recovery_s = p.recovery_s
        else:
            case.peak_position_m = case.peak_heading_deg = case.recovery_s = math.nan
            case.peak_position_after_s = case.peak_heading_after_s = math.nan
        msg.cases.append(case)
    return msg


def main() -> None:
    main_exit(ConsequenceNode, "consequence_analysis")


if __name__ == "__main__":
    main()
