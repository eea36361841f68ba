"""The online consequence analysis without ROS: the load, the static check on its period, the
dynamic check on each cut (docs/consequence.md).

The node feeds it the motion (each controller step's command and velocity),
the thrusters in use, the loop nodes' snapshots, and polls it; it never
waits on a dynamic run. Dynamic runs go to ``submit`` (``pool.py``): one task
per case and detection. A cut that completes while an update runs waits,
the newest only (the older one is counted skipped); the update is then late.
Whatever leaves no whole result (a refused snapshot, a worker that died, a
verdict older than ``max_cut_age_s``) leaves "no verdict", never an old one.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from marine_bringup.consequence.config import ConsequenceConfig
from marine_bringup.consequence.cuts import Cut, CutAssembler
from marine_bringup.consequence.dynamic_check import VERDICTS, Limits, Prediction, predict, update_tasks
from marine_bringup.consequence.load_estimate import LoadEstimate, LoadPath
from marine_bringup.consequence.static_check import StaticCheck, StaticResult
from marine_common.snapshot import LoopSnapshot
from marine_common.thruster_health import in_use_only
from marine_common.vessel import Vessel

VERDICT = "verdict"


@dataclass
class DynamicUpdate:
    """The dynamic verdicts in force: of the cut after ``cut_ns``, or none (``state`` says why)."""

    cut_ns: int | None = None
    worst_by_case: dict[str, Prediction] = field(default_factory=dict)  # each case's worse detection
    state: str = "no verdict: no cut yet"
    late: bool = False
    wall_s: float = 0.0  # the last update's wall time, submission to result (s)
    load: LoadPath = field(default_factory=lambda: LoadPath.held(np.full(3, np.nan)))  # what its runs held

    @property
    def alarm(self) -> bool:
        return self.state == VERDICT and any(p.failing for p in self.worst_by_case.values())

    @property
    def worst(self) -> Prediction | None:
        if self.state != VERDICT or not self.worst_by_case:
            return None
        return max(self.worst_by_case.values(), key=lambda p: p.peak_position_m)


@dataclass
class _Job:
    cut: Cut
    futures: list[Any]
    started_s: float
    load: LoadPath


def worst_by_case(predictions: list[Prediction]) -> dict[str, Prediction]:
    """Each case's worse detection: the higher verdict (``VERDICTS``' order), then the larger position peak."""
    out: dict[str, Prediction] = {}
    for p in predictions:
        if p.case not in out or (VERDICTS.index(p.verdict), p.peak_position_m) > (
            VERDICTS.index(out[p.case].verdict),
            out[p.case].peak_position_m,
        ):
            out[p.case] = p
    return out


class ConsequenceAnalysis:
    def __init__(
        self,
        vessel: Vessel,
        config: ConsequenceConfig,
        limits: Limits,
        submit: Callable[..., Any] | None,
        failed: Callable[[Any], str | None],
        vessel_hash: str,
        finite: dict[str, tuple[str, ...]],
    ) -> None:
        """``submit(function, *args)`` -> a future (None: no dynamic check); ``failed(future)``: why a
        done future gave no result, or None."""
        self.vessel, self.config, self.limits = vessel, config, limits
        self.load = LoadEstimate(vessel, config.load_window_s)
        self.static = StaticCheck(vessel, config.static_margin, config.min_load_fraction)
        self.cuts = CutAssembler(config.max_cut_age_s, finite, vessel_hash)
        self._submit, self._failed = submit, failed
        self.dynamic = DynamicUpdate()
        self._job: _Job | None = None
        self._waiting: Cut | None = None
        self.analysed = 0
        self.skipped = 0
        self.skipped_ns: int | None = None  # the last cut skipped (an update was running, a newer came)
        self.newest_ns = 0
        self._next_static_ns = 0
        self.static_result: StaticResult | None = None
        self._in_use = sorted(vessel.thruster_names)

    # --- inputs -----------------------------------------------------------------
    def take_motion(self, t_ns: int, tau: np.ndarray, nu: np.ndarray) -> StaticResult | None:
        """One controller step's command ``tau`` (3,) and the velocity ``nu`` (3,) it answered; the
        static check's result when one is due (every ``static_period_s``), else None."""
        self.newest_ns = max(self.newest_ns, t_ns)
        self.load.update(t_ns / 1e9, tau, nu)
        if t_ns < self._next_static_ns or not self.load.ready:
            return None
        self._next_static_ns = t_ns + round(self.config.static_period_s * 1e9)
        self.static_result = self.static.check(self.load.path(self.config.load_lead_s))
        return self.static_result

    def set_in_use(self, names: list[str]) -> None:
        """The thrusters the allocator uses now: the cases are the failures of one more."""
        if sorted(names) != self._in_use:
            self._in_use = sorted(names)
            c = self.config
            self.static = StaticCheck(in_use_only(self.vessel, names), c.static_margin, c.min_load_fraction)

    def take_snapshot(self, snap: LoopSnapshot) -> None:
        refused = self.cuts.refused
        cut = self.cuts.take(snap, self.newest_ns)
        if cut is None:
            if self.cuts.refused != refused:  # this snapshot was refused (not merely a cut still incomplete)
                self._no_verdict(self.cuts.why)
            return
        if self._job is not None:
            if self._waiting is not None:
                self.skipped += 1
                self.skipped_ns = self._waiting.t_ns
            self._waiting = cut
            self.dynamic.late = True
            return
        self._start(cut)

    # --- the dynamic updates ------------------------------------------------------
    def _no_verdict(self, why: str) -> None:
        self.dynamic = DynamicUpdate(state=f"no verdict: {why}", late=self.dynamic.late)

    def _start(self, cut: Cut) -> None:
        if self._submit is None:
            return
        if not self.load.ready:
            self._no_verdict("the load estimate is not ready (two load windows from the start)")
            return
        load = self.load.path(self.config.load_lead_s)
        tasks = update_tasks(
            cut.snapshots,
            self.static.cases,
            self.config.detection_list(),
            self.config.horizon_s,
            self.limits,
            load,
            self.config.cpu_share,
        )
        futures = [self._submit(predict, *task) for task in tasks]
        self._job = _Job(cut, futures, time.monotonic(), load)
        if self.dynamic.state != VERDICT:
            self._no_verdict(f"the update of the cut after t = {cut.t_ns / 1e9:.3f} s is running")

    def poll(self) -> bool:
        """Collect a finished update (True: the verdicts changed) and start the waiting cut."""
        changed = self._expire()
        job = self._job
        if job is None or not all(f.done() for f in job.futures):
            return changed
        self._job = None
        self.analysed += 1
        reasons = [why for f in job.futures if (why := self._failed(f)) is not None]
        if reasons:
            self._no_verdict(f"the update of the cut after t = {job.cut.t_ns / 1e9:.3f} s failed: {reasons[0]}")
        else:
            self.dynamic = DynamicUpdate(
                job.cut.t_ns,
                worst_by_case([f.result() for f in job.futures]),
                VERDICT,
                self._waiting is not None,
                time.monotonic() - job.started_s,
                job.load,
            )
        if self._waiting is not None:
            said = self.dynamic
            waiting, self._waiting = self._waiting, None
            self._start(waiting)
            if reasons:
                self.dynamic = said  # why the last update gave nothing, until the next one does
        return True

    def _expire(self) -> bool:
        """A verdict of a cut older than ``max_cut_age_s`` goes: no verdict rather than an old one."""
        d = self.dynamic
        if d.state == VERDICT and d.cut_ns is not None and self.newest_ns - d.cut_ns > self.cuts.max_age_ns:
            self._no_verdict(f"the last verdict (cut after t = {d.cut_ns / 1e9:.3f} s) is stale")
            return True
        return False

    @property
    def dynamic_age_s(self) -> float:
        d = self.dynamic
        return math.nan if d.cut_ns is None else (self.newest_ns - d.cut_ns) / 1e9

    @property
    def busy(self) -> bool:
        return self._job is not None
