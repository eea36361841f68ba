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

import math
from dataclasses import dataclass

import numpy as np

from marine_common.frames import wrap_angle
from ship_controller.anti_windup import AntiWindupState, box_limit, limit_delta_tau
from ship_controller.config import ControllerConfig
from ship_controller.rbf_network import RbfNetwork
from ship_controller.references import ReferenceSample

Triple = tuple[float, float, float]
NONE_HELD = (False, False, False)  # no axis held by a pilot: the paper's law


def virtual_control(
    eta: np.ndarray, nu: np.ndarray, ref: ReferenceSample, k_eta: Triple
) -> tuple[float, Triple, Triple, Triple, Triple]:
    """(psi rad; eta_tilde, eta_c_dot, e_c, eta_c_ddot in the earth frame) at the measured (eta, nu)
    for the reference sample ``ref``, eqs. (4), (10), (12)."""
    # Scalar arithmetic for the 3-vectors (several times faster than small numpy operations).
    x, y, psi = (float(a) for a in eta)
    u, v, r_ = (float(a) for a in nu)
    c, s = math.cos(psi), math.sin(psi)
    xd, yd, psid = ref.eta_dot.tolist()
    xdd, ydd, psidd = ref.eta_ddot.tolist()
    ex, ey, epsi = x - float(ref.eta[0]), y - float(ref.eta[1]), wrap_angle(psi - float(ref.eta[2]))
    ke0, ke1, ke2 = k_eta
    # eta_dot = J(psi) nu, eq. (4)
    ed0, ed1, ed2 = c * u - s * v, s * u + c * v, r_
    # eta_c_dot = eta_d_dot - K_eta eta_tilde, eq. (10)
    cd0, cd1, cd2 = xd - ke0 * ex, yd - ke1 * ey, psid - ke2 * epsi
    # e_c = eta_c_dot - eta_dot, eq. (12)
    ec = (cd0 - ed0, cd1 - ed1, cd2 - ed2)
    # eta_c_ddot = eta_d_ddot - K_eta (eta_dot - eta_d_dot), the derivative of eq. (10)
    cdd = (xdd - ke0 * (ed0 - xd), ydd - ke1 * (ed1 - yd), psidd - ke2 * (ed2 - psid))
    return psi, (ex, ey, epsi), (cd0, cd1, cd2), ec, cdd


@dataclass
class LawOutput:
    """One step of a control law. Body-frame forces [X, Y, N] in N, N, Nm."""

    tau: np.ndarray  # command after the force box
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
    """The law's gains; defaults: ``ControllerConfig``'s (paper Table 1 and section 4.1)."""

    k_eta: np.ndarray = ControllerConfig.k_eta  # K_eta diagonal (1/s)
    k_c: np.ndarray = ControllerConfig.k_c  # K_c diagonal (N s/m, N s/m, Nm s)
    gamma: float = ControllerConfig.gamma  # Gamma = gamma I_n
    k_omega: float = ControllerConfig.k_omega  # K_omega = k_omega I_n


class RbfnnBackstepping:
    """Paper eqs. (10), (12), (15), (16), (20) with optional anti-windup and force box."""

    law = "rbfnn"

    def __init__(
        self,
        network: RbfNetwork,
        gains: BacksteppingGains = BacksteppingGains(),
        anti_windup_inertia: np.ndarray | None = None,
        force_limits: np.ndarray | None = None,
    ) -> None:
        """``anti_windup_inertia``: m_hat (3,) (kg, kg, kg m^2) of the anti-windup state; None: none."""
        self.network = network
        self.anti_windup: AntiWindupState | None = None
        self.set_gains(gains)
        self.set_anti_windup(anti_windup_inertia)
        self.force_limits = None if force_limits is None else np.asarray(force_limits, dtype=float)
        self._last_raw: np.ndarray | None = None
        self._last_psi = 0.0

    def set_gains(self, gains: BacksteppingGains) -> None:
        """New gains; the law owns K_c and hands it to its anti-windup state (zeta kept)."""
        self.k_eta = np.asarray(gains.k_eta, dtype=float)
        self.k_c = np.asarray(gains.k_c, dtype=float)
        self._k_eta = tuple(float(k) for k in self.k_eta)
        self._k_c = tuple(float(k) for k in self.k_c)
        self.gamma, self.k_omega = float(gains.gamma), float(gains.k_omega)
        if self.anti_windup is not None:
            self.anti_windup.retune(self.k_c, self.anti_windup.inertia)

    def set_anti_windup(self, inertia: np.ndarray | None) -> None:
        """Anti-windup on, with nominal inertia m_hat (3,) (kg, kg, kg m^2), or off (None); while it
        stays on, zeta carries on."""
        if inertia is None:
            self.anti_windup = None
        elif self.anti_windup is None:
            self.anti_windup = AntiWindupState(self.k_c, inertia)
        else:
            self.anti_windup.retune(self.k_c, inertia)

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
        limit_shortfall: np.ndarray | None,
        held: tuple[bool, bool, bool] = NONE_HELD,
    ) -> LawOutput:
        """One control step at the measured (eta, nu); ``dt`` (s) since the last step.

        ``limit_shortfall``: the allocator's limit-caused shortfall for the previous
        command (body frame, N, N, Nm; zero when no thrust limit bound); None: not
        known, only the force box counts. See ``anti_windup.limit_delta_tau``.
        ``held``: the earth axes [x, y, psi] a pilot commands (``modes.py``): their network
        weights and zeta stay as they are, since the command sent on them is not the law's.
        """
        if self.anti_windup is not None and self._last_raw is not None:
            delta = limit_delta_tau(self._last_raw, self.force_limits, limit_shortfall)
            before = self.anti_windup.zeta
            after = self.anti_windup.update(dt, self._last_psi, delta)
            if any(held):
                self.anti_windup.zeta = tuple(b if h else a for a, b, h in zip(after, before, held, strict=True))
        z0, z1, z2 = self.anti_windup.zeta if self.anti_windup is not None else (0.0, 0.0, 0.0)
        psi, (ex, ey, epsi), (cd0, cd1, cd2), (ec0, ec1, ec2), (cdd0, cdd1, cdd2) = virtual_control(
            eta, nu, ref, self._k_eta
        )
        c, s = math.cos(psi), math.sin(psi)
        error = np.array((ec0 - z0, ec1 - z1, ec2 - z2))

        net = self.network
        basis = net.basis(np.array((cdd0, cdd1, cdd2, cd0, cd1, cd2)))  # eqs. (2), (15): X = [eta_c_ddot, eta_c_dot]
        if dt > 0.0:
            net.update(basis, error, dt, self.gamma, self.k_omega, held)  # eq. (20)
        f_hat = net.output(basis)  # eq. (15)
        kc0, kc1, kc2 = self._k_c
        # tau_eta = W^T r + K_c e, eq. (16); tau = J^-1 tau_eta = J^T tau_eta
        t0, t1, t2 = f_hat[0] + kc0 * error[0], f_hat[1] + kc1 * error[1], f_hat[2] + kc2 * error[2]
        tau_raw = (c * t0 + s * t1, -s * t0 + c * t1, float(t2))
        self._last_raw, self._last_psi = tau_raw, psi
        return LawOutput(
            np.array(box_limit(tau_raw, self.force_limits)),
            np.array(tau_raw),
            np.array((ex, ey, epsi)),
            np.array((ec0, ec1, ec2)),
            np.array((cd0, cd1, cd2)),
            np.array((cdd0, cdd1, cdd2)),
            f_hat,
            np.array((z0, z1, z2)),
            net.weight_norm,
        )
