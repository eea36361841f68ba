"""Reference plus control law plus timing: one controller step per measurement.

``build_reference`` and ``build_law`` make the parts from the controller's
config (``ControllerConfig``), so the same configuration builds the same
controller in tests, scripts and the node.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_common.configs import fields_of_part
from marine_common.tracking_windows import TrackingWindows
from ship_controller.backstepping import BacksteppingGains, LawOutput, RbfnnBackstepping
from ship_controller.config import ControllerConfig
from ship_controller.modes import MODES, PilotModes
from ship_controller.pid import NonlinearPid
from ship_controller.pilot_events import parse_pilot_events
from ship_controller.rbf_network import RbfNetwork
from ship_controller.references import (
    EllipseReference,
    Reference,
    ReferenceSample,
    StationKeepingReference,
    WaypointReference,
)

REFERENCES = ("ellipse", "station_keeping", "waypoints")
LAWS = ("rbfnn", "pid")

# The fields whose change rebuilds the network (its weights reset) or the reference: tagged in the config.
NETWORK_KEYS = fields_of_part(ControllerConfig, "network")
REFERENCE_KEYS = fields_of_part(ControllerConfig, "reference")


@dataclass
class ControllerStep:
    t: float
    reference: ReferenceSample
    output: LawOutput


def build_reference(c: ControllerConfig) -> Reference:
    if c.reference == "ellipse":
        a_x, a_y = c.ellipse_semi_axes
        return EllipseReference(a_x, a_y, c.ellipse_rate, tuple(c.ellipse_center))
    if c.reference == "station_keeping":
        return StationKeepingReference(np.array(c.station_target), c.station_omega)
    if c.reference == "waypoints":
        flat = list(c.waypoints)
        if len(flat) % 3:
            raise ValueError("waypoints: expected [x, y, psi] triples (a multiple of 3 values)")
        return WaypointReference(np.array(flat).reshape(-1, 3), c.waypoint_transit, c.waypoint_hold)
    raise ValueError(f"unknown reference {c.reference!r} ({', '.join(REFERENCES)})")


def build_network(c: ControllerConfig) -> RbfNetwork:
    return RbfNetwork(c.hidden_nodes, np.array(c.input_scale), 3, c.sigma, c.seed)


def gains_of(c: ControllerConfig) -> BacksteppingGains:
    return BacksteppingGains(np.array(c.k_eta), np.array(c.k_c), c.gamma, c.k_omega)


def anti_windup_inertia(c: ControllerConfig) -> np.ndarray | None:
    return np.array(c.anti_windup_inertia) if c.anti_windup else None


def force_limits(c: ControllerConfig) -> np.ndarray | None:
    return np.array(c.force_limits) if c.force_limits_enabled else None


def check_config(c: ControllerConfig) -> None:
    """Refuse combinations that cannot work (ValueError with the reason)."""
    parse_pilot_events(c.pilot_events, MODES)
    if c.force_limits_enabled and not c.anti_windup:
        raise ValueError(
            "force_limits_enabled true needs anti_windup true: the force box would cut the command without "
            "the law knowing (on the paper ellipse a bang-bang limit cycle of about 0.4 m); set anti_windup "
            "true, or force_limits_enabled false as well"
        )


def build_law(c: ControllerConfig, network: RbfNetwork | None = None) -> RbfnnBackstepping | NonlinearPid:
    check_config(c)
    if c.law == "rbfnn":
        return RbfnnBackstepping(network or build_network(c), gains_of(c), anti_windup_inertia(c), force_limits(c))
    if c.law == "pid":
        return NonlinearPid(np.array(c.pid_kp), np.array(c.pid_ki), np.array(c.pid_kd), c.anti_windup, force_limits(c))
    raise ValueError(f"unknown law {c.law!r} ({', '.join(LAWS)})")


def update_law(law: RbfnnBackstepping | NonlinearPid, c: ControllerConfig) -> None:
    """Apply gain and limit changes in place (weights and integrator kept)."""
    law.force_limits = force_limits(c)
    if isinstance(law, RbfnnBackstepping):
        law.set_gains(gains_of(c))
        law.set_anti_windup(anti_windup_inertia(c))
    else:
        law.set_gains(np.array(c.pid_kp), np.array(c.pid_ki), np.array(c.pid_kd))
        law.anti_windup = c.anti_windup


def build_controller(c: ControllerConfig) -> ShipController:
    """The controller of a config: its law (with a new network for rbfnn) and its reference."""
    return ShipController(build_law(c), build_reference(c))


class ShipController:
    """Samples the reference at each measurement time and runs the law with the actual dt."""

    def __init__(
        self, law: RbfnnBackstepping | NonlinearPid, reference: Reference, modes: PilotModes | None = None
    ) -> None:
        """``modes``: the pilot's modes (``modes.py``); None: the scenario's reference only."""
        self.law = law
        self.reference = reference
        self.modes = modes
        self._t_last: float | None = None
        self.tracking = TrackingWindows()  # the error of every step, for a stopped run's report

    def replace_parts(self, law: RbfnnBackstepping | NonlinearPid, reference: Reference) -> None:
        """Swap the law and the reference (a run-time reconfiguration); the step timing carries on."""
        self.law, self.reference = law, reference

    def path_ahead(self, t: float, horizon_s: float, points: int = 120) -> np.ndarray:
        """The reference poses eta_d (points, 3) [m, m, rad] from t over ``horizon_s`` seconds (after the
        first step: a station-keeping reference starts there)."""
        return np.array([self.reference.sample(t + k * horizon_s / (points - 1)).eta for k in range(points)])

    def step(self, t: float, eta: np.ndarray, nu: np.ndarray, limit_shortfall: np.ndarray | None) -> ControllerStep:
        """One step at sim time t (s) with eta (NED), nu (body); t must not go backwards.

        ``limit_shortfall``: the allocator's limit-caused shortfall (3,) for the previous command, or None.
        """
        if self.reference.needs_start:
            self.reference.start(t, eta)
        dt = 0.0 if self._t_last is None else t - self._t_last
        if dt < 0.0:
            raise ValueError(f"time went backwards ({self._t_last} -> {t})")
        self._t_last = t
        sample = self.reference.sample(t)
        if self.modes is None:
            output = self.law.step(eta, nu, sample, dt, limit_shortfall)
        else:
            sample, held = self.modes.reference(t, dt, eta, nu, sample)
            output = self.law.step(eta, nu, sample, dt, limit_shortfall, held)
            output.tau = self.modes.command(t, dt, output.tau)
        e = output.eta_error
        self.tracking.add(t, math.hypot(e[0], e[1]), float(e[2]))
        return ControllerStep(t, sample, output)
