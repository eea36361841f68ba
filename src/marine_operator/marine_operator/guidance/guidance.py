"""One guidance frame from one controller step: loads, utilization, deviations, limit state, alarms.

Inputs per step (all from the graph's own topics): the mode and the station
in command, the measured pose and the setpoint (/controller_state), the
command tau (body frame, N, N, Nm) and each thruster's setpoint force
(/thruster_setpoints). The thrusters in use come from /allocation_capacity.

In a run with the online consequence analysis (/consequence), each of its
answers also holds two alarms, apart from the limit state (which is the
ship's own): ``consequence_static`` (ALARM) while the worst single failure
would leave less thrust than the load needs, ``consequence_dynamic``
(WARNING) while a failure now is predicted to take the ship past an alarm
limit. Each frame carries the latest answer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from marine_common.force_capability import ForceCapability
from marine_common.frames import wrap_angle
from marine_common.thruster_geometry import direction_to_paper_angle
from marine_common.thruster_health import in_use_only
from marine_common.vessel import Vessel
from marine_operator.guidance.alarms import ALARM, WARNING, Alarm, AlarmBoard
from marine_operator.guidance.consequence_reading import ConsequenceReading
from marine_operator.guidance.limits import OperationalLimits
from marine_operator.guidance.thruster_load import load

UTILIZATION_CAP = 10.0  # a command the thrusters cannot give in its direction reads as 10 (1000 %)


@dataclass(frozen=True)
class GuidanceInput:
    t_s: float
    mode: str
    station: str
    eta: np.ndarray  # (3,) [m, m, rad] measured, NED
    setpoint: np.ndarray  # (3,) [m, m, rad] what the law holds (auto_position's setpoint, else eta_d)
    tau: np.ndarray  # (3,) the command [X, Y, N] (N, N, Nm)
    forces: np.ndarray  # (h, 2) each thruster's setpoint [u_x, u_y] (N)


@dataclass
class GuidanceFrame:
    t_s: float
    mode: str
    station: str
    loads: np.ndarray  # (h,) |f| over the largest force of its region in f's direction
    angles_deg: np.ndarray  # (h,) the force's direction, paper convention (0 for no force)
    utilization: float  # |tau| over the largest thrust in tau's direction; NaN: not computed
    position_deviation_m: float
    heading_deviation_deg: float
    state: int  # 0 green, 1 amber, 2 red
    changed: list[Alarm] = field(default_factory=list)  # raised or cleared at this frame
    active: list[Alarm] = field(default_factory=list)
    consequence: ConsequenceReading | None = None  # the analysis's latest answer (None: none in this run)


class GuidanceCore:
    def __init__(self, vessel: Vessel, limits: OperationalLimits) -> None:
        self.base, self.limits = vessel, limits
        self.alarms = AlarmBoard()
        self.consequence_alarms = AlarmBoard()  # held as the analysis says; not in the limit state
        self.consequence: ConsequenceReading | None = None
        self._consequence_changed: list[Alarm] = []
        self._pieces = [t.regions for t in vessel.thrusters]
        self.set_in_use(vessel.thruster_names)

    def set_in_use(self, names: tuple[str, ...] | list[str]) -> None:
        """The thrusters the allocator may use now (the others count as failed)."""
        self._capability = ForceCapability(in_use_only(self.base, names))

    def take_consequence(self, reading: ConsequenceReading) -> None:
        """The analysis's answer: its alarms held from its stamp, and shown by the next frame."""
        board, t = self.consequence_alarms, reading.t_s
        self.consequence = reading
        self._consequence_changed += board.hold(
            t,
            "consequence_static",
            ALARM,
            reading.static_alarm,
            reading.static_margin,
            reading.static_alarm_margin,
            below=True,
        )
        self._consequence_changed += board.hold(
            t,
            "consequence_dynamic",
            WARNING,
            reading.dynamic_alarm,
            reading.dynamic_peak_position_m,
            self.limits.position_alarm_m,
        )

    @property
    def history(self) -> list[Alarm]:
        """Every alarm raised, the analysis's among them, by the time it was raised."""
        return sorted(self.alarms.history + self.consequence_alarms.history, key=lambda a: a.raised_s)

    def utilization(self, tau: np.ndarray) -> float:
        """|tau| against the capability in tau's direction: 1 / lambda*(tau) (capability LP)."""
        if not np.any(tau):
            return 0.0
        lam = self._capability.lam(np.asarray(tau, dtype=float))
        return min(1.0 / lam, UTILIZATION_CAP) if lam > 0.0 else UTILIZATION_CAP

    def frame(self, step: GuidanceInput, with_utilization: bool = True) -> GuidanceFrame:
        loads = np.array([load(p, f) for p, f in zip(self._pieces, step.forces, strict=True)])
        loads = np.minimum(loads, UTILIZATION_CAP)
        angles = np.array([direction_to_paper_angle(*f) if np.any(f) else 0.0 for f in step.forces])
        position = math.hypot(step.eta[0] - step.setpoint[0], step.eta[1] - step.setpoint[1])
        heading = math.degrees(wrap_angle(step.eta[2] - step.setpoint[2]))
        lim, board, t = self.limits, self.alarms, step.t_s
        changed = board.check(t, "position", position, lim.position_warning_m, lim.position_alarm_m)
        changed += board.check(t, "heading", abs(heading), lim.heading_warning_deg, lim.heading_alarm_deg)
        for name, value in zip(self.base.thruster_names, loads, strict=True):
            changed += board.check(t, f"thrust_load {name}", value, lim.thrust_load_warning, lim.thrust_load_alarm)
        utilization = self.utilization(step.tau) if with_utilization else math.nan
        changed += self._consequence_changed
        self._consequence_changed = []
        return GuidanceFrame(
            t,
            step.mode,
            step.station,
            loads,
            angles,
            utilization,
            position,
            heading,
            board.state(),
            changed,
            board.active + self.consequence_alarms.active,
            self.consequence,
        )
