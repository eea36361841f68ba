"""consequence_analysis's configuration: every parameter with its default, written once (``marine_common.configs``)."""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.configs import param
from marine_operator.guidance.config import LimitParameters

DETECTIONS = ("announced", "detected")  # how the allocator may learn of a failure (dynamic_check.py)
# The workers' CPU share in a lockstep run (docs/consequence.md): on two cores a process that computes
# beside the lockstep graph, even at the idle priority, slows it by 30 %; the workers at a quarter
# share slowed it by 14 %, at a tenth by 6 % (the static check's 5 % included).
LOCKSTEP_CPU_SHARE = 0.1


@dataclass(frozen=True)
class ConsequenceConfig(LimitParameters):
    """consequence_analysis parameters: what the worst single failure would do now (docs/consequence.md)."""

    vessel_file: str = param("", "The allocator's vessel description ('' the default): thrusters, hull model, groups")
    static_period_s: float = param(1.0, "Sim seconds between two static checks (one /consequence each)")
    load_window_s: float = param(10.0, "Time constant of the load estimate's low-pass filters (s)")
    load_lead_s: float = param(
        30.0, "Sim seconds the load is followed along its trend: until the next answer is in and its transient over"
    )
    static_margin: float = param(1.0, "A case alarms when its lambda* is below this multiple of the load")
    min_load_fraction: float = param(
        0.001, "A load below this fraction of the intact vessel's capability in its direction has no direction"
    )
    dynamic_period_s: float = param(
        10.0, "Sim seconds between the loop's snapshots, so between two dynamic updates; 0: no dynamic check"
    )
    horizon_s: float = param(60.0, "Sim seconds each dynamic run looks ahead")
    detections: str = param(
        " ".join(DETECTIONS), "How the allocator learns of the failure: announced, detected or both"
    )
    workers: int = param(2, "Local worker processes for the dynamic runs (when no scheduler is given)")
    scheduler: str = param("", "A Dask scheduler's address (tcp://HOST:PORT) for the dynamic runs; '': local pool")
    cpu_share: float = param(
        1.0, "Fraction of wall time each dynamic run computes, in (0, 1]; below 1 it rests between its steps"
    )
    max_cut_age_s: float = param(30.0, "A cut further than this behind the newest measurement is refused as stale (s)")

    def detection_list(self) -> tuple[str, ...]:
        return tuple(self.detections.split())
