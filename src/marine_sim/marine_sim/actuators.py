"""The vessel's thrusters as the plant sees them.

Commands are extended thrust pairs U (h, 2) in N (body frame FRD). Each
command is first limited to its thruster's physical region (the union of its
convex pieces, the same regions the allocator uses); what lies outside is
projected onto the nearest piece and counted. Optional actuator dynamics
(off by default; the paper has none, its section 5 names them as future work):
a first-order lag per thruster, a force rate limit (N/s) and an angle rate
limit (deg/s) for thrusters whose force can turn (rudder or azimuth). A
thruster fault (``faults.py``) overrides the command: a stuck thruster gives
its fixed force, a reduced one is clipped to its scaled region. The applied
generalized force is tau = B U, paper eq. (30).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_common.thrust_regions import NearestPieces, Region, nearest_piece
from marine_common.vessel import Vessel
from marine_sim.faults import ThrusterFault

# A command may lie this far outside its region before it counts as clipped
# (the allocator's own solutions satisfy the regions to solver precision).
CLIP_TOLERANCE_N = 1e-6


@dataclass(frozen=True)
class ActuatorDynamics:
    """Per-thruster response limits; 0 disables the corresponding limit.

    ``time_constant_s``: first-order lag of the force vector (s).
    ``force_rate_n_per_s``: largest change of the force vector per second (N/s).
    ``angle_rate_deg_per_s``: largest turn of the force direction per second (deg/s),
    applied to thrusters of type rotatable or propeller_rudder in a polygon mode.
    """

    time_constant_s: float = 0.0
    force_rate_n_per_s: float = 0.0
    angle_rate_deg_per_s: float = 0.0

    def __post_init__(self) -> None:
        for name in ("time_constant_s", "force_rate_n_per_s", "angle_rate_deg_per_s"):
            value = getattr(self, name)
            if not math.isfinite(value) or value < 0.0:
                raise ValueError(f"actuator dynamics: {name} must be finite and >= 0, got {value}")

    @property
    def enabled(self) -> bool:
        return self.time_constant_s > 0.0 or self.force_rate_n_per_s > 0.0 or self.angle_rate_deg_per_s > 0.0


class ThrusterBank:
    """Commanded and actual thruster forces of one vessel."""

    def __init__(self, vessel: Vessel, dynamics: ActuatorDynamics | None = None) -> None:
        self.vessel = vessel
        self.dynamics = dynamics or ActuatorDynamics()
        self.configuration_matrix = vessel.configuration_matrix
        self.count = len(vessel.thrusters)
        self._turnable = [t.type in ("rotatable", "propeller_rudder") for t in vessel.thrusters]
        self.commanded = np.zeros((self.count, 2))
        self.requested = np.zeros((self.count, 2))  # the last command as given, before regions and faults
        self.actual = np.zeros((self.count, 2))
        self.pieces = [0] * self.count
        self.clipped_commands = 0
        self.faults: dict[int, ThrusterFault] = {}  # thruster index -> its fault
        # Every whole thruster's pieces at once: one pass gives each piece's largest residual.
        self._pieces = NearestPieces([t.regions for t in vessel.thrusters])

    def reset(self) -> None:
        self.commanded[:] = 0.0
        self.requested[:] = 0.0
        self.actual[:] = 0.0
        self.pieces = [0] * self.count  # faults stay: they are the hardware's, not the initial state

    def set_fault(self, index: int, fault: ThrusterFault | None) -> None:
        """Give thruster ``index`` a fault (None: whole again), acting on the command in force at once."""
        if fault is None:
            self.faults.pop(index, None)
        else:
            self.faults[index] = fault
        self.command(self.requested)

    def _as_faulted(self, i: int) -> tuple[np.ndarray | None, tuple[Region, ...] | None]:
        """(the force (2,) N a stuck thruster ``i`` gives, else None; the regions its force is held to,
        None for a stuck one)."""
        fault = self.faults.get(i)
        if fault is None:
            return None, self.vessel.thrusters[i].regions
        return fault.fixed_n, fault.regions

    def command(self, forces_n: np.ndarray) -> int:
        """Set the commanded forces (h, 2) N, limited to each region; returns how many were clipped."""
        forces_n = np.asarray(forces_n, dtype=float).reshape(self.count, 2)
        self.requested = forces_n.copy()
        clipped = 0
        residuals = self._pieces.piece_residuals(forces_n)  # of the vessel's own regions
        for i in range(self.count):
            u = forces_n[i]
            fixed, regions = self._as_faulted(i)
            if fixed is not None:  # stuck: the command has no effect
                self.commanded[i] = fixed
                continue
            if i in self.faults:  # reduced: its own regions
                own = [regions[p].constraint_violation(u) for p in range(len(regions))]
            else:
                own = [residuals[g] for g in self._pieces.pieces_of[i]]
            # A valid command lies in one of its pieces: the one it used last first (the origin is in two).
            last = self.pieces[i]
            inside = last if own[last] <= CLIP_TOLERANCE_N else None  # a fault keeps the pieces' count
            if inside is None:
                inside = next((p for p, r in enumerate(own) if r <= CLIP_TOLERANCE_N), None)
            if inside is not None:
                self.commanded[i] = u
                self.pieces[i] = inside
                continue
            piece, point, _ = nearest_piece(regions, u)
            self.commanded[i] = point
            self.pieces[i] = piece
            clipped += 1
        self.clipped_commands += clipped
        if not self.dynamics.enabled:
            self.actual[:] = self.commanded
        return clipped

    def advance(self, dt: float) -> np.ndarray:
        """Move the actual forces toward the commands over dt (s); returns them, (h, 2) N."""
        if not self.dynamics.enabled:
            return self.actual
        dyn = self.dynamics
        for i in range(self.count):
            fixed, regions = self._as_faulted(i)
            if fixed is not None:  # stuck: no dynamics to follow
                self.actual[i] = fixed
                continue
            current, target = self.actual[i].copy(), self.commanded[i]
            step = target - current
            if dyn.time_constant_s > 0.0:
                # Exact discretization of a first-order lag over dt.
                step *= 1.0 - math.exp(-dt / dyn.time_constant_s)
            if dyn.force_rate_n_per_s > 0.0:
                limit = dyn.force_rate_n_per_s * dt
                norm = float(np.linalg.norm(step))
                if norm > limit:
                    step *= limit / norm
            new = current + step
            piece = regions[self.pieces[i]]
            if dyn.angle_rate_deg_per_s > 0.0 and self._turnable[i] and piece.kind == "polygon":
                new = _limit_turn(current, new, math.radians(dyn.angle_rate_deg_per_s) * dt)
            # Intermediate states stay physical: back into the region if the path left it.
            self.actual[i] = nearest_piece(regions, new)[1]
        return self.actual

    def generalized_force(self) -> np.ndarray:
        """tau = B U of the actual forces, paper eq. (30): [X, Y, N] (N, N, Nm)."""
        return self.configuration_matrix @ self.actual.reshape(-1)


def _limit_turn(current: np.ndarray, new: np.ndarray, max_turn_rad: float) -> np.ndarray:
    """Limit the change of direction from ``current`` to ``new`` to ``max_turn_rad``."""
    if np.linalg.norm(current) < 1e-9 or np.linalg.norm(new) < 1e-9:
        return new
    a0 = math.atan2(current[1], current[0])
    a1 = math.atan2(new[1], new[0])
    turn = math.remainder(a1 - a0, 2.0 * math.pi)
    if abs(turn) <= max_turn_rad:
        return new
    angle = a0 + math.copysign(max_turn_rad, turn)
    magnitude = float(np.linalg.norm(new))
    return magnitude * np.array([math.cos(angle), math.sin(angle)])
