"""The cuts a dynamic check starts from: the three loop nodes' snapshots of one step, checked.

A cut is complete when every loop node's snapshot of the same step is in. It
is refused, with the reason, when a snapshot does not decode or restore
(another vessel, non-finite state: ``marine_common.snapshot``) or when the
cut is further than ``max_age_s`` behind the newest measurement (stale).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from marine_common.ros.graph_nodes import LOOP_NODES
from marine_common.snapshot import LoopSnapshot, SnapshotError, check_snapshot


@dataclass
class Cut:
    t_ns: int  # the step the cut follows
    snapshots: dict[str, LoopSnapshot] = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        return all(n in self.snapshots for n in LOOP_NODES)


class CutAssembler:
    """Snapshots in, complete cuts out; ``refused`` counts what was refused, ``why`` the last reason."""

    def __init__(self, max_age_s: float, finite: dict[str, tuple[str, ...]], vessel_hash: str) -> None:
        self.max_age_ns = round(max_age_s * 1e9)
        self.finite = finite  # node -> the state paths that must be finite (each loop's FINITE)
        self.vessel_hash = vessel_hash  # the allocator's vessel as the analysis knows it
        self._open: dict[int, Cut] = {}
        self.refused = 0
        self.why = ""

    def take(self, snap: LoopSnapshot, newest_ns: int) -> Cut | None:
        """The cut ``snap`` completes, or None (incomplete, or refused: ``why`` says)."""
        try:
            if snap.node not in LOOP_NODES:
                raise SnapshotError(f"a snapshot of {snap.node!r}, not a loop node")
            check_snapshot(snap, snap.node, self.finite.get(snap.node, ()))
            if snap.node == "thrust_allocator" and snap.vessel_hash != self.vessel_hash:
                raise SnapshotError(
                    f"thrust_allocator: from another vessel (hash {snap.vessel_hash}, "
                    f"the analysis's {self.vessel_hash})"
                )
            if newest_ns - snap.t_ns > self.max_age_ns:
                raise SnapshotError(
                    f"stale: the cut after t = {snap.t_ns / 1e9:.3f} s is {(newest_ns - snap.t_ns) / 1e9:.1f} s old"
                )
        except SnapshotError as exc:
            self._refuse(snap.t_ns, str(exc))
            return None
        cut = self._open.setdefault(snap.t_ns, Cut(snap.t_ns))
        cut.snapshots[snap.node] = snap
        for old in [t for t in self._open if t < snap.t_ns - self.max_age_ns]:
            del self._open[old]  # never completed: a snapshot lost or refused
        if not cut.complete:
            return None
        del self._open[snap.t_ns]
        return cut

    def _refuse(self, t_ns: int, why: str) -> None:
        self.refused += 1
        self.why = why
        self._open.pop(t_ns, None)  # the rest of that cut cannot make it whole
