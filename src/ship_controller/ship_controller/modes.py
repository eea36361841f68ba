"""The controller's modes: who commands which axis, and what reference the law tracks.

* ``auto_track``: the scenario's reference (the paper's behaviour), the default.
  After another mode it is rejoined without a jump (``rejoin.py``).
* ``auto_position`` (DP): holds the pose of the switch; the pilot's command
  jogs the setpoint at ``jog_speed_m_s`` and ``jog_yaw_rate_deg_s`` per full
  deflection, body frame (``setpoint_model.py``).
* ``auto_heading``: the pilot commands surge and sway force; the law holds
  the heading of the switch.
* ``joystick``: the pilot commands surge, sway and yaw force.

A force command c in [-1, 1] asks for c times the largest pure force (moment)
of that axis as the vessel is now, forward or backward (the allocator's
/allocation_capacity, ``force_capability.axis_limits``).

What the law does on an axis the pilot holds: it still runs, on a reference
that follows the ship there (the measured pose and rate, no acceleration), so
its error there is zero; that axis's network weights and anti-windup state
are held as they are (``held``): the network neither learns nor forgets what
it knew of that axis, and uses it again when the law takes the axis back.

A switch is asked for between steps and takes effect at the next step, with
that step's pose; the command then goes through ``bumpless.SwitchTransfer``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_common.frames import body_to_earth
from ship_controller.backstepping import NONE_HELD
from ship_controller.bumpless import SwitchTransfer
from ship_controller.config import ControllerConfig
from ship_controller.pilot_input import PilotInput
from ship_controller.references import ReferenceSample
from ship_controller.rejoin import Rejoin
from ship_controller.setpoint_model import PositionSetpoint, SetpointLimits

AUTO_TRACK, AUTO_POSITION, AUTO_HEADING, JOYSTICK = "auto_track", "auto_position", "auto_heading", "joystick"
MODES = (AUTO_TRACK, AUTO_POSITION, AUTO_HEADING, JOYSTICK)
# The earth axes [x, y, psi] the pilot's force holds in each mode (x and y go together: body surge and
# sway turn into both).
HELD = {
    AUTO_TRACK: NONE_HELD,
    AUTO_POSITION: NONE_HELD,
    AUTO_HEADING: (True, True, False),
    JOYSTICK: (True, True, True),
}
NEEDS_AXIS_FORCES = (AUTO_HEADING, JOYSTICK)
ZERO3 = np.zeros(3)


@dataclass(frozen=True)
class AxisForces:
    """The largest pure force of each axis, forward and backward (N, N, Nm; ``smallest`` <= 0)."""

    largest: np.ndarray  # (3,)
    smallest: np.ndarray  # (3,)

    def of(self, fraction: np.ndarray) -> np.ndarray:
        """The force (3,) of a command in [-1, 1] per axis."""
        return np.where(fraction >= 0.0, fraction * self.largest, -fraction * self.smallest)


def setpoint_limits(c: ControllerConfig) -> SetpointLimits:
    return SetpointLimits(
        c.position_ref_omega,
        c.position_ref_speed_m_s,
        math.radians(c.position_ref_yaw_rate_deg_s),
        c.position_ref_accel_m_s2,
        math.radians(c.position_ref_yaw_accel_deg_s2),
    )


class ModeRequestError(ValueError):
    """A mode that cannot be taken now; the message is the reason."""


class PilotModes:
    def __init__(self, config: ControllerConfig) -> None:
        self.mode = AUTO_TRACK
        self.station = ""  # who commands: "" the scenario (auto_track at start), else a station's name
        self.pilot = PilotInput(config.pilot_timeout_s, config.pilot_ramp_per_s, config.pilot_max_rate_hz)
        self.transfer = SwitchTransfer(config.switch_window_s, np.array(config.switch_growth))
        self.axis_forces: AxisForces | None = None
        self._pending: str | None = None
        self._position: PositionSetpoint | None = None
        self._heading = 0.0
        self._rejoin: Rejoin | None = None
        self.apply(config)

    def apply(self, config: ControllerConfig) -> None:
        """New parameters; a setpoint in use keeps its state."""
        self.config = config
        self.pilot.timeout_s, self.pilot.ramp_per_s = config.pilot_timeout_s, config.pilot_ramp_per_s
        self.pilot.min_interval_s = 1.0 / config.pilot_max_rate_hz
        self.transfer.window_s, self.transfer.growth = config.switch_window_s, np.array(config.switch_growth)
        if self._position is not None:
            self._position.limits = setpoint_limits(config)

    def request(self, mode: str, station: str, have_pose: bool) -> str:
        """Take ``mode`` at the next step, commanded by ``station``; returns what the log says.
        Raises ModeRequestError with the reason (nothing changes)."""
        if mode not in MODES:
            raise ModeRequestError(f"unknown mode {mode!r} ({', '.join(MODES)})")
        if not have_pose:
            raise ModeRequestError(f"{mode}: no odometry yet, so no pose to start from")
        if mode in NEEDS_AXIS_FORCES and self.axis_forces is None:
            raise ModeRequestError(f"{mode}: the vessel's largest axis forces are not known yet (/allocation_capacity)")
        self._pending = mode
        self.station = station
        self.pilot.centre()  # the stick means another thing in the new mode: a command after this one counts
        return f"mode {mode} requested by {station or 'the scenario'}"

    def _switch(self, t: float, eta: np.ndarray, eta_dot: np.ndarray, track: ReferenceSample) -> None:
        mode, self._pending = self._pending, None
        if mode == self.mode:
            return
        self.mode = mode
        self.transfer.switch()
        self._position = PositionSetpoint(eta, eta_dot, setpoint_limits(self.config)) if mode == AUTO_POSITION else None
        self._heading = float(eta[2])
        self._rejoin = Rejoin(t, eta, eta_dot, track, self.config.rejoin_omega) if mode == AUTO_TRACK else None

    def reference(
        self, t: float, dt: float, eta: np.ndarray, nu: np.ndarray, track: ReferenceSample
    ) -> tuple[ReferenceSample, tuple[bool, bool, bool]]:
        """The reference the law tracks at ``t`` and the axes the pilot holds; ``track`` is the
        scenario's reference there."""
        if self._pending is None and self.mode == AUTO_TRACK and self._rejoin is None:
            return track, NONE_HELD  # the paper's path, untouched
        eta_dot = body_to_earth(float(eta[2]), nu)
        if self._pending is not None:
            self._switch(t, eta, eta_dot, track)
        used = self.pilot.step(t, dt)
        held = HELD[self.mode]
        if self.mode == AUTO_TRACK:
            if self._rejoin is None:
                return track, held
            sample = self._rejoin.apply(t, track)
            if self._rejoin.done(t):
                self._rejoin = None
            return sample, held
        if self.mode == AUTO_POSITION:
            jog = used * np.array(
                [self.config.jog_speed_m_s, self.config.jog_speed_m_s, math.radians(self.config.jog_yaw_rate_deg_s)]
            )
            return self._position.step(jog, dt), held
        follow = ReferenceSample(np.array(eta, dtype=float), eta_dot, ZERO3.copy())
        if self.mode == AUTO_HEADING:
            follow.eta[2], follow.eta_dot[2] = self._heading, 0.0
        return follow, held

    def command(self, t: float, dt: float, law_tau: np.ndarray) -> np.ndarray:
        """The command to send (3,) body frame (N, N, Nm): the law's, with the pilot's force on the
        held axes, through the switch transfer."""
        tau = law_tau
        held = HELD[self.mode]
        if any(held) and self.axis_forces is not None:
            tau = np.where(held, self.axis_forces.of(self.pilot.used), law_tau)
        return self.transfer.step(t, dt, tau)

    @property
    def pending_or_mode(self) -> str:
        """The mode asked for the next step, else the one in force."""
        return self._pending or self.mode

    @property
    def setpoint(self) -> np.ndarray | None:
        """auto_position's setpoint (3,) [m, m, rad], else None."""
        return None if self._position is None else self._position.setpoint.copy()
