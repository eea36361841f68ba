"""From a run folder's bag to metrics.json, the figures and a short table."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from marine_bringup.analysis import metrics as m
from marine_bringup.analysis.bag import (
    LOOP_TOPICS,
    last_diagnostics,
    last_diagnostics_from_end,
    message_counts,
    read_bag_or_recover,
    run_arrays,
)
from marine_bringup.analysis.bag_recovery import BagError
from marine_bringup.scenarios.scenario import read_params_file
from marine_common.atomic_file import write_atomically
from marine_common.configs import from_mapping
from marine_common.ros.conversions import stamp_to_ns
from marine_common.ros.graph_nodes import ALLOCATOR, CONTROLLER, GUIDANCE, LOOP_NODES, NODES
from marine_common.ros.graph_nodes import CONSEQUENCE as CONSEQUENCE_NODE
from marine_common.ros.health import FINAL_KEY, alarms_in
from marine_common.ros.publisher_watch import FOREIGN_KEY, foreign_fields, other_sources
from marine_common.ros.topics import ALLOCATION_CAPACITY, CONSEQUENCE, CONTROLLER_STATE, DIAGNOSTICS
from marine_common.tracking_windows import windows_from_values
from marine_common.vessel import Vessel, load_vessel_file
from marine_operator.guidance.limits import limits_with
from marine_sim.config import SimConfig
from marine_sim.disturbance import make_disturbance
from marine_sim.dynamics import HullModel
from marine_sim.plant import sea_of
from thrust_allocator.supervision.delivery import PLAN_NOT_DELIVERED, UNDELIVERED_STEPS


def effective_params(run_dir: Path, node: str) -> dict[str, Any]:
    """The node's parameters as the run passed them (base file, then the run's overrides)."""
    values: dict[str, Any] = {}
    for name in (f"{node}.yaml", f"{node}.run.yaml"):
        path = run_dir / "params" / name
        if path.is_file():
            values.update(read_params_file(path))
    return values


def effective_config(run_dir: Path, node: str) -> Any:
    """The node's config dataclass (``graph_nodes``) of the run: :func:`effective_params`, with the
    config's defaults for what they do not set."""
    return from_mapping(NODES[node].load_config_class(), effective_params(run_dir, node))


def current_series(sim_params: dict[str, Any], steps: int) -> np.ndarray:
    """The plant's current (north, east) m/s over each of its first ``steps`` steps, (steps, 2):
    the seeded processes of ``marine_sim.current`` replayed from the run's parameters."""
    from marine_sim.plant import current_of

    config = from_mapping(SimConfig, sim_params)
    current, dt = current_of(config), config.dt
    out = np.empty((steps, 2))
    for k in range(steps):
        out[k] = current.velocity_ned()
        current.advance(dt)
    return out


def true_f(arrays: dict[str, Any], sim_params: dict[str, Any], vessel: Vessel) -> tuple[np.ndarray, np.ndarray] | None:
    """(t, f) of paper eq. (15) from the recorded state, with marine_sim's model, disturbance,
    current (as the added disturbance ``HullModel.current_force``) and the sea's load (``sea.py``,
    taken at each step's start as the plant takes it)."""
    if "state_t" not in arrays or "odom_t" not in arrays:
        return None
    config = from_mapping(SimConfig, sim_params)
    hull = HullModel(vessel.rigid_body)
    disturbance = make_disturbance(config.disturbance, np.array(config.disturbance_constant))
    t_odom = np.round(arrays["odom_t"] * 1e9).astype(np.int64)
    t_state = np.round(arrays["state_t"] * 1e9).astype(np.int64)
    common, i_odom, i_state = np.intersect1d(t_odom, t_state, return_indices=True)
    still = config.current == "none"
    sea = sea_of(config, vessel)
    if not still:
        dt_ns = round(config.dt * 1e9)
        step_of = common // dt_ns  # the plant's step that starts at each stamp
        water = current_series(sim_params, int(step_of.max()) + 1 if common.size else 0)
    f = np.empty((common.size, 3))
    for k, (io, is_) in enumerate(zip(i_odom, i_state, strict=True)):
        eta, nu = arrays["eta"][io], arrays["nu"][io]
        delta = np.array(disturbance(common[k] / 1e9))
        if not still:
            delta = delta + hull.current_force(eta[2], nu, tuple(water[step_of[k]]))
        if sea is not None:  # a load pushes; Delta opposes (paper eq. (3))
            delta = delta - sea.load(common[k] / 1e9, eta[2], nu)
        f[k] = hull.true_f(arrays["state_eta_c_dot"][is_], arrays["state_eta_c_ddot"][is_], eta[2], nu[2], nu, delta)
    return common / 1e9, f


# What a quick report (a run stopped by the user) decodes: the tracking windows and the counts.
QUICK_TOPICS = (CONTROLLER_STATE.name, DIAGNOSTICS.name)


def plant_faults(sim_params: dict[str, Any], vessel: Vessel) -> list[tuple[float, str]]:
    """(sim time s, thruster) of each fault of the plant's thrusters (not a recovery), in time order."""
    from marine_common.timed_events import parse_events
    from marine_sim.faults import FAULT_ACTIONS

    events = parse_events(from_mapping(SimConfig, sim_params).fault_events, FAULT_ACTIONS, vessel.thruster_names)
    return sorted((e.t_s, e.thruster) for e in events if e.action != "recover")


def taken_out_after(capacities: list[tuple[int, Any]], t_fault: float, thruster: str) -> float | None:
    """Seconds from a fault to when the allocator's capacity (/allocation_capacity, each holding from
    its stamp on) no longer has the thruster in use: 0 when it is out at the step of the fault (announced
    for it, or out before); None if it never goes out."""
    stamped = [(stamp_to_ns(c.header.stamp) / 1e9, c) for _, c in capacities]
    holding = [c for t, c in stamped if t <= t_fault + 1e-9]
    if holding and thruster not in holding[-1].thrusters_in_use:
        return 0.0
    for t, capacity in stamped:
        if t > t_fault + 1e-9 and thruster not in capacity.thrusters_in_use:
            return round(t - t_fault, 9)
    return None


def count_metrics(recorded: dict[str, int], diagnostics: dict[str, dict[str, str]], damaged: bool) -> dict[str, Any]:
    """Messages recorded, published (each node's last /diagnostics), lost (None for a ``damaged``
    bag: its last counts predate the cut), inputs rejected and node events."""
    published: dict[str, int] = {}
    # Topics counted by a node whose last count in the bag is not its final one (a node killed, or
    # its count at shutdown not recorded): published since, so their loss is not known.
    unfinished: set[str] = set()
    rejected: dict[str, int] = {}
    events: dict[str, dict[str, int]] = {}
    for node, values in diagnostics.items():
        final = values.get(FINAL_KEY) == "true"
        for key, value in values.items():
            if key.startswith("published."):
                topic = key[len("published.") :]
                published[topic] = published.get(topic, 0) + int(value)
                if not final:
                    unfinished.add(topic)
            elif key.startswith("events."):
                events.setdefault(node, {})[key[len("events.") :]] = int(value)
        rejected[node] = int(values.get("rejected_total", 0))
    foreign = {n: foreign_fields(v) for n, v in diagnostics.items() if n in LOOP_NODES and v.get(FOREIGN_KEY)}
    # A topic a stranger or an allowed second source published on: its count in the bag holds
    # their messages too.
    others = {t for node, values in diagnostics.items() if node in LOOP_NODES for t in other_sources(values)}
    known = set(published) - unfinished - others
    since = [f["since_s"] for f in foreign.values() if f["since_s"] is not None]
    return {
        "messages_recorded": {t: recorded.get(t, 0) for t in sorted(set(recorded) | set(LOOP_TOPICS))},
        "messages_published": dict(sorted(published.items())),
        "messages_lost": None
        if damaged
        # A loop topic whose publisher's final counts never came (its /diagnostics did not reach the
        # bag, or it was killed): None, not known, rather than left out or negative.
        else {t: published[t] - recorded.get(t, 0) if t in known else None for t in LOOP_TOPICS},
        "rejected_inputs": rejected,
        "node_events": events,
        "foreign_publishers": foreign,
        "contaminated_from_s": (min(since) if since else 0.0) if foreign else None,
        "plan_not_delivered": undelivered(events.get(ALLOCATOR, {}), diagnostics.get(ALLOCATOR, {})),
    }


def undelivered(events: dict[str, int], values: dict[str, str]) -> dict[str, Any]:
    """The allocator's delivery check over the run (thrust_allocator/supervision/delivery.py): the stretches whose
    plan was not delivered, their steps, and the alarm still in force at the end (None: none)."""
    return {
        "stretches": events.get(PLAN_NOT_DELIVERED, 0),
        "steps": events.get(UNDELIVERED_STEPS, 0),
        "at_end": alarms_in(values).get(PLAN_NOT_DELIVERED),
    }


def real_time_factor(recorder_closed: dict | None) -> float | None:
    if recorder_closed and recorder_closed.get("clock_wall_span_s"):
        return recorder_closed["clock_span_s"] / recorder_closed["clock_wall_span_s"]
    return None


STOPPED_NOTE = "stopped run: tracking windows and counts only; scripts/plot_run.py makes the rest"


def stopped_run_metrics(bag_dir: Path, recorder_closed: dict | None) -> dict[str, Any] | None:
    """The metrics of a run stopped by the user, in a time that does not grow with the run: the
    tracking windows from the controller's running sums in its last /diagnostics
    (``marine_common.tracking_windows``), the counts from the bag's index. None when the bag is
    not closed or the controller published no sums: :func:`compute_metrics` decodes the bag then."""
    from mcap.exceptions import McapError
    from rosbags.highlevel import AnyReaderError

    try:
        recorded = message_counts(bag_dir)
        diagnostics = last_diagnostics_from_end(bag_dir, LOOP_NODES)
    except (AnyReaderError, FileNotFoundError, McapError, BagError):
        return None
    tracking = windows_from_values(diagnostics.get(CONTROLLER, {}))
    if tracking is None:
        return None
    windows, final_error = tracking
    return {
        "windows": windows,
        "final_position_error_m": final_error,
        "real_time_factor": real_time_factor(recorder_closed),
        **count_metrics(recorded, diagnostics, damaged=False),
        "partial": STOPPED_NOTE,
    }


def compute_metrics(
    bag_dir: Path, run_dir: Path | None = None, recorder_closed: dict | None = None, quick: bool = False
) -> tuple[dict[str, Any], dict[str, Any]]:
    """(metrics, arrays) of a bag; ``run_dir`` holds the run's params/ (defaults otherwise).

    ``quick``: a stopped run's metrics (:func:`stopped_run_metrics`, no arrays), or where those
    cannot be had, decode only :data:`QUICK_TOPICS` (windows, counts, losses, rejections);
    ``scripts/plot_run.py`` makes the full metrics and figures later."""
    if quick:
        stopped = stopped_run_metrics(bag_dir, recorder_closed)
        if stopped is not None:
            return stopped, {}
    run_dir = run_dir if run_dir is not None else bag_dir.parent
    messages, recorded, recovery = read_bag_or_recover(bag_dir, QUICK_TOPICS if quick else None)
    sim_params = effective_params(run_dir, "marine_sim")
    vessel = load_vessel_file(from_mapping(SimConfig, sim_params).vessel_file)
    arrays = run_arrays(messages, vessel.thruster_names)
    out: dict[str, Any] = {}
    if recovery is not None:
        out["bag"] = {**recovery.as_dict(), "note": recovery.summary()}
    if "state_t" in arrays:
        t, position, heading = m.tracking_errors(arrays)
        out["windows"] = m.window_metrics(t, position, heading)
        faults = plant_faults(sim_params, vessel)
        arrays["fault_t"] = sorted({ft for ft, _ in faults})
        out["fault_windows"] = []
        for ft, thruster in faults:
            window = {"thruster": thruster, **m.fault_windows(t, position, heading, ft)}
            if ALLOCATION_CAPACITY.name in messages:
                window["taken_out_after_s"] = taken_out_after(messages[ALLOCATION_CAPACITY.name], ft, thruster)
            out["fault_windows"].append(window)
        out["settling_time_s"] = m.settling_times(t, position)
        out["final_position_error_m"] = float(position[-1]) if position.size else None
    out["real_time_factor"] = real_time_factor(recorder_closed)
    out.update(count_metrics(recorded, last_diagnostics(messages), damaged=recovery is not None))
    if quick:
        out["partial"] = STOPPED_NOTE
        return out, arrays
    out.update(m.allocation_metrics(arrays))
    out.update(m.applied_against_planned(arrays))
    out["thrusters"] = m.thruster_metrics(arrays)
    out["setpoint_region_violation_max_n"] = m.setpoint_region_violation(arrays, vessel)
    sheet = run_score_sheet(run_dir, arrays, messages, vessel)
    if sheet is not None:
        out["score_sheet"] = sheet.as_dict()
    consequence_report(out, arrays, messages, run_dir, vessel)
    f = true_f(arrays, sim_params, vessel)
    if f is not None:
        arrays["true_f_t"], arrays["true_f"] = f
        t_state = np.round(arrays["state_t"] * 1e9).astype(np.int64)
        _, _, idx = np.intersect1d(np.round(f[0] * 1e9).astype(np.int64), t_state, return_indices=True)
        out["nn_approximation"] = m.approximation_error(f[0], arrays["state_f_hat"][idx], f[1])
    return out, arrays


def consequence_report(out: dict, arrays: dict, messages: dict, run_dir: Path, vessel: Vessel) -> None:
    """The consequence analysis's metrics and figure data, when the run had one (--consequence)."""
    if not messages.get(CONSEQUENCE.name):
        return
    analyses = [msg for _, msg in messages[CONSEQUENCE.name]]
    out["consequence"], arrays["consequence"] = m.consequence_metrics(analyses)
    limits = effective_config(run_dir, CONSEQUENCE_NODE)
    arrays["consequence_limit_m"] = limits_with(vessel.scale, limits.limits_given()).position_alarm_m


def run_score_sheet(run_dir: Path, arrays: dict[str, Any], messages: dict[str, Any], vessel: Vessel) -> Any:
    """The score sheet of a run (``analysis/score.py``) with its guidance parameters."""
    from marine_bringup.analysis.score import score_sheet
    from marine_operator.guidance.consequence_reading import reading_of

    announced = messages.get(ALLOCATION_CAPACITY.name, [])
    capacities = [(stamp_to_ns(m.header.stamp) / 1e9, list(m.thrusters_in_use)) for _, m in announced]
    answers = [reading_of(m, stamp_to_ns(m.header.stamp) / 1e9) for _, m in messages.get(CONSEQUENCE.name, [])]
    answers.sort(key=lambda r: r.t_s)
    return score_sheet(arrays, sorted(capacities), vessel, effective_config(run_dir, GUIDANCE), answers)


def score_lines(sheet: dict[str, Any]) -> list[str]:
    from marine_operator.guidance.score_sheet import ScoreSheet

    return ScoreSheet(**sheet).lines()


def summary_table(metrics: dict[str, Any]) -> str:
    """The console summary of a run's metrics: tracking windows, faults, allocation, thrusters, counts."""
    lines = [f"damaged bag: {metrics['bag']['note']}"] if "bag" in metrics else []
    lines.append("window        RMS pos [mm]  max pos [mm]  RMS heading [deg]")
    for w in metrics.get("windows", []):
        lines.append(
            f"{w['t0']:5.0f}-{w['t1']:<6.0f}  {w['rms_position_error_m'] * 1e3:12.3f}  "
            f"{w['max_position_error_m'] * 1e3:12.3f}  {w['rms_heading_error_deg']:17.4f}"
        )
    lines += [_fault_line(fault) for fault in metrics.get("fault_windows", [])]
    rtf = metrics.get("real_time_factor")
    lines.append(f"real-time factor: {rtf:.2f}" if rtf else "real-time factor: n/a")
    lines += _allocation_lines(metrics)
    for th in metrics.get("thrusters", []):
        lines.append(
            f"{th['name']:>15}: force [{th['force_min_n']:6.2f}, {th['force_max_n']:6.2f}] N, angle "
            f"[{th['angle_min_deg']:6.1f}, {th['angle_max_deg']:6.1f}] deg, modes {th['mode_counts']}"
        )
    violation = metrics.get("setpoint_region_violation_max_n")
    lines.append(
        "setpoint region violation (checked against the vessel file): "
        + (f"{violation:.2e} N" if violation is not None else "not computed (scripts/plot_run.py computes it)")
    )
    lines.append("messages lost: " + _losses_text(metrics.get("messages_lost", {})))
    if metrics.get("foreign_publishers"):
        lines.append(
            f"FOREIGN PUBLISHERS on the loop, results contaminated from t = {metrics['contaminated_from_s']:.2f} s: "
            + "; ".join(f"{f['publishers']} (seen by {node})" for node, f in metrics["foreign_publishers"].items())
        )
    undelivered_plan = metrics.get("plan_not_delivered") or {}
    if undelivered_plan.get("stretches"):
        lines.append(
            f"PLAN NOT DELIVERED: {undelivered_plan['stretches']} stretch(es), {undelivered_plan['steps']} steps "
            "(/applied_wrench against the plan, thrust_allocator)"
            + (f"; at the end: {undelivered_plan['at_end']}" if undelivered_plan.get("at_end") else "")
        )
    if metrics.get("nn_approximation"):
        lines.append(
            f"NN f_hat vs true f (t >= 30 s): relative RMS error "
            f"{metrics['nn_approximation']['relative_rms_error']:.3%}"
        )
    if metrics.get("score_sheet"):
        lines.append("score sheet (limits: docs/pilot.md):")
        lines += [f"  {line}" for line in score_lines(metrics["score_sheet"])]
    lines.append(f"rejected inputs: {metrics.get('rejected_inputs')}")
    return "\n".join(lines)


def _fault_line(fault: dict[str, Any]) -> str:
    """One thruster fault: the tracking before and after it, whether the ship holds, when it was out."""
    parts = []
    for key, label in (("before", "before"), ("after_20_s", "20 s after"), ("from_40_s", "from 40 s after")):
        w = fault[key]
        if w is not None:
            parts.append(
                f"{label} RMS {w['rms_position_error_m'] * 1e3:.1f} / max {w['max_position_error_m'] * 1e3:.1f} mm"
            )
    verdict = {True: "holds", False: "does not hold", None: "hold not known"}[fault["holds"]]
    taken = ""
    if "taken_out_after_s" in fault:
        after = fault["taken_out_after_s"]
        taken = "; the allocator never stopped using it" if after is None else f"; out of the QPs after {after:.2f} s"
    return (
        f"{fault.get('thruster', 'thruster')} fault at t = {fault['t_fault_s']:g} s: {'; '.join(parts)}; {verdict}"
        + taken
    )


def _allocation_lines(metrics: dict[str, Any]) -> list[str]:
    """Combinations, slack and solve times, thrust limits binding, settling."""
    lines = []
    if "combination_usage" in metrics:
        lines.append(f"combinations used (Table 3): {metrics['combination_usage']}")
        lines.append(
            f"max slack |S|: {metrics['max_slack']:.4f}; allocation solve time median "
            f"{metrics['allocation_solve_time_us']['median']:.0f} us, p99 "
            f"{metrics['allocation_solve_time_us']['p99']:.0f} us"
        )
    if "limit_binding_fraction" in metrics:
        last = metrics["limit_binding_last_s"]
        lines.append(
            f"thrust limits bound on {metrics['limit_binding_fraction']:.1%} of the steps"
            + (f", last at t = {last:.2f} s" if last is not None else "")
        )
    settle = metrics.get("settling_time_s", {})
    if settle:
        bands = (f"{band} from t = {t:.1f} s" if t is not None else f"{band}: never" for band, t in settle.items())
        lines.append("position error settled inside " + ", ".join(bands))
    return lines


def _losses_text(lost: dict[str, int | None] | None) -> str:
    if lost is None:
        return "not known (the bag was cut before the nodes' last counts)"
    unknown = [t for t, n in lost.items() if n is None]
    known = {t: n for t, n in lost.items() if n is not None}
    text = "none" if known and not any(known.values()) else str(known)
    if unknown:
        text += (
            f"; not known for {', '.join(unknown)} (another publisher on it besides the graph's, or its "
            "publisher's final count did not reach the bag)"
        )
    return text


@dataclass(frozen=True)
class RunRecord:
    """What the orchestrator knows of a run that the bag does not hold."""

    scenario: str
    mode: str
    duration_s: float
    runtime: str
    executor: str
    domain_id: int | None
    exit_code: int
    result: str
    recorder_closed: dict | None = None


def write_report(run_dir: Path, record: RunRecord, plots: bool = True, quick: bool = False) -> dict[str, Any]:
    """metrics.json (and the figures unless ``plots`` is false) of a run folder (``quick``: see
    :func:`compute_metrics`)."""
    metrics, arrays = compute_metrics(run_dir / "bag", run_dir, record.recorder_closed, quick)
    metrics["run"] = {k: v for k, v in asdict(record).items() if k != "recorder_closed"}
    write_atomically(run_dir / "metrics.json", json.dumps(metrics, indent=2))
    if plots:
        from marine_bringup.analysis.plots import write_figures

        write_figures(arrays, run_dir / "plots", title=record.scenario)
    return metrics
