"""Noticing a thruster that does not deliver what it was told, from the plant's applied wrench.

Each step the allocator knows the pairs U it sent and the plant reports the
generalized force it applied over that step (/applied_wrench). With whole
thrusters and no actuator dynamics the two agree exactly: tau_applied = B U
(paper eq. (30)). A fault of thruster i changes only its own pair, so the
residual r = tau_applied - B U lies in the span of that thruster's two
columns B_i (3 x 2):

    r = B_i e_i,   e_i = pinv(B_i) r   (the pair error of thruster i, N)

The detector fits r to each thruster's span; the one thruster whose span
explains r (to a thousandth of it), with a pair error above ``threshold_n``,
is the suspect. A suspect named on ``steps`` consecutive steps is declared: the
allocator then stops using it (capacity factor 0). With three thrusters
the spans are planes in R^3 that meet pairwise in lines, so a residual on
such a line is ambiguous: the fit then names no one until the residual
leaves the line. A run of steps, not one, is asked for so that a single
odd step does not take a thruster out.
The detection time is ``steps`` steps plus the wait for the thruster to be
asked for a force that differs from what it gives (a stuck-at-zero thruster
that is asked for nothing is indistinguishable from a whole one).
"""

from __future__ import annotations

import numpy as np

from marine_common.vessel import Vessel

# Share of the residual that may stay unexplained by the suspect's span (numerical slack).
UNEXPLAINED_SHARE = 1e-3


class FaultDetector:
    """Names a thruster once its delivered force has differed from its command on ``steps`` steps."""

    def __init__(self, vessel: Vessel, threshold_n: float, steps: int) -> None:
        if not threshold_n > 0.0 or steps < 1:
            raise ValueError(f"fault detection: threshold must be > 0 N and steps >= 1; got {threshold_n}, {steps}")
        self.names = vessel.thruster_names
        b = vessel.configuration_matrix
        self._columns = [b[:, 2 * i : 2 * i + 2] for i in range(len(self.names))]  # B_i (3, 2)
        self._pinv = [np.linalg.pinv(c) for c in self._columns]
        self._b = b
        self.threshold_n = float(threshold_n)
        self.steps = int(steps)
        self._suspect: int | None = None
        self._count = 0
        self.declared: set[str] = set()

    def observe(self, u: np.ndarray, applied: np.ndarray) -> str | None:
        """Pairs U (h, 2) N sent for one step and the wrench [X, Y, N] the plant applied over it;
        returns the name of a thruster declared failed on this step, else None."""
        residual = np.asarray(applied, dtype=float) - self._b @ np.asarray(u, dtype=float).reshape(-1)
        suspect = self._suspect_of(residual)
        if suspect is None or suspect != self._suspect:
            self._suspect, self._count = suspect, 0 if suspect is None else 1
        else:
            self._count += 1
        if self._suspect is not None and self._count >= self.steps:
            name = self.names[self._suspect]
            self.declared.add(name)
            self._suspect, self._count = None, 0
            return name
        return None

    def _suspect_of(self, residual: np.ndarray) -> int | None:
        """The one thruster whose span explains the residual with a pair error above the threshold;
        None when none does, or more than one (the residual on a line where two spans meet)."""
        tolerance = UNEXPLAINED_SHARE * max(float(np.linalg.norm(residual)), self.threshold_n)
        explaining = []
        for i, (cols, pinv) in enumerate(zip(self._columns, self._pinv, strict=True)):
            if self.names[i] in self.declared:
                continue
            error = pinv @ residual  # the pair error that would explain r (N)
            if float(np.linalg.norm(error)) > self.threshold_n and np.linalg.norm(residual - cols @ error) <= tolerance:
                explaining.append(i)
        return explaining[0] if len(explaining) == 1 else None
