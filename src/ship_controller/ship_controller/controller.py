"""Reference plus control law plus timing: one controller step per measurement.

``build_reference`` and ``build_law`` make the parts from the node's
parameter values (a plain dict), so the same configuration builds the same
controller in tests, scripts and the node.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from marine_common.tracking_windows import TrackingWindows
from ship_controller.backstepping import BacksteppingGains, LawOutput, RbfnnBackstepping
from ship_controller.pid import NonlinearPid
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

# Parameter names that rebuild the network (and reset its weights) when changed.
NETWORK_KEYS = ("hidden_nodes", "sigma", "seed", "input_scale")
REFERENCE_KEYS = (
    "reference",
    "ellipse_semi_axes",
    "ellipse_rate",
    "ellipse_center",
    "station_target",
    "station_omega",
    "waypoints",
    "waypoint_transit",
    "waypoint_hold",
)


@dataclass
class ControllerStep:
    t: float
    reference: ReferenceSample
    output: LawOutput


def build_reference(p: dict[str, Any]) -> Reference:
    kind = p["reference"]
    if kind == "ellipse":
        a_x, a_y = p["ellipse_semi_axes"]
        return EllipseReference(a_x, a_y, p["ellipse_rate"], tuple(p["ellipse_center"]))
    if kind == "station_keeping":
        return StationKeepingReference(np.array(p["station_target"]), p["station_omega"])
    if kind == "waypoints":
        flat = list(p["waypoints"])
        if len(flat) % 3:
            raise ValueError("waypoints: expected [x, y, psi] triples (a multiple of 3 values)")
        return WaypointReference(np.array(flat).reshape(-1, 3), p["waypoint_transit"], p["waypoint_hold"])
    raise ValueError(f"unknown reference {kind!r} ({', '.join(REFERENCES)})")


def build_network(p: dict[str, Any]) -> RbfNetwork:
    return RbfNetwork(p["hidden_nodes"], np.array(p["input_scale"]), 3, p["sigma"], p["seed"])


def gains_of(p: dict[str, Any]) -> BacksteppingGains:
    return BacksteppingGains(np.array(p["k_eta"]), np.array(p["k_c"]), p["gamma"], p["k_omega"])


def anti_windup_inertia(p: dict[str, Any]) -> np.ndarray | None:
    return np.array(p["anti_windup_inertia"]) if p["anti_windup"] else None


def force_limits(p: dict[str, Any]) -> np.ndarray | None:
    return np.array(p["force_limits"]) if p["force_limits_enabled"] else None


def check_parameters(p: dict[str, Any]) -> None:
    """Refuse combinations that cannot work (ValueError with the reason)."""
    if p["force_limits_enabled"] and not p["anti_windup"]:
        raise ValueError(
            "force_limits_enabled true needs anti_windup true: the force box would cut the command without "
            "the law knowing (on the paper ellipse a bang-bang limit cycle of about 0.4 m); set anti_windup "
            "true, or force_limits_enabled false as well"
        )


def build_law(p: dict[str, Any], network: RbfNetwork | None = None) -> RbfnnBackstepping | NonlinearPid:
    check_parameters(p)
    if p["law"] == "rbfnn":
        return RbfnnBackstepping(network or build_network(p), gains_of(p), anti_windup_inertia(p), force_limits(p))
    if p["law"] == "pid":
        return NonlinearPid(
            np.array(p["pid_kp"]), np.array(p["pid_ki"]), np.array(p["pid_kd"]), p["anti_windup"], force_limits(p)
        )
    raise ValueError(f"unknown law {p['law']!r} ({', '.join(LAWS)})")


def update_law(law: RbfnnBackstepping | NonlinearPid, p: dict[str, Any]) -> None:
    """Apply gain and limit changes in place (weights and integrator kept)."""
    law.force_limits = force_limits(p)
    if isinstance(law, RbfnnBackstepping):
        law.set_gains(gains_of(p))
        law.set_anti_windup(anti_windup_inertia(p))
    else:
        law.set_gains(np.array(p["pid_kp"]), np.array(p["pid_ki"]), np.array(p["pid_kd"]))
        law.anti_windup = p["anti_windup"]


class ShipController:
    """Samples the reference at each measurement time and runs the law with the actual dt."""

    def __init__(self, law: RbfnnBackstepping | NonlinearPid, reference: Reference) -> None:
        self.law = law
        self.reference = reference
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
        output = self.law.step(eta, nu, sample, dt, limit_shortfall)
        e = output.eta_error
        self.tracking.add(t, math.hypot(e[0], e[1]), float(e[2]))
        return ControllerStep(t, sample, output)
