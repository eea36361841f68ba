"""The dynamic consequence check: the ship's next ``horizon_s`` after a failure now, in fast time.

From the three loops' snapshots of one cut (``run/closed_loop.py``, the lockstep
graph without ROS), a case's thrusters fail (stuck at zero) at the next
step, in one of two ways:

- ``announced``: the allocator is told at that step (a drive's trip signal);
- ``detected``: it is not; its fault detection has to notice from the
  applied wrench (``fault_detection.py``), switched on for the run if the
  graph runs without it.

The environment is either the plant's own, as the snapshot holds it (to
check the loop against the graph), or the load estimate's path
(``load_estimate.py``): a body-frame Delta = L(t) in eq. (3), from the
load now along its trend for the path's lead, then held, with no current
and no sea, which is what the analysis knows online.

The run gives the largest position and heading deviation from the
controller's reference (its ``eta_error``) and when each comes, the time
from the failure until the ship is back inside the warning limits for the
rest of the horizon (inf: not within it), and the verdict against the
operational limits: ``alarm`` beyond an alarm limit, ``warning`` beyond a
warning limit, else ``ok``.

A run may be given a CPU share below 1 (``CpuShare``): it then rests
between its steps, so that a loop running flat out beside it keeps the
CPU. Its result does not depend on the share.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from marine_bringup.consequence.config import DETECTIONS, ConsequenceConfig
from marine_bringup.consequence.failure_cases import FailureCase
from marine_bringup.consequence.load_estimate import LoadPath
from marine_bringup.run.closed_loop import ClosedLoop

VERDICTS = ("ok", "warning", "alarm")


@dataclass(frozen=True)
class Limits:
    """The operational limits a prediction is judged by (model scale; marine_operator's guidance)."""

    position_warning_m: float
    position_alarm_m: float
    heading_warning_deg: float
    heading_alarm_deg: float

    @classmethod
    def of(cls, given: Any) -> Limits:
        """The position and heading limits of ``given`` (marine_operator's OperationalLimits)."""
        return cls(given.position_warning_m, given.position_alarm_m, given.heading_warning_deg, given.heading_alarm_deg)


@dataclass(frozen=True)
class Prediction:
    case: str
    detection: str  # announced or detected
    t0_s: float  # sim time the failure comes (the step after the cut)
    peak_position_m: float  # the largest |[x - x_d, y - y_d]| over the horizon (m)
    peak_position_after_s: float  # when, after the failure (s)
    peak_heading_deg: float  # the largest |psi - psi_d| (deg)
    peak_heading_after_s: float
    recovery_s: float  # after the failure, until inside both warning limits to the horizon's end (inf: not)
    verdict: str  # ok, warning or alarm
    wall_s: float  # the run's wall time (s)

    @property
    def failing(self) -> bool:
        return self.verdict == "alarm"


class PathDisturbance:
    """Delta(t) = the load path at ``t - t0_s`` (N, N, Nm; paper eq. (3)): on its trend, then held."""

    name = "load path"

    def __init__(self, path: LoadPath, t0_s: float) -> None:
        self.path, self.t0_s = path, t0_s

    def __call__(self, t: float) -> tuple[float, float, float]:
        x, y, n = self.path.at(t - self.t0_s)
        return float(x), float(y), float(n)


def hold_load(loop: ClosedLoop, load: np.ndarray | LoadPath) -> None:
    """The plant's environment replaced by the body-frame Delta of ``load``: a load (3,) (N, N, Nm)
    held, or a load path from the loop's time now; no current, no sea (module docstring)."""
    from marine_sim.current import NoCurrent
    from marine_sim.disturbance import ConstantDisturbance

    path = load if isinstance(load, LoadPath) else LoadPath.held(load)
    plant = loop.sim.plant
    if path.still:
        plant.disturbance = ConstantDisturbance(path.now)
    else:
        plant.disturbance = PathDisturbance(path, loop.t_ns / 1e9)
    plant.current = NoCurrent()
    plant.sea = None


class CpuShare:
    """Computing at most ``share`` of the wall time: after each burst of ``BURST_S`` of work, a rest
    of ``burst * (1 - share) / share``."""

    BURST_S = 0.05  # s of work between two rests: short against a dynamic update (seconds)

    def __init__(self, share: float) -> None:
        if not (math.isfinite(share) and 0.0 < share <= 1.0):
            raise ValueError(f"cpu share must be in (0, 1], got {share}")
        self.share = share
        self._burst_start = time.perf_counter()

    def tick(self) -> None:
        """After one step's work: rest when a burst is done."""
        if self.share >= 1.0:
            return
        busy = time.perf_counter() - self._burst_start
        if busy >= self.BURST_S:
            time.sleep(busy * (1.0 - self.share) / self.share)
            self._burst_start = time.perf_counter()


def fail(loop: ClosedLoop, case: FailureCase | None, detection: str) -> float:
    """The case's thrusters fail at the loop's next step (sim time returned, s)."""
    if detection not in DETECTIONS:
        raise ValueError(f"detection must be one of {', '.join(DETECTIONS)}, got {detection!r}")
    t0 = loop.t_ns / 1e9
    if case is None:
        return t0
    for name in case.thrusters:
        loop.sim.faults.inject(t0, name)
        if detection == "announced":
            loop.allocation.capacity.announce(t0, name)
    if detection == "detected":
        loop.allocation.start_fault_detection()
    return t0


@dataclass
class Trajectory:
    t0_s: float  # the failure's sim time (s)
    after_s: np.ndarray  # (steps,) time of each state after the failure (s)
    eta: np.ndarray  # (steps, 3) the pose the controller saw (m, m, rad)
    position_m: np.ndarray  # (steps,) |[x - x_d, y - y_d]| (m)
    heading_deg: np.ndarray  # (steps,) |psi - psi_d| (deg)


def trajectory(
    snapshots: dict[str, Any],
    case: FailureCase | None,
    detection: str,
    steps: int,
    load: np.ndarray | LoadPath | None = None,
    cpu_share: float = ConsequenceConfig.cpu_share,
) -> Trajectory:
    """``steps`` steps from the cut with the case's failure (module docstring); ``case`` None: no
    failure, ``load`` None: the plant's own environment. SnapshotError when the snapshots cannot be
    restored."""
    pace = CpuShare(cpu_share)
    loop = ClosedLoop.from_snapshots(snapshots)
    if load is not None:
        hold_load(loop, load)
    t0 = fail(loop, case, detection)
    after, eta = np.zeros(steps), np.zeros((steps, 3))
    position, heading = np.zeros(steps), np.zeros(steps)
    for k in range(steps):
        record = loop.step()
        after[k], eta[k] = record.t_s - t0, record.eta
        if record.controller is not None:
            error = record.controller.step.output.eta_error
            position[k] = math.hypot(error[0], error[1])
            heading[k] = abs(math.degrees(error[2]))
        pace.tick()
    return Trajectory(t0, after, eta, position, heading)


def predict(
    snapshots: dict[str, Any],
    case: FailureCase | None,
    detection: str,
    horizon_s: float,
    limits: Limits,
    load: np.ndarray | LoadPath | None = None,
    cpu_share: float = ConsequenceConfig.cpu_share,
) -> Prediction:
    """The case's prediction over ``horizon_s`` from the cut (module docstring)."""
    started = time.perf_counter()
    dt = snapshots["marine_sim"].parameters["dt"]
    run = trajectory(snapshots, case, detection, round(horizon_s / dt), load, cpu_share)
    return judged(case, detection, run, limits, time.perf_counter() - started)


def update_tasks(
    snapshots: dict[str, Any],
    cases: tuple[FailureCase, ...],
    detections: tuple[str, ...],
    horizon_s: float,
    limits: Limits,
    load: np.ndarray | LoadPath,
    cpu_share: float = ConsequenceConfig.cpu_share,
) -> list[tuple]:
    """One dynamic update's runs: ``predict``'s arguments for each case and detection, in that order."""
    return [
        (snapshots, case, detection, horizon_s, limits, load, cpu_share) for case in cases for detection in detections
    ]


def judged(case: FailureCase | None, detection: str, run: Trajectory, limits: Limits, wall_s: float) -> Prediction:
    """The prediction of a run's deviations against ``limits`` (module docstring)."""
    position, heading, times = run.position_m, run.heading_deg, run.after_s
    i, j = int(np.argmax(position)), int(np.argmax(heading))
    outside = (position > limits.position_warning_m) | (heading > limits.heading_warning_deg)
    if not outside.any():
        recovery = 0.0
    elif outside[-1]:
        recovery = math.inf
    else:
        recovery = float(times[int(np.flatnonzero(outside)[-1]) + 1])
    if position[i] > limits.position_alarm_m or heading[j] > limits.heading_alarm_deg:
        verdict = "alarm"
    elif outside.any():
        verdict = "warning"
    else:
        verdict = "ok"
    name = "none" if case is None else case.name
    return Prediction(
        name,
        detection,
        run.t0_s,
        float(position[i]),
        float(times[i]),
        float(heading[j]),
        float(times[j]),
        recovery,
        verdict,
        wall_s,
    )
