"""Reference plus control law plus timing: one controller step per measurement.

``build_reference`` and ``build_law`` make the parts from the node's
parameter values (a plain dict), so the same configuration builds the same
controller in tests, scripts and the node.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ship_controller.anti_windup import AntiWindupState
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


# Every parameter of the controller with its default (paper Table 1 and section 4.1 where the
# paper gives one); the node declares these, scripts and tests build controllers from them.
DEFAULT_PARAMETERS: dict[str, Any] = {
    "law": "rbfnn",
    "reference": "ellipse",
    "ellipse_semi_axes": [3.0, 2.0],
    "ellipse_rate": 0.1,
    "ellipse_center": [0.0, 0.0],
    "station_target": [0.0, 0.0, 0.0],
    "station_omega": 0.2,
    "waypoints": [2.0, 0.0, 0.0, 2.0, 2.0, 1.5708, 0.0, 2.0, 3.1416, 0.0, 0.0, -1.5708],
    "waypoint_transit": 30.0,
    "waypoint_hold": 10.0,
    "hidden_nodes": 1000,
    "sigma": 5.0,
    "seed": 0,
    "input_scale": [1.0] * 6,
    "k_eta": [0.25, 0.25, 0.25],
    "k_c": [15.0, 15.0, 15.0],
    "gamma": 1.0,
    "k_omega": 0.02,
    "anti_windup": True,
    "anti_windup_inertia": [25.0, 25.0, 2.8],
    "force_limits_enabled": True,
    "force_limits": [16.0, 15.0, 8.0],
    "pid_kp": [10.0, 10.0, 3.0],
    "pid_ki": [1.0, 1.0, 0.3],
    "pid_kd": [30.0, 30.0, 5.0],
    "allocation_wait_timeout": 0.5,
}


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


def force_limits(p: dict[str, Any]) -> np.ndarray | None:
    return np.array(p["force_limits"]) if p["force_limits_enabled"] else None


def build_law(p: dict[str, Any], network: RbfNetwork | None = None) -> RbfnnBackstepping | NonlinearPid:
    if p["law"] == "rbfnn":
        gains = BacksteppingGains(np.array(p["k_eta"]), np.array(p["k_c"]), p["gamma"], p["k_omega"])
        aw = AntiWindupState(gains.k_c, np.array(p["anti_windup_inertia"])) if p["anti_windup"] else None
        return RbfnnBackstepping(network or build_network(p), gains, aw, force_limits(p))
    if p["law"] == "pid":
        return NonlinearPid(
            np.array(p["pid_kp"]), np.array(p["pid_ki"]), np.array(p["pid_kd"]), p["anti_windup"], force_limits(p)
        )
    raise ValueError(f"unknown law {p['law']!r} ({', '.join(LAWS)})")


def update_law(law: RbfnnBackstepping | NonlinearPid, p: dict[str, Any]) -> None:
    """Apply gain and limit changes in place (weights and integrator kept)."""
    law.force_limits = force_limits(p)
    if isinstance(law, RbfnnBackstepping):
        law.set_gains(BacksteppingGains(np.array(p["k_eta"]), np.array(p["k_c"]), p["gamma"], p["k_omega"]))
        if p["anti_windup"]:
            zeta = law.anti_windup.zeta if law.anti_windup is not None else (0.0, 0.0, 0.0)
            law.anti_windup = AntiWindupState(law.k_c, np.array(p["anti_windup_inertia"]))
            law.anti_windup.zeta = zeta
        else:
            law.anti_windup = None
    else:
        law.set_gains(np.array(p["pid_kp"]), np.array(p["pid_ki"]), np.array(p["pid_kd"]))
        law.anti_windup = p["anti_windup"]


class ShipController:
    """Samples the reference at each measurement time and runs the law with the actual dt."""

    def __init__(self, law: RbfnnBackstepping | NonlinearPid, reference: Reference) -> None:
        self.law = law
        self.reference = reference
        self._t_last: float | None = None

    def replace_parts(self, law: RbfnnBackstepping | NonlinearPid, reference: Reference) -> None:
        """Swap the law and the reference (a run-time reconfiguration); the step timing carries on."""
        self.law, self.reference = law, reference

    def step(self, t: float, eta: np.ndarray, nu: np.ndarray, tau_attainable: np.ndarray | None) -> ControllerStep:
        """One step at sim time t (s) with eta (NED), nu (body); t must not go backwards."""
        if self.reference.needs_start:
            self.reference.start(t, eta)
        dt = 0.0 if self._t_last is None else t - self._t_last
        if dt < 0.0:
            raise ValueError(f"time went backwards ({self._t_last} -> {t})")
        self._t_last = t
        sample = self.reference.sample(t)
        return ControllerStep(t, sample, self.law.step(eta, nu, sample, dt, tau_attainable))
