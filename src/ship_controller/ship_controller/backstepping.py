"""The adaptive RBF-network backstepping law of paper section 2.3.

With eta = [x, y, psi] (NED), eta_dot = J(psi) nu and the reference eta_d:

    eta_tilde = eta - eta_d                     (heading wrapped to (-pi, pi])
    eta_c_dot = eta_d_dot - K_eta eta_tilde     eq. (10)
    e_c = eta_c_dot - eta_dot                   eq. (12)
    X = [eta_c_ddot, eta_c_dot]                 eq. (15) input, with
    eta_c_ddot = eta_d_ddot - K_eta (eta_dot - eta_d_dot)   (analytic derivative of (10))
    W_dot = Gamma (r e^T - K_omega W)           eq. (20)
    tau_eta = W^T r + K_c e                     eq. (16)
    tau = J(psi)^-1 tau_eta                     section 3

where e = e_c - zeta with the anti-windup state zeta (see ``anti_windup``);
without anti-windup, zeta = 0 and this is the paper's law exactly.
The weight law is integrated with the actual time step between measurements.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from marine_common.frames import body_to_earth, earth_to_body, wrap_angle
from ship_controller.anti_windup import AntiWindupState, box_limit
from ship_controller.rbf_network import RbfNetwork
from ship_controller.references import ReferenceSample


@dataclass
class LawOutput:
    """One step of a control law. Body-frame forces [X, Y, N] in N, N, Nm."""

    tau: np.ndarray  # command after the attainable-force box
    tau_raw: np.ndarray  # what the law asked for
    eta_error: np.ndarray  # eta - eta_d, heading wrapped [m, m, rad]
    e_c: np.ndarray  # eq. (12) [m/s, m/s, rad/s] (PID: the earth-frame rate error)
    eta_c_dot: np.ndarray  # eq. (10) (PID: eta_d_dot)
    eta_c_ddot: np.ndarray  # derivative of eq. (10) (PID: eta_d_ddot)
    f_hat: np.ndarray  # eq. (15) network output, earth frame (PID: zeros)
    anti_windup_state: np.ndarray  # zeta (PID: integrator state)
    weight_norm: float


@dataclass(frozen=True)
class BacksteppingGains:
    """Paper Table 1 and section 4.1 defaults."""

    k_eta: np.ndarray = (0.25, 0.25, 0.25)  # K_eta diagonal (1/s)
    k_c: np.ndarray = (15.0, 15.0, 15.0)  # K_c diagonal (N s/m, N s/m, Nm s)
    gamma: float = 1.0  # Gamma = gamma I_n
    k_omega: float = 0.02  # K_omega = k_omega I_n


class RbfnnBackstepping:
    """Paper eqs. (10), (12), (15), (16), (20) with optional anti-windup and force box."""

    law = "rbfnn"

    def __init__(
        self,
        network: RbfNetwork,
        gains: BacksteppingGains = BacksteppingGains(),
        anti_windup: AntiWindupState | None = None,
        force_limits: np.ndarray | None = None,
    ) -> None:
        self.network = network
        self.set_gains(gains)
        self.anti_windup = anti_windup
        self.force_limits = None if force_limits is None else np.asarray(force_limits, dtype=float)
        self._last_raw: np.ndarray | None = None
        self._last_psi = 0.0

    def set_gains(self, gains: BacksteppingGains) -> None:
        self.k_eta = np.asarray(gains.k_eta, dtype=float)
        self.k_c = np.asarray(gains.k_c, dtype=float)
        self.gamma, self.k_omega = float(gains.gamma), float(gains.k_omega)

    def reset(self) -> None:
        self.network.weights[:] = 0.0
        if self.anti_windup is not None:
            self.anti_windup.reset()
        self._last_raw = None

    def step(
        self,
        eta: np.ndarray,
        nu: np.ndarray,
        ref: ReferenceSample,
        dt: float,
        tau_attainable: np.ndarray | None,
    ) -> LawOutput:
        """One control step at the measured (eta, nu); ``dt`` (s) since the last step.

        ``tau_attainable``: the generalized force the thrusters produced for the
        previous command (body frame); None: only the force box is known.
        """
        psi = float(eta[2])
        if self.anti_windup is not None and self._last_raw is not None:
            applied = box_limit(self._last_raw, self.force_limits) if tau_attainable is None else tau_attainable
            self.anti_windup.update(dt, self._last_psi, applied - self._last_raw)
        zeta = self.anti_windup.zeta if self.anti_windup is not None else np.zeros(3)

        eta_dot = body_to_earth(psi, nu)  # eq. (4)
        eta_error = eta - ref.eta
        eta_error[2] = wrap_angle(eta_error[2])
        eta_c_dot = ref.eta_dot - self.k_eta * eta_error  # eq. (10)
        e_c = eta_c_dot - eta_dot  # eq. (12)
        eta_c_ddot = ref.eta_ddot - self.k_eta * (eta_dot - ref.eta_dot)
        error = e_c - zeta

        net = self.network
        r = net.basis(np.concatenate([eta_c_ddot, eta_c_dot]))  # eqs. (2), (15)
        if dt > 0.0:
            net.update(r, error, dt, self.gamma, self.k_omega)  # eq. (20)
        f_hat = net.output(r)  # eq. (15)
        tau_eta = f_hat + self.k_c * error  # eq. (16)
        tau_raw = earth_to_body(psi, tau_eta)  # tau = J^-1 tau_eta
        tau = box_limit(tau_raw, self.force_limits)
        self._last_raw, self._last_psi = tau_raw, psi
        return LawOutput(tau, tau_raw, eta_error, e_c, eta_c_dot, eta_c_ddot, f_hat, zeta.copy(), net.weight_norm)
