"""3-DOF hull dynamics, paper eqs. (3)-(5) with the section 4.1 matrices.

    M nu_dot + C(nu) nu + D(nu) nu + Delta = tau      (eq. 3, body frame FRD)
    eta_dot = J(psi) nu                               (eqs. 4-5, earth frame NED)

In an ocean current of earth-frame velocity v_c the Coriolis and damping
terms act on the velocity relative to the water, nu_r = nu - nu_c with
nu_c = J(psi)^T [v_c, 0] (Fossen's standard form, Handbook of Marine Craft
Hydrodynamics and Motion Control, 2011, section 10.3):
M nu_dot + C(nu_r) nu_r + D(nu_r) nu_r + Delta = tau. The inertia term stays
on nu: the model has one M, not its rigid-body and added-mass parts, so the
current's slow change in the body frame as the ship turns is neglected.
In still water nu_r = nu exactly and the paper's eq. (3) is unchanged.

State s = [x, y, psi, u, v, r] (m, m, rad, m/s, m/s, rad/s); tau and Delta
= [X, Y, N] (N, N, Nm). Written with scalars: for 3-vectors plain floats are
several times faster than small numpy operations, and the plant evaluates
this four times per RK4 step.
"""

from __future__ import annotations

import math

import numpy as np

from marine_common.frames import earth_to_body
from marine_common.vessel import RigidBody


class HullModel:
    """M, C(nu), D(nu) of one vessel and the state derivative of eqs. (3)-(4)."""

    def __init__(self, rigid_body: RigidBody) -> None:
        m = rigid_body.mass_matrix
        self.mass_matrix = m.copy()
        self._m11, self._m22, self._m23 = float(m[0, 0]), float(m[1, 1]), float(m[1, 2])
        self._m_inv = tuple(tuple(float(x) for x in row) for row in np.linalg.inv(m))
        self._d11 = tuple(float(x) for x in rigid_body.d11)
        self._d22 = tuple(float(x) for x in rigid_body.d22)
        self._d23 = tuple(float(x) for x in rigid_body.d23)
        self._d32 = tuple(float(x) for x in rigid_body.d32)
        self._d33 = tuple(float(x) for x in rigid_body.d33)

    def coriolis(self, nu: np.ndarray) -> np.ndarray:
        """C(nu) of section 4.1, shape (3, 3)."""
        u, v, r = (float(x) for x in nu)
        a = self._m22 * v + self._m23 * r
        b = self._m11 * u
        return np.array([[0.0, 0.0, -a], [0.0, 0.0, b], [a, -b, 0.0]])

    def damping(self, nu: np.ndarray) -> np.ndarray:
        """D(nu) of section 4.1, shape (3, 3)."""
        d11, d22, d23, d32, d33 = self._damping_terms(float(nu[0]), float(nu[1]), float(nu[2]))
        return np.array([[d11, 0.0, 0.0], [0.0, d22, d23], [0.0, d32, d33]])

    def _damping_terms(self, u: float, v: float, r: float) -> tuple[float, float, float, float, float]:
        au, av, ar = abs(u), abs(v), abs(r)
        c = self._d11
        d11 = c[0] + c[1] * au + c[2] * u * u
        c = self._d22
        d22 = c[0] + c[1] * av + c[2] * ar
        c = self._d23
        d23 = c[0] + c[1] * av + c[2] * ar
        c = self._d32
        d32 = c[0] + c[1] * av + c[2] * ar
        c = self._d33
        d33 = c[0] + c[1] * av + c[2] * ar
        return d11, d22, d23, d32, d33

    def acceleration(self, nu: np.ndarray, tau: np.ndarray, delta: np.ndarray) -> np.ndarray:
        """nu_dot = M^-1 (tau - Delta - C(nu) nu - D(nu) nu), eq. (3); shape (3,)."""
        u, v, r = float(nu[0]), float(nu[1]), float(nu[2])
        return np.array(self._nu_dot(u, v, r, tau, delta))

    def _nu_dot(self, u: float, v: float, r: float, tau, delta) -> tuple[float, float, float]:
        """nu_dot of eq. (3); (u, v, r) relative to the water (nu_r, the same as nu in still water)."""
        d11, d22, d23, d32, d33 = self._damping_terms(u, v, r)
        a = self._m22 * v + self._m23 * r
        b = self._m11 * u
        # rhs = tau - Delta - C(nu_r) nu_r - D(nu_r) nu_r
        f0 = tau[0] - delta[0] + a * r - d11 * u
        f1 = tau[1] - delta[1] - b * r - d22 * v - d23 * r
        f2 = tau[2] - delta[2] - a * u + b * v - d32 * v - d33 * r
        mi = self._m_inv
        return (
            mi[0][0] * f0 + mi[0][1] * f1 + mi[0][2] * f2,
            mi[1][0] * f0 + mi[1][1] * f1 + mi[1][2] * f2,
            mi[2][0] * f0 + mi[2][1] * f1 + mi[2][2] * f2,
        )

    def derivative(
        self, state: np.ndarray, tau: np.ndarray, delta: np.ndarray, current_ned: tuple[float, float] = (0.0, 0.0)
    ) -> np.ndarray:
        """[J(psi) nu, nu_dot] for s = [eta, nu] (eqs. (3)-(4)) in a current of earth-frame velocity
        ``current_ned`` (north, east) m/s; shape (6,)."""
        return np.array(self.derivative_values(state, tau, delta, current_ned))

    def derivative_values(
        self, state, tau, delta, current_ned: tuple[float, float] = (0.0, 0.0)
    ) -> tuple[float, float, float, float, float, float]:
        """:meth:`derivative` as six floats, for a state of six floats (the plant's RK4 step)."""
        psi, u, v, r = float(state[2]), float(state[3]), float(state[4]), float(state[5])
        c, s = math.cos(psi), math.sin(psi)
        cn, ce = current_ned
        # nu_r = nu - J(psi)^T [v_c, 0]: exactly nu when the water is still.
        du, dv, dr = self._nu_dot(u - (c * cn + s * ce), v - (c * ce - s * cn), r, tau, delta)
        return (c * u - s * v, s * u + c * v, r, du, dv, dr)

    def current_force(self, psi: float, nu: np.ndarray, current_ned: tuple[float, float]) -> np.ndarray:
        """The current as an added body-frame disturbance (N, N, Nm), shape (3,):

            Delta_c = C(nu_r) nu_r + D(nu_r) nu_r - C(nu) nu - D(nu) nu

        so that eq. (3) in a current reads M nu_dot + C(nu) nu + D(nu) nu + Delta + Delta_c = tau:
        what the controller's network must take up beside Delta. For analysis and tests only.
        """
        nu = np.asarray(nu, dtype=float)
        nu_r = nu - earth_to_body(psi, (current_ned[0], current_ned[1], 0.0))
        return (self.coriolis(nu_r) + self.damping(nu_r)) @ nu_r - (self.coriolis(nu) + self.damping(nu)) @ nu

    def kinetic_energy(self, nu: np.ndarray) -> float:
        """0.5 nu^T M nu (J)."""
        nu = np.asarray(nu, dtype=float)
        return float(0.5 * nu @ self.mass_matrix @ nu)

    def true_f(
        self,
        eta_c_dot: np.ndarray,
        eta_c_ddot: np.ndarray,
        psi: float,
        r: float,
        nu: np.ndarray,
        delta: np.ndarray,
    ) -> np.ndarray:
        """The function the controller's network learns, paper eq. (15), shape (3,):

            f = M_eta eta_c_ddot + C_eta eta_c_dot + D_eta eta_c_dot + Delta_eta

        with M_eta = J M J^-1, C_eta = J [C(nu) - M J^-1 J_dot] J^-1,
        D_eta = J D(nu) J^-1, Delta_eta = J Delta (section 2.2), at the
        measured state (psi, nu; r = psi_dot). For analysis and tests only.
        """
        c, s = math.cos(psi), math.sin(psi)
        j = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        j_inv = j.T
        j_dot = r * np.array([[-s, -c, 0.0], [c, -s, 0.0], [0.0, 0.0, 0.0]])
        m = self.mass_matrix
        m_eta = j @ m @ j_inv
        c_eta = j @ (self.coriolis(nu) - m @ j_inv @ j_dot) @ j_inv
        d_eta = j @ self.damping(nu) @ j_inv
        return m_eta @ eta_c_ddot + (c_eta + d_eta) @ eta_c_dot + j @ delta
