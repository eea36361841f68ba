"""The thrusters' actual forces as the allocator knows them, and the modes they have been in.

The allocator sends setpoints; with actuator dynamics the plant's thrusters
follow them by ``marine_common.actuator_model``. The same model, run here on
the setpoints the allocator sent, predicts each thruster's actual force
step by step (the plant's, exactly, while the thrusters are whole and each
command arrives before its step). Where the plant reports the actual forces
at the start of the step being planned (/thruster_states), ``observe``
puts them in place of the prediction: a late or lost command, a repeated
step or a fault then costs one step's plan, not every plan after it.
A mode change (a shaft reversal, paper section 4.2's reading of Fig. 13)
counts when a thruster's thrust is >= ``MODE_THRUST_N`` in one piece and
later in another; a thruster whose ``min_mode_time_s`` has not passed since
its last change keeps its piece (``allowed``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from marine_common.actuator_model import MODE_THRUST_N, ThrusterDynamics, respond


class ActualForces:
    """Predicted actual forces (h, 2) N of a vessel's thrusters, stepped with the setpoints sent."""

    def __init__(self, vessel, dynamics: Sequence[ThrusterDynamics], dt: float) -> None:
        self.thrusters = vessel.thrusters
        self.dynamics = tuple(dynamics)
        self.dt = float(dt)
        self.alpha = [d.lag_fraction(dt) for d in self.dynamics]
        self.actual = np.zeros((len(self.thrusters), 2))
        self.step = 0
        self.mode = [None] * len(self.thrusters)  # per thruster: the piece it last had thrust in, or None
        self.changed_at = [-math.inf] * len(self.thrusters)  # per thruster: the step of its last mode change
        self.mode_changes = [0] * len(self.thrusters)
        self._mode_times = any(d.min_mode_time_s > 0.0 for d in self.dynamics)  # else no piece is ever held

    predicts = True

    def take_over(self, other: ActualForces | Unpredicted, failed: Sequence[bool]) -> None:
        """Carry the actual forces and mode history of ``other`` across a reconfiguration; a failed
        thruster gives nothing (its only piece is the origin) and starts its history anew. From an
        allocator without dynamics there is nothing to carry."""
        if not other.predicts:
            return
        self.actual[:] = other.actual
        self.step = other.step
        for i, gone in enumerate(failed):
            if gone or len(self.thrusters[i].regions) != len(other.thrusters[i].regions):
                self.actual[i] = 0.0
                continue
            self.mode[i], self.changed_at[i] = other.mode[i], other.changed_at[i]
            self.mode_changes[i] = other.mode_changes[i]

    def observe(self, measured: np.ndarray, whole: Sequence[bool]) -> int:
        """The actual forces (h, 2) N measured at the start of the step to plan, in place of the
        prediction for each thruster in ``whole`` (a thruster taken out keeps its zero); returns how
        many differed from the prediction."""
        differed = 0
        for i, take in enumerate(whole):
            if take and (self.actual[i, 0] != measured[i, 0] or self.actual[i, 1] != measured[i, 1]):
                self.actual[i] = measured[i]
                differed += 1
        return differed

    def reset(self) -> None:
        self.actual[:] = 0.0
        self.mode = [None] * len(self.thrusters)
        self.changed_at = [-math.inf] * len(self.thrusters)

    def allowed(self) -> list[set[int]] | None:
        """Per thruster the pieces it may use this step (None: all, when no mode time holds any)."""
        if not self._mode_times:
            return None
        out, held = [], False
        for i, (thruster, dyn) in enumerate(zip(self.thrusters, self.dynamics, strict=True)):
            pieces = set(range(len(thruster.regions)))
            if (
                dyn.min_mode_time_s > 0.0
                and self.mode[i] is not None
                and (self.step - self.changed_at[i]) * self.dt < dyn.min_mode_time_s
            ):
                pieces = {self.mode[i]}
                held = True
            out.append(pieces)
        return out if held else None

    def setpoints(self, delivered: np.ndarray, pieces: Sequence[int]) -> np.ndarray:
        """The setpoints (h, 2) N in ``pieces`` under which the thrusters deliver ``delivered`` (h, 2) N
        over the next step (the lag inverted: s = a + (f - a) / alpha; along a segment's axis only)."""
        out = []
        for (a0, a1), (f0, f1), thruster, piece, alpha in zip(
            self.actual.tolist(), delivered.tolist(), self.thrusters, pieces, self.alpha, strict=True
        ):
            region = thruster.regions[piece]
            if not region.planar:
                d0, d1 = float(region.direction[0]), float(region.direction[1])
                along = (d0 * f0 + d1 * f1 - (1.0 - alpha) * (d0 * a0 + d1 * a1)) / alpha
                out.append((along * d0, along * d1))
            else:
                out.append((a0 + (f0 - a0) / alpha, a1 + (f1 - a1) / alpha))
        return np.array(out)

    def advance(self, setpoints: np.ndarray, pieces: Sequence[int]) -> np.ndarray:
        """The actual forces (h, 2) N one step after the setpoints (h, 2) N in ``pieces`` are sent
        (the model, as the plant runs it); they become the actual forces, and mode changes count."""
        for i, thruster in enumerate(self.thrusters):
            regions = thruster.regions
            force = respond(
                self.actual[i], setpoints[i], regions[pieces[i]], regions, self.dynamics[i], thruster.turnable, self.dt
            )
            self.actual[i] = force
            if math.hypot(float(force[0]), float(force[1])) >= MODE_THRUST_N:
                if self.mode[i] is not None and self.mode[i] != pieces[i]:
                    self.changed_at[i] = self.step
                    self.mode_changes[i] += 1
                self.mode[i] = pieces[i]
        self.step += 1
        return self.actual.copy()


class Unpredicted:
    """The actual forces of ideal thrusters (no dynamics, the paper): nothing to predict or carry."""

    predicts = False

    def take_over(self, other, failed: Sequence[bool]) -> None:
        pass

    def observe(self, measured: np.ndarray, whole: Sequence[bool]) -> int:
        return 0

    def reset(self) -> None:
        pass

    def advance(self, setpoints: np.ndarray, pieces: Sequence[int]) -> None:
        return None
