"""How a thruster's actual force follows its setpoint: the one actuator model of the project.

The paper has no actuator dynamics; its section 5 names "the thruster's
rotation speed and response time" as the next constraints. Per thruster
(``dynamics`` in the vessel file), over one step of dt from the actual force
a (2,) N toward the setpoint s (2,) N, which lies in its piece P:

1. lag: z = a + alpha (s - a), alpha = 1 - exp(-dt / T) (exact over the step
   for a first-order lag of time constant T; alpha = 1 without one). In a
   segment piece (a fixed thruster, a propeller astern) the force has no
   component across the piece's axis: z = ((1 - alpha) d.a + alpha d.s) d,
   d the axis (a rudder gives no force astern, so what it gave ahead is gone
   as the shaft reverses);
2. force rate: |z - a| <= force_rate dt;
3. turn rate, for a rotatable or rudder thruster in a polygon piece: the
   angle between the new force and a at most angle_rate dt (not from or to
   a force below ``TURN_THRESHOLD_N``, which has no direction to keep);
4. the result is put back into the thruster's region (the nearest piece)
   should the path have left it.

The plant advances its thrusters with :func:`respond`; the allocator
predicts each thruster's actual force with the same function and plans,
inside what one step can reach, the force the plant will deliver
(``thrust_allocator.reach.reachable``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from marine_common.thrust_regions import Region, nearest_piece

# A force below this (N) has no direction: the turn rate does not apply from or to it.
TURN_THRESHOLD_N = 1e-9
TURNABLE_TYPES = ("rotatable", "propeller_rudder")


@dataclass(frozen=True)
class ThrusterDynamics:
    """One thruster's response limits; 0 disables each.

    ``time_constant_s``: first-order lag of the force vector (s).
    ``force_rate_n_per_s``: largest change of the force vector per second (N/s).
    ``angle_rate_deg_per_s``: largest turn of the force direction per second (deg/s), for a
    rotatable or rudder thruster in a polygon piece.
    ``min_mode_time_s``: least time (s) between two changes of mode (a shaft reversal, counted when
    the thrust is >= ``MODE_THRUST_N`` in one mode and later in another); the allocator keeps it.
    """

    time_constant_s: float = 0.0
    force_rate_n_per_s: float = 0.0
    angle_rate_deg_per_s: float = 0.0
    min_mode_time_s: float = 0.0

    def __post_init__(self) -> None:
        for name in (f.name for f in fields(self)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise ValueError(f"actuator dynamics: {name} must be finite and >= 0, got {value}")

    @property
    def enabled(self) -> bool:
        """Whether the force lags or is rate limited (the mode time alone changes no force)."""
        return self.time_constant_s > 0.0 or self.force_rate_n_per_s > 0.0 or self.angle_rate_deg_per_s > 0.0

    def lag_fraction(self, dt: float) -> float:
        """alpha = 1 - exp(-dt / T): the share of the way to the setpoint covered in dt (1 without lag)."""
        return 1.0 - math.exp(-dt / self.time_constant_s) if self.time_constant_s > 0.0 else 1.0

    def max_step_n(self, dt: float) -> float:
        """The largest change of the force vector in dt (N); inf without a force rate."""
        return self.force_rate_n_per_s * dt if self.force_rate_n_per_s > 0.0 else math.inf

    def max_turn_rad(self, dt: float) -> float:
        """The largest turn of the force in dt (rad); inf without an angle rate."""
        return math.radians(self.angle_rate_deg_per_s) * dt if self.angle_rate_deg_per_s > 0.0 else math.inf


# Thrust (N) at or above which a thruster counts as being in a mode (for mode changes).
MODE_THRUST_N = 0.01
NO_DYNAMICS = ThrusterDynamics()


def respond(
    actual: np.ndarray,
    setpoint: np.ndarray,
    piece: Region,
    regions: tuple[Region, ...],
    dynamics: ThrusterDynamics,
    turnable: bool,
    dt: float,
) -> np.ndarray:
    """The actual force (2,) N one step of dt (s) after ``actual`` under ``setpoint`` in ``piece``
    (module docstring, steps 1-4)."""
    if not dynamics.enabled:
        return np.array(setpoint, dtype=float)
    # Python floats throughout: called per thruster per step by the plant and the allocator.
    a0, a1 = float(actual[0]), float(actual[1])
    alpha = dynamics.lag_fraction(dt)
    if not piece.planar:
        d0, d1 = float(piece.direction[0]), float(piece.direction[1])
        along = (1.0 - alpha) * (d0 * a0 + d1 * a1) + alpha * (d0 * float(setpoint[0]) + d1 * float(setpoint[1]))
        z0, z1 = along * d0, along * d1
    else:
        z0 = a0 + alpha * (float(setpoint[0]) - a0)
        z1 = a1 + alpha * (float(setpoint[1]) - a1)
    limit = dynamics.max_step_n(dt)
    step = math.hypot(z0 - a0, z1 - a1)
    if step > limit:
        z0, z1 = a0 + (z0 - a0) * limit / step, a1 + (z1 - a1) * limit / step
    if piece.planar:
        if turnable and dynamics.angle_rate_deg_per_s > 0.0:
            z0, z1 = _turned(a0, a1, z0, z1, dynamics.max_turn_rad(dt))
        new = np.array([z0, z1])
        if piece.contains(new):
            return new  # in its piece (the usual case): its own nearest point
        return nearest_piece(regions, new)[1]
    new = np.array([z0, z1])
    own = piece.project(new)
    if math.hypot(float(own[0]) - z0, float(own[1]) - z1) == 0.0:
        return own
    return nearest_piece(regions, new)[1]


def limit_turn(current: np.ndarray, new: np.ndarray, max_turn_rad: float) -> np.ndarray:
    """``new`` (2,) N turned back toward ``current`` so that the angle between them is at most
    ``max_turn_rad``, its magnitude kept; unchanged when either is below ``TURN_THRESHOLD_N``."""
    return np.array(_turned(float(current[0]), float(current[1]), float(new[0]), float(new[1]), max_turn_rad))


def _turned(c0: float, c1: float, n0: float, n1: float, max_turn_rad: float) -> tuple[float, float]:
    """``limit_turn`` on Python floats: the force (n0, n1) N turned toward (c0, c1) N."""
    if math.hypot(c0, c1) < TURN_THRESHOLD_N or math.hypot(n0, n1) < TURN_THRESHOLD_N:
        return n0, n1
    a0 = math.atan2(c1, c0)
    turn = math.remainder(math.atan2(n1, n0) - a0, 2.0 * math.pi)
    if abs(turn) <= max_turn_rad:
        return n0, n1
    angle = a0 + math.copysign(max_turn_rad, turn)
    magnitude = math.hypot(n0, n1)
    return magnitude * math.cos(angle), magnitude * math.sin(angle)


def mode_changes(t: np.ndarray, thrust_n: np.ndarray, pieces: np.ndarray) -> np.ndarray:
    """The times (s) a thruster changed mode: its thrust (N) was >= ``MODE_THRUST_N`` in one piece and
    is so again in another (relabelling at zero thrust is none). ``t``, ``thrust_n``, ``pieces``: (n,)."""
    counted = np.abs(np.asarray(thrust_n)) >= MODE_THRUST_N
    times, labels = np.asarray(t)[counted], np.asarray(pieces)[counted]
    return times[1:][labels[1:] != labels[:-1]]
