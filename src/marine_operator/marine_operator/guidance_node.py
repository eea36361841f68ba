"""guidance node: /controller_state, /thruster_setpoints, /allocation_capacity and (with the online
consequence analysis) /consequence in, /guidance out.

Off the loop: the loop never waits for it (a process of its own, started by
the orchestrator). Every ``publish_period_s`` of sim time it pairs the controller
step and the setpoints of that stamp and publishes one marine_msgs/Guidance
(``guidance/guidance_loop.py``, ``guidance/guidance.py``), stamped with it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from rclpy.node import Node

from marine_common.finite import all_finite
from marine_common.frames import BODY_FRAME
from marine_common.ros.cdr import Decoded, subscribe_decoded
from marine_common.ros.conversions import set_stamp, stamp_to_ns, wrench_to_array
from marine_common.ros.health import NodeHealth
from marine_common.ros.parameters import ConfigurationError, ParameterSet, non_negative, positive, spec_maker, text
from marine_common.ros.runtime import main_exit
from marine_common.ros.topics import ALLOCATION_CAPACITY, CONSEQUENCE, CONTROLLER_STATE, GUIDANCE, THRUSTER_SETPOINTS
from marine_common.vessel import VesselError, load_vessel_file
from marine_msgs.msg import AllocationCapacity, ConsequenceAnalysis, Guidance, GuidanceAlarm
from marine_operator.guidance.alarms import Alarm
from marine_operator.guidance.config import GuidanceConfig
from marine_operator.guidance.consequence_reading import reading_of
from marine_operator.guidance.guidance import GuidanceCore, GuidanceFrame
from marine_operator.guidance.guidance_loop import GuidanceLoop
from marine_operator.guidance.limits import LIMIT_NAMES, OperationalLimits, limits_with

spec = spec_maker(GuidanceConfig)
SPECS = [
    spec("vessel_file", text(), read_only=True),
    spec("publish_period_s", positive(), read_only=True),
    *(spec(n, non_negative(), read_only=True) for n in LIMIT_NAMES),
]


def alarm_message(a: Alarm) -> GuidanceAlarm:
    cleared = -1.0 if math.isnan(a.cleared_s) else a.cleared_s
    return GuidanceAlarm(
        name=a.name, level=a.level, raised_s=a.raised_s, cleared_s=cleared, value=a.value, limit=a.limit
    )


def guidance_message(f: GuidanceFrame, names: tuple[str, ...], limits: OperationalLimits) -> Guidance:
    msg = Guidance(mode=f.mode, commanded_by=f.station, thruster_names=list(names))
    for name in LIMIT_NAMES:
        setattr(msg, name, float(getattr(limits, name)))
    msg.header.frame_id = BODY_FRAME
    set_stamp(msg.header.stamp, round(f.t_s * 1e9))
    msg.thruster_load = f.loads.tolist()
    msg.thruster_angle_deg = f.angles_deg.tolist()
    msg.command_utilization = f.utilization
    msg.position_deviation_m = f.position_deviation_m
    msg.heading_deviation_deg = f.heading_deviation_deg
    msg.limit_state = f.state
    c = f.consequence
    msg.consequence_static_margin = msg.consequence_peak_position_m = math.nan
    if c is not None:
        msg.consequence_static_worst, msg.consequence_static_margin = c.static_worst, c.static_margin
        msg.consequence_dynamic_worst, msg.consequence_peak_position_m = c.dynamic_worst, c.dynamic_peak_position_m
    msg.active = [alarm_message(a) for a in f.active]
    msg.changed = [alarm_message(a) for a in f.changed]
    return msg


class GuidanceNode(Node):
    def __init__(self, **kwargs: Any) -> None:
        super().__init__("guidance", **kwargs)
        self.params = ParameterSet(self, SPECS, GuidanceConfig)
        config = self.params.config
        try:
            vessel = load_vessel_file(config.vessel_file)
            limits = limits_with(vessel.scale, config.limits_given())
        except (VesselError, ValueError) as exc:
            raise ConfigurationError(str(exc)) from None
        self.names = vessel.thruster_names
        self.limits = limits
        self.loop = GuidanceLoop(GuidanceCore(vessel, limits), config.publish_period_s)
        self.health = NodeHealth(self)
        self.health.stamp_ns = lambda: self._last_ns
        self._last_ns = 0
        # The inputs before the publisher: once /guidance is on the graph (what the start waits for), so are they.
        subscribe_decoded(
            self, CONTROLLER_STATE, self._on_state, lambda why: self.health.reject("controller_state", why)
        )
        subscribe_decoded(
            self, THRUSTER_SETPOINTS, self._on_setpoints, lambda why: self.health.reject("thruster_setpoints", why)
        )
        self.create_subscription(
            AllocationCapacity, ALLOCATION_CAPACITY.name, self._on_capacity, ALLOCATION_CAPACITY.qos()
        )
        self.create_subscription(ConsequenceAnalysis, CONSEQUENCE.name, self._on_consequence, CONSEQUENCE.qos())
        self._pub = self.health.publisher(GUIDANCE)
        self.get_logger().info(
            f"every {config.publish_period_s} s of sim time; limits {limits.position_warning_m * 1e3:.1f} / "
            f"{limits.position_alarm_m * 1e3:.1f} mm, {limits.heading_warning_deg} / {limits.heading_alarm_deg} deg, "
            f"load {limits.thrust_load_warning} / {limits.thrust_load_alarm}"
        )

    def _publish(self, frame: GuidanceFrame | None) -> None:
        if frame is None:
            return
        self._pub.publish(guidance_message(frame, self.names, self.limits))
        for alarm in frame.changed:  # rclpy: one call site, one severity
            if alarm.active:
                self.get_logger().warning(alarm.describe(), throttle_duration_sec=1.0)
            else:
                self.get_logger().info(alarm.describe(), throttle_duration_sec=1.0)

    def _on_state(self, msg: Decoded) -> None:
        t_ns = stamp_to_ns(msg.header.stamp)
        self._last_ns = max(self._last_ns, t_ns)
        state = {
            "mode": msg.mode,
            "station": msg.commanded_by,
            "eta": np.asarray(msg.eta, dtype=float),
            "setpoint": np.asarray(msg.setpoint, dtype=float),
            "tau": wrench_to_array(msg.tau_commanded),
        }
        if not all(all_finite(state[k]) for k in ("eta", "setpoint", "tau")):
            self.health.reject("controller_state", "non-finite pose, setpoint or command")
            return
        self._publish(self.loop.take_state(t_ns, **state))

    def _on_setpoints(self, msg: Decoded) -> None:
        if tuple(sp.name for sp in msg.thrusters) != self.names:
            self.health.reject(
                "thruster_setpoints", f"thrusters {[sp.name for sp in msg.thrusters]} are not the vessel's"
            )
            return
        forces = np.array([[sp.force_surge_n, sp.force_sway_n] for sp in msg.thrusters])
        if not all_finite(forces):
            self.health.reject("thruster_setpoints", "non-finite force")
            return
        self._publish(self.loop.take_forces(stamp_to_ns(msg.header.stamp), forces))

    def _on_capacity(self, msg: AllocationCapacity) -> None:
        self.loop.core.set_in_use(list(msg.thrusters_in_use))

    def _on_consequence(self, msg: ConsequenceAnalysis) -> None:
        self.loop.core.take_consequence(reading_of(msg, stamp_to_ns(msg.header.stamp) / 1e9))

    def on_shutdown(self) -> None:
        self.health.finish()


def main() -> None:
    main_exit(GuidanceNode, "guidance")


if __name__ == "__main__":
    main()
