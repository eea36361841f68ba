"""Wind loads on a hull: Blendermann's coefficients over the vessel file's projected areas.

Blendermann (1994), "Parameter identification of wind loads on
ships", J. Wind Eng. Ind. Aerodyn. 51, 339-351, with the vessel file's
coefficients (its type's row of Blendermann's table) and areas:

    X = 1/2 rho_a V^2 A_F CX,  CX = -CDl_AF cos(g) / den
    Y = 1/2 rho_a V^2 A_L CY,  CY =  CDt sin(g) / den
    N = 1/2 rho_a V^2 A_L L_oa CN,  CN = (s_L / L_oa - 0.18 (g - pi/2)) CY
    den = 1 - delta / 2 (1 - CDl / CDt) sin^2(2 g),  CDl = CDl_AF A_F / A_L

with V and g the speed and angle of the wind relative to the moving hull
(g = 0: from ahead, positive from port; Fossen 2021, Handbook of Marine Craft
Hydrodynamics and Motion Control, section 10.1); CDl_AF is
its value for head wind (|g| < 90 deg) or for stern wind. The formulas hold
for 0 <= g <= pi; the other side is their mirror (CY and CN change sign).
Full scale or model scale alike: the caller gives the wind at the vessel's
scale (``marine_common/froude.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

RHO_AIR_KG_M3 = 1.225  # ISA at sea level, 15 deg C


@dataclass(frozen=True)
class WindArea:
    """The vessel file's ``wind`` section: projected areas above water and Blendermann's coefficients."""

    frontal_area_m2: float  # A_F
    lateral_area_m2: float  # A_L
    length_overall_m: float  # L_oa
    lateral_centroid_m: float  # s_L: centroid of A_L ahead of midships
    cd_t: float  # CDt: lateral resistance coefficient (beam wind)
    cd_l_af_bow: float  # CDl_AF at head wind
    cd_l_af_stern: float  # CDl_AF at stern wind
    delta: float  # cross-force parameter

    def __post_init__(self) -> None:
        for name in ("frontal_area_m2", "lateral_area_m2", "length_overall_m", "cd_t", "cd_l_af_bow", "cd_l_af_stern"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"wind.{name}: expected a positive number, got {value}")
        if not (math.isfinite(self.lateral_centroid_m) and abs(self.lateral_centroid_m) < self.length_overall_m):
            raise ValueError(f"wind.lateral_centroid_m: expected |s_L| < L_oa, got {self.lateral_centroid_m}")
        if not (math.isfinite(self.delta) and 0.0 <= self.delta <= 1.0):
            raise ValueError(f"wind.delta: expected 0 <= delta <= 1, got {self.delta}")

    def coefficients(self, gamma_rad: float) -> tuple[float, float, float]:
        """(CX, CY, CN) at relative angle ``gamma_rad`` (0: from ahead; + from port), Blendermann (1994)."""
        wrapped = math.remainder(gamma_rad, 2.0 * math.pi)
        g, side = abs(wrapped), 1.0 if wrapped >= 0.0 else -1.0
        cd_l_af = self.cd_l_af_bow if g <= math.pi / 2 else self.cd_l_af_stern
        cd_l = cd_l_af * self.frontal_area_m2 / self.lateral_area_m2
        den = 1.0 - 0.5 * self.delta * (1.0 - cd_l / self.cd_t) * math.sin(2.0 * g) ** 2
        cx = -cd_l_af * math.cos(g) / den
        cy = self.cd_t * math.sin(g) / den
        cn = (self.lateral_centroid_m / self.length_overall_m - 0.18 * (g - math.pi / 2)) * cy
        return cx, side * cy, side * cn

    def load(self, psi_rad: float, nu: np.ndarray, wind_speed_m_s: float, wind_from_rad: float) -> np.ndarray:
        """Body-frame load [X N, Y N, N Nm] (3,) of a wind of ``wind_speed_m_s`` coming from
        ``wind_from_rad`` (from north, clockwise) on the hull at heading ``psi_rad`` moving at
        ``nu`` = [u, v, r] (m/s, m/s, rad/s)."""
        # The air's velocity over the earth (toward where it blows), into the body frame.
        toward = wind_from_rad + math.pi
        north, east = wind_speed_m_s * math.cos(toward), wind_speed_m_s * math.sin(toward)
        c, s = math.cos(psi_rad), math.sin(psi_rad)
        u_w, v_w = c * north + s * east, -s * north + c * east
        u_r, v_r = float(nu[0]) - u_w, float(nu[1]) - v_w  # the hull through the air
        speed2 = u_r * u_r + v_r * v_r
        if speed2 == 0.0:
            return np.zeros(3)
        gamma = -math.atan2(v_r, u_r)  # 0 from ahead, + from port (Fossen 2021, section 10.1)
        cx, cy, cn = self.coefficients(gamma)
        q = 0.5 * RHO_AIR_KG_M3 * speed2
        return np.array(
            [
                q * self.frontal_area_m2 * cx,
                q * self.lateral_area_m2 * cy,
                q * self.lateral_area_m2 * self.length_overall_m * cn,
            ]
        )
