"""The static consequence check: after each single failure, how many times the present load the
remaining thrusters still produce exactly, moment included (docs/consequence.md).

For a load L (3,) with a direction, a case's margin is lambda*(L / |L|) / |L|
(``force_capability``: the exact capability LP in the load's direction), so
a margin of 1 holds the load with nothing to spare. A load smaller than
``min_load_fraction`` of what the intact vessel makes in its direction has no
direction worth the name: the case then reports its worst direction's
capability instead, over horizontal forces every ``ROSE_STEP_DEG`` and pure
moments both ways (N or Nm, per unit direction), and raises no alarm.

A load path (``LoadPath``: the load now and along its trend) is held when
both its ends are: the capability set is convex and holds the origin, so
lambda L0 and lambda L1 inside it put lambda L(t) inside for every point
between. A case's margin is then the smaller of its two ends'.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_bringup.consequence.failure_cases import FailureCase, after_failure, failure_cases
from marine_bringup.consequence.load_estimate import LoadPath
from marine_common.force_capability import ForceCapability, direction
from marine_common.vessel import Vessel

ROSE_STEP_DEG = 10.0  # deg between the horizontal directions of the no-load margin


def rose_directions() -> np.ndarray:
    """Unit force directions around the compass and the two pure moments; shape (k, 3)."""
    betas = np.deg2rad(np.arange(0.0, 360.0, ROSE_STEP_DEG))
    return np.vstack([*(direction(b) for b in betas), [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])


@dataclass(frozen=True)
class CaseMargin:
    case: FailureCase
    margin: float  # lambda* / |L|: multiples of the load held after the failure (nan: no load)
    worst_direction_capability: float  # no load: the smallest lambda* of the rose (N or Nm); else nan
    holds: bool  # margin >= the alarm's, or no load


@dataclass(frozen=True)
class StaticResult:
    load: np.ndarray  # (3,) the load analysed, now (N, N, Nm)
    has_direction: bool
    ahead: np.ndarray  # (3,) the end of its path (N, N, Nm): the load on its trend
    cases: tuple[CaseMargin, ...]

    @property
    def worst(self) -> CaseMargin | None:
        """The case of the smallest margin (no load: of the smallest worst-direction capability)."""
        if not self.cases:
            return None
        key = (lambda c: c.margin) if self.has_direction else (lambda c: c.worst_direction_capability)
        return min(self.cases, key=key)

    @property
    def alarm(self) -> bool:
        return any(not c.holds for c in self.cases)


class StaticCheck:
    """The check of the module docstring for one vessel as it is now (its thrusters in use)."""

    def __init__(self, vessel: Vessel, margin: float, min_load_fraction: float) -> None:
        if not (math.isfinite(margin) and margin > 0.0):
            raise ValueError(f"static margin must be positive, got {margin}")
        if not (math.isfinite(min_load_fraction) and 0.0 < min_load_fraction < 1.0):
            raise ValueError(f"min_load_fraction must be in (0, 1), got {min_load_fraction}")
        self.margin = margin
        self.min_load_fraction = min_load_fraction
        self.vessel = vessel
        self.intact = ForceCapability(vessel)
        self.cases = failure_cases(vessel)
        self._capability = [ForceCapability(after_failure(vessel, c)) for c in self.cases]
        # per case, per end of the load path: the best combination of the last check, tried first
        self._hints: list[list[tuple[int, ...] | None]] = [[None, None] for _ in self.cases]
        rose = rose_directions()
        self._worst_direction = [min(f.lam(d) for d in rose) for f in self._capability]

    def _directed(self, load: np.ndarray) -> tuple[np.ndarray, float] | None:
        """(unit direction, size) of ``load`` (3,), or None: too small to have a direction."""
        size = float(np.linalg.norm(load))
        if size == 0.0:
            return None
        unit = load / size
        return (unit, size) if size >= self.min_load_fraction * self.intact.lam(unit) else None

    def check(self, load: np.ndarray | LoadPath) -> StaticResult:
        """Every case's margin for the load ``load`` (3,) (N, N, Nm), or for a load path (module docstring)."""
        path = load if isinstance(load, LoadPath) else LoadPath.held(load)
        points = (path.now,) if path.still else (path.now, path.ahead)
        ends = [d for end in points if (d := self._directed(end)) is not None]
        margins = []
        for i, case in enumerate(self.cases):
            if not ends:
                margins.append(CaseMargin(case, math.nan, self._worst_direction[i], True))
                continue
            margin = math.inf
            for end, (unit, size) in enumerate(ends):
                found = self._capability[i].capability(unit, self._hints[i][end])
                self._hints[i][end] = found.combination  # the next load is close: its best combination first
                margin = min(margin, found.lam / size)
            margins.append(CaseMargin(case, margin, math.nan, margin >= self.margin))
        return StaticResult(path.now.copy(), bool(ends), path.ahead.copy(), tuple(margins))
