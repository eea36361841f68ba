"""Baseline: a DP-style nonlinear PID in the body frame with anti-windup.

    e = J(psi)^T (eta - eta_d)          (heading wrapped), body frame
    nu_tilde = nu - J(psi)^T eta_d_dot
    tau = -K_p e - K_d nu_tilde - K_i z,   z_dot = e

(Fossen's nonlinear PID for dynamic positioning). Anti-windup by conditional
integration: a degree of freedom whose command the limits cut (the box or the
allocator's limit-caused shortfall, ``anti_windup.limit_delta_tau``) stops
integrating while its error would drive it further into the limit.
"""

from __future__ import annotations

import numpy as np

from marine_common.frames import body_to_earth, earth_to_body, wrap_angle
from ship_controller.anti_windup import box_limit, limit_delta_tau
from ship_controller.backstepping import NONE_HELD, LawOutput
from ship_controller.config import ControllerConfig
from ship_controller.references import ReferenceSample

# A DOF counts as limited when the limits take more than this (N, Nm) of its command.
_LIMITED = 1e-6


class NonlinearPid:
    law = "pid"

    def __init__(
        self,
        kp: np.ndarray,
        ki: np.ndarray,
        kd: np.ndarray,
        anti_windup: bool = ControllerConfig.anti_windup,
        force_limits: np.ndarray | None = None,
    ) -> None:
        self.set_gains(kp, ki, kd)
        self.anti_windup = anti_windup
        self.force_limits = None if force_limits is None else np.asarray(force_limits, dtype=float)
        self.integral = np.zeros(3)
        self._last_raw: np.ndarray | None = None

    def set_gains(self, kp: np.ndarray, ki: np.ndarray, kd: np.ndarray) -> None:
        self.kp, self.ki, self.kd = (np.asarray(k, dtype=float) for k in (kp, ki, kd))

    def reset(self) -> None:
        self.integral = np.zeros(3)
        self._last_raw = None

    def step(
        self,
        eta: np.ndarray,
        nu: np.ndarray,
        ref: ReferenceSample,
        dt: float,
        limit_shortfall: np.ndarray | None,
        held: tuple[bool, bool, bool] = NONE_HELD,
    ) -> LawOutput:
        """One step; ``held``: the axes a pilot commands keep their integrator (``modes.py``)."""
        psi = float(eta[2])
        eta_error = eta - ref.eta
        eta_error[2] = wrap_angle(eta_error[2])
        e_body = earth_to_body(psi, eta_error)
        nu_tilde = nu - earth_to_body(psi, ref.eta_dot)
        if dt > 0.0:
            grow = dt * e_body
            if self.anti_windup and self._last_raw is not None:
                delta = limit_delta_tau(self._last_raw, self.force_limits, limit_shortfall)
                limited = np.abs(delta) > _LIMITED
                # Integrating e pushes the command toward -sign(e) * ki; freeze when that is into the limit.
                pushing = np.sign(-self.ki * e_body) == np.sign(self._last_raw)
                grow = np.where(limited & pushing, 0.0, grow)
            if any(held):
                grow = np.where(held, 0.0, grow)
            self.integral += grow
        tau_raw = -self.kp * e_body - self.kd * nu_tilde - self.ki * self.integral
        tau = np.array(box_limit(tau_raw, self.force_limits))
        self._last_raw = tau_raw
        rate_error = body_to_earth(psi, nu) - ref.eta_dot
        return LawOutput(
            tau, tau_raw, eta_error, rate_error, ref.eta_dot, ref.eta_ddot, np.zeros(3), self.integral.copy(), 0.0
        )
