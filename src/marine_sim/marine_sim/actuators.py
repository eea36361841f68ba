"""The vessel's thrusters as the plant sees them.

Commands are extended thrust pairs U (h, 2) in N (body frame FRD). Each
command is first limited to its thruster's physical region (the union of its
convex pieces, the same regions the allocator uses); what lies outside is
projected onto the nearest piece and counted. Optional actuator dynamics
(off by default; the paper has none, its section 5 names them as future work):
each thruster's actual force follows its command by the project's one actuator
model (``marine_common.actuator_model``: lag, force rate, turn rate), with the
dynamics of the vessel file or one set for every thruster. A thruster fault
(``faults.py``) overrides the command: a stuck thruster gives its fixed
force, a reduced one is clipped to its scaled region. The applied generalized
force is tau = B U, paper eq. (30).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from marine_common.actuator_model import NO_DYNAMICS, ThrusterDynamics, respond
from marine_common.thrust_regions import NearestPieces, Region, nearest_piece
from marine_common.vessel import Vessel
from marine_sim.faults import ThrusterFault

# A command may lie this far outside its region before it counts as clipped
# (the allocator's own solutions satisfy the regions to solver precision).
CLIP_TOLERANCE_N = 1e-6


def vessel_dynamics(vessel: Vessel) -> tuple[ThrusterDynamics, ...]:
    """Each thruster's dynamics as the vessel file gives them."""
    return tuple(t.dynamics for t in vessel.thrusters)


class ThrusterBank:
    """Commanded and actual thruster forces of one vessel."""

    def __init__(self, vessel: Vessel, dynamics: ThrusterDynamics | Sequence[ThrusterDynamics] | None = None) -> None:
        """``dynamics``: none (ideal thrusters), one set for every thruster, or one per thruster
        (``vessel_dynamics``)."""
        self.vessel = vessel
        self.count = len(vessel.thrusters)
        if dynamics is None or isinstance(dynamics, ThrusterDynamics):
            self.dynamics = (dynamics or NO_DYNAMICS,) * self.count
        else:
            self.dynamics = tuple(dynamics)
            if len(self.dynamics) != self.count:
                raise ValueError(f"actuator dynamics: {len(self.dynamics)} sets for {self.count} thrusters")
        self.enabled = any(d.enabled for d in self.dynamics)
        self.configuration_matrix = vessel.configuration_matrix
        self._turnable = [t.turnable for t in vessel.thrusters]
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

    def command(self, forces_n: np.ndarray, pieces: Sequence[int] | None = None) -> int:
        """Set the commanded forces (h, 2) N, limited to each region; returns how many were clipped.

        ``pieces``: the piece (mode) each command is meant for, as the allocator names it: kept when
        the command lies in it (a force at rest lies in two pieces), else the piece is found."""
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
            # A valid command lies in one of its pieces: the one named, else the one it used last (the
            # origin is in two).
            last = self.pieces[i]
            if pieces is not None and 0 <= pieces[i] < len(own):
                last = pieces[i]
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
        if not self.enabled:
            self.actual[:] = self.commanded
        return clipped

    def advance(self, dt: float) -> np.ndarray:
        """Move the actual forces toward the commands over dt (s) by the actuator model; returns them,
        (h, 2) N."""
        if not self.enabled:
            return self.actual
        for i in range(self.count):
            fixed, regions = self._as_faulted(i)
            if fixed is not None:  # stuck: no dynamics to follow
                self.actual[i] = fixed
                continue
            self.actual[i] = respond(
                self.actual[i],
                self.commanded[i],
                regions[self.pieces[i]],
                regions,
                self.dynamics[i],
                self._turnable[i],
                dt,
            )
        return self.actual

    def generalized_force(self) -> np.ndarray:
        """tau = B U of the actual forces, paper eq. (30): [X, Y, N] (N, N, Nm)."""
        return self.configuration_matrix @ self.actual.reshape(-1)
