"""Every consequence analysis of a recorded run done again from its bag (``scripts/consequence.py``).

The bag holds the loop nodes' snapshots (/snapshot/*), the motion the load
estimate takes (/odom, /applied_wrench), and what the node said
(/consequence). Each complete cut is analysed again: with the load the node's
runs held where it analysed that cut (``dynamic_load``), so the redone
verdicts must equal the node's to the digit; with the load estimated from the
bag's motion up to the cut where it did not (a cut it skipped).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from marine_bringup.consequence.cuts import Cut
from marine_bringup.consequence.dynamic_check import Limits, Prediction, predict, update_tasks
from marine_bringup.consequence.load_estimate import LoadEstimate, LoadPath
from marine_bringup.consequence.static_check import StaticCheck, StaticResult
from marine_common.ros.conversions import odometry_velocity, stamp_to_ns, wrench_to_array
from marine_common.ros.graph_nodes import LOOP_NODES
from marine_common.ros.snapshot_msg import snapshot_of
from marine_common.thruster_health import in_use_only
from marine_common.vessel import Vessel

TOPICS = ("/odom", "/applied_wrench", "/allocation_capacity", "/consequence", *(f"/snapshot/{n}" for n in LOOP_NODES))


@dataclass
class RedoneCut:
    t_s: float  # the step the cut follows (s)
    load: LoadPath  # the load the runs held (N, N, Nm)
    load_source: str  # "recorded" (the node's runs held it) or "estimated" (from the bag's motion)
    static: StaticResult
    predictions: list[Prediction]
    recorded: dict[str, Any]  # the node's verdicts of this cut by case (marine_msgs/ConsequenceCase), if any


def complete_cuts(messages: dict[str, list]) -> list[Cut]:
    """The bag's cuts with every loop node's snapshot, in time order."""
    cuts: dict[int, Cut] = {}
    for node in LOOP_NODES:
        for _, msg in messages.get(f"/snapshot/{node}", []):
            snap = snapshot_of(msg)
            cuts.setdefault(snap.t_ns, Cut(snap.t_ns)).snapshots[node] = snap
    return [cuts[t] for t in sorted(cuts) if cuts[t].complete]


def motion_loads(
    messages: dict[str, list], vessel: Vessel, window_s: float, lead_s: float, at_ns: list[int]
) -> dict[int, LoadPath]:
    """The load estimate (``load_estimate.py``) fed the bag's motion as the node takes it, its path
    ``lead_s`` ahead read at the first step at or after each time of ``at_ns``."""
    nu_by_stamp = {stamp_to_ns(m.header.stamp): odometry_velocity(m) for _, m in messages.get("/odom", [])}
    estimate, out, pending = LoadEstimate(vessel, window_s), {}, sorted(at_ns)
    for _, m in messages.get("/applied_wrench", []):
        t_ns = stamp_to_ns(m.header.stamp)
        nu = nu_by_stamp.get(t_ns)
        if nu is None:
            continue
        estimate.update(t_ns / 1e9, wrench_to_array(m.wrench), nu)
        while pending and t_ns >= pending[0]:
            out[pending.pop(0)] = estimate.path(lead_s)
    return out


def in_use_at(messages: dict[str, list], t_ns: int, names: tuple[str, ...]) -> list[str]:
    """The thrusters in use at ``t_ns`` by the bag's /allocation_capacity."""
    now = list(names)
    for _, m in messages.get("/allocation_capacity", []):
        if stamp_to_ns(m.header.stamp) <= t_ns:
            now = list(m.thrusters_in_use)
    return now


def redo(
    messages: dict[str, list],
    vessel: Vessel,
    config: Any,
    limits: Limits,
    run: Callable[..., list[Prediction]] | None = None,
) -> list[RedoneCut]:
    """Every complete cut of ``messages`` (read_bag of ``TOPICS``) analysed again (module docstring).
    ``run(tasks)`` runs the prediction tasks (``predict``'s arguments each; default: here, in turn)."""
    cuts = complete_cuts(messages)
    recorded: dict[int, Any] = {}
    for _, m in messages.get("/consequence", []):
        if m.dynamic_cut_s >= 0.0 and m.dynamic_state == "verdict":
            recorded.setdefault(round(m.dynamic_cut_s * 1e9), m)
    estimated = motion_loads(messages, vessel, config.load_window_s, config.load_lead_s, [c.t_ns for c in cuts])
    run = run or (lambda tasks: [predict(*t) for t in tasks])
    out = []
    for cut in cuts:
        node_msg = recorded.get(cut.t_ns)
        if node_msg is not None:
            load = LoadPath(
                np.array(node_msg.dynamic_load, dtype=float),
                np.array(node_msg.dynamic_load_rate, dtype=float),
                node_msg.dynamic_load_lead_s,
            )
            source = "recorded"
        elif cut.t_ns in estimated:
            load, source = estimated[cut.t_ns], "estimated"
        else:
            continue  # after the last controller step: no load
        now = in_use_only(vessel, in_use_at(messages, cut.t_ns, vessel.thruster_names))
        check = StaticCheck(now, config.static_margin, config.min_load_fraction)
        tasks = update_tasks(cut.snapshots, check.cases, config.detection_list(), config.horizon_s, limits, load)
        cases = {c.name: c for c in node_msg.cases} if node_msg is not None else {}
        out.append(RedoneCut(cut.t_ns / 1e9, load, source, check.check(load), run(tasks), cases))
    return out
