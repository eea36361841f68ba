"""The numbers of a run, from the recorded signals (pure: numpy arrays in, dict out)."""

from __future__ import annotations

import math
from collections import Counter
from typing import Any

import numpy as np

from marine_common.actuator_model import mode_changes
from marine_common.finite import finite_or_none
from marine_common.frames import wrap_angles
from marine_common.tracking_windows import WINDOWS_S, reported_span, window_summary
from marine_common.vessel import Vessel
from thrust_allocator.status import STATUS_NAMES

SETTLING_BANDS_M = (0.01, 0.001)  # position error bands of the settling times


def tracking_errors(arrays: dict[str, Any]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, position error m, heading error rad) of the plant's pose (/odom) against the reference
    (/controller_state eta_d) at the stamps both have. Without /odom, the pose the controller
    measured (its state's eta, the same odometry) stands in."""
    if "odom_t" not in arrays:
        eta, eta_d = arrays["state_eta"], arrays["state_eta_d"]
        position = np.hypot(eta[:, 0] - eta_d[:, 0], eta[:, 1] - eta_d[:, 1])
        return arrays["state_t"], position, wrap_angles(eta[:, 2] - eta_d[:, 2])
    t_odom, t_state = arrays["odom_t"], arrays["state_t"]
    common, i_odom, i_state = np.intersect1d(
        np.round(t_odom * 1e9).astype(np.int64), np.round(t_state * 1e9).astype(np.int64), return_indices=True
    )
    eta, eta_d = arrays["eta"][i_odom], arrays["state_eta_d"][i_state]
    position = np.hypot(eta[:, 0] - eta_d[:, 0], eta[:, 1] - eta_d[:, 1])
    heading = wrap_angles(eta[:, 2] - eta_d[:, 2])
    return common / 1e9, position, heading


def window_metrics(
    t: np.ndarray, position: np.ndarray, heading: np.ndarray, windows: tuple = WINDOWS_S
) -> list[dict[str, float]]:
    """RMS and max errors (m, deg) over each window (t0, t1) s of ``windows`` (t1 None: to the end)."""
    end = float(t[-1]) if t.size else 0.0
    out = []
    for window in windows:
        span = reported_span(*window, end)
        if span is None:
            continue
        t0, t1 = span
        mask = (t >= t0) & (t <= t1)
        if not mask.any():
            continue
        p, h = position[mask], heading[mask]
        out.append(window_summary(t0, t1, int(p.size), float(np.sum(p**2)), float(np.max(p)), float(np.sum(h**2))))
    return out


# After a fault at t_f: the 20 s that follow, and from 40 s after to the end (the windows).
FAULT_AFTER_S, FAULT_SETTLED_S = 20.0, 40.0
# A vessel holds after a fault when its largest error from 40 s after the fault on is below this (m)
# and not above that of the 20 s after the fault (bounded, not growing): a fine-maneuvering margin of
# a tenth of the ellipse's smaller semi-axis (2 m).
HOLD_BOUND_M = 0.2


def fault_windows(t: np.ndarray, position: np.ndarray, heading: np.ndarray, fault_t: float) -> dict:
    """Errors before a fault at ``fault_t`` (s) (from 30 s on, after the initial transient), in the
    20 s after it and from 40 s after it to the end (None: the run ended first), and whether the
    vessel holds (None: not known, the run ended within 40 s of the fault)."""
    spans = {
        "before": (min(30.0, fault_t), fault_t),
        "after_20_s": (fault_t, fault_t + FAULT_AFTER_S),
        "from_40_s": (fault_t + FAULT_SETTLED_S, None),
    }
    out: dict = {"t_fault_s": fault_t}
    for key, span in spans.items():
        found = window_metrics(t, position, heading, (span,))
        out[key] = found[0] if found else None
    late, after = out["from_40_s"], out["after_20_s"]
    out["holds"] = (
        None
        if late is None or after is None
        else bool(
            late["max_position_error_m"] < HOLD_BOUND_M
            and late["max_position_error_m"] <= after["max_position_error_m"]
        )
    )
    return out


def settling_times(t: np.ndarray, position: np.ndarray) -> dict[str, float | None]:
    """Per band (m): the time (s) after which the position error stays inside it; None if it never does."""
    out: dict[str, float | None] = {}
    for band in SETTLING_BANDS_M:
        outside = np.nonzero(position > band)[0]
        first_inside = outside[-1] + 1 if outside.size else 0  # the first sample of the last stretch inside
        out[f"{band * 1e3:g}mm"] = float(t[first_inside]) if first_inside < t.size else None
    return out


MODE_CHANGES_AFTER_S = 20.0  # s: mode changes are also counted past the start's transient


# A step whose applied wrench is within this (N, Nm) of its plan delivered it (solver precision).
DELIVERED_TOL = 1e-6


def applied_against_planned(arrays: dict[str, Any]) -> dict[str, Any]:
    """RMS and largest |applied - planned| (N, Nm) over the steps after the first: /applied_wrench
    against /allocation_status tau_achieved of the same step (stamp). With /thruster_states: the
    steps answered in time (the command the thrusters followed answered the step) and late, and of
    the in-time ones, how many were delivered to ``DELIVERED_TOL`` and the largest gap."""
    if "applied_t" not in arrays or "alloc_t" not in arrays:
        return {}
    planned = {round(float(t) * 1e9): row for t, row in zip(arrays["alloc_t"], arrays["tau_achieved"], strict=True)}
    stamped = [
        (key, np.abs(row - planned[key]).max())
        for t, row in zip(arrays["applied_t"], arrays["applied_tau"], strict=True)
        if (key := round(float(t) * 1e9)) in planned
    ][1:]
    if not stamped:
        return {}
    gaps = np.array([g for _, g in stamped])
    out = {"rms": float(np.sqrt(np.mean(gaps**2))), "max": float(gaps.max()), "steps": gaps.size}
    if "states_t" in arrays:
        flags, commands = arrays["states_in_time"], arrays["states_command_ns"]
        in_time = {int(c) for c, ok in zip(commands, flags, strict=True) if ok}
        timely = np.array([g for key, g in stamped if key in in_time])
        out["answered_in_time"] = int(timely.size)
        out["answered_late"] = int(np.count_nonzero(~flags & arrays["states_commanded"]))
        out["in_time_delivered"] = int(np.count_nonzero(timely <= DELIVERED_TOL))
        out["in_time_max"] = float(timely.max()) if timely.size else None
    return {"applied_minus_planned": out}


def thruster_metrics(arrays: dict[str, Any]) -> list[dict[str, Any]]:
    out = []
    for name in arrays.get("thruster_names", []):
        th = arrays[f"thruster_{name}"]
        modes: dict[str, Any] = {}
        mode_array = np.array(th["mode"])
        for mode, steps in Counter(th["mode"]).items():
            sel = mode_array == mode
            modes[mode] = {
                "steps": int(steps),
                "force_min_n": float(th["force_n"][sel].min()),
                "force_max_n": float(th["force_n"][sel].max()),
                "angle_min_deg": float(th["angle_deg"][sel].min()),
                "angle_max_deg": float(th["angle_deg"][sel].max()),
            }
        changes = mode_changes(arrays["setpoint_t"], th["force_n"], th["region"])
        after = changes[changes > MODE_CHANGES_AFTER_S]
        out.append(
            {
                "name": name,
                "type": th["type"],
                # mode changes (a propeller's shaft reversals), counted on the setpoints
                # (actuator_model.mode_changes); after t = MODE_CHANGES_AFTER_S, past the start
                "mode_changes": int(changes.size),
                "mode_changes_after_20s": int(after.size),
                "shortest_between_mode_changes_after_20s_s": float(np.diff(after).min()) if after.size > 1 else None,
                "force_min_n": float(th["force_n"].min()),
                "force_max_n": float(th["force_n"].max()),
                "angle_min_deg": float(th["angle_deg"].min()),
                "angle_max_deg": float(th["angle_deg"].max()),
                "mode_counts": {m: v["steps"] for m, v in modes.items()},
                "modes": modes,
            }
        )
    return out


def setpoint_region_violation(arrays: dict[str, Any], vessel: Vessel) -> float:
    """Largest distance (N) of a recorded setpoint from the region piece it names, checked here
    against the vessel description, independently of the allocator's own report: the pair is
    rebuilt from the polar form a thruster takes (angle, force), and a Cartesian copy that
    disagrees with it counts as a violation too."""
    from marine_common.thruster_geometry import paper_angle_to_direction

    worst = 0.0
    for thruster in vessel.thrusters:
        th = arrays.get(f"thruster_{thruster.name}")
        if th is None:
            continue
        for piece, angle, force, copy in zip(
            th["region"].astype(int), th["angle_deg"], th["force_n"], th["u"], strict=True
        ):
            u = force * paper_angle_to_direction(float(angle))
            worst = max(worst, thruster.regions[piece].violation(u), float(np.abs(u - copy).max()))
    return worst


def approximation_error(t: np.ndarray, f_hat: np.ndarray, f_true: np.ndarray, after_s: float = 30.0) -> dict:
    """How well the network output tracks the true f of eq. (15) after the transient."""
    mask = t >= after_s
    if not mask.any():
        return {}
    diff = np.linalg.norm(f_hat[mask] - f_true[mask], axis=1)
    scale = np.linalg.norm(f_true[mask], axis=1)
    return {
        "after_s": after_s,
        "rms_error": float(math.sqrt(np.mean(diff**2))),
        "rms_true": float(math.sqrt(np.mean(scale**2))),
        "relative_rms_error": float(math.sqrt(np.mean(diff**2)) / max(math.sqrt(np.mean(scale**2)), 1e-12)),
        "per_axis_relative_rms_error": [
            float(
                math.sqrt(np.mean((f_hat[mask, i] - f_true[mask, i]) ** 2))
                / max(math.sqrt(np.mean(f_true[mask, i] ** 2)), 1e-12)
            )
            for i in range(3)
        ],
    }


START_S = 2.0  # s: the start's steps, timed apart (first solves, the transient's large errors)


def _distribution(us: np.ndarray) -> dict[str, float] | None:
    """p50, p99, p99.9 and max (us) of per-step times."""
    if us.size == 0:
        return None
    p50, p99, p999 = np.percentile(us, [50, 99, 99.9])
    return {"p50": float(p50), "p99": float(p99), "p99.9": float(p999), "max": float(us.max())}


def solve_timing(arrays: dict[str, Any]) -> dict[str, Any]:
    """The allocator's per-step wall and thread CPU time (us), over the first ``START_S`` and the rest."""
    t, out = arrays["alloc_t"], {}
    for name, part in (("first_2_s", t < START_S), ("rest", t >= START_S)):
        out[name] = {"steps": int(np.count_nonzero(part)), "wall_us": _distribution(arrays["solve_time_us"][part])}
        if "solve_cpu_time_us" in arrays:
            out[name]["cpu_us"] = _distribution(arrays["solve_cpu_time_us"][part])
    return out


def allocation_metrics(arrays: dict[str, Any]) -> dict[str, Any]:
    if "alloc_t" not in arrays:
        return {}
    usage = Counter(int(c) for c in arrays["combination"])
    times = arrays["solve_time_us"]
    out: dict[str, Any] = {
        "combination_usage": {str(k): int(v) for k, v in sorted(usage.items())},
        "max_slack": float(arrays["slack_norm"].max()),
        "max_abs_slack": [float(x) for x in np.abs(arrays["slack"]).max(axis=0)],
        "allocation_solve_time_us": {"median": float(np.median(times)), "p99": float(np.percentile(times, 99))},
        "allocation_timing": solve_timing(arrays),
        "allocator_max_region_violation_n": float(arrays["max_region_violation_n"].max()),
        "allocation_status_counts": {str(int(k)): int(v) for k, v in Counter(arrays["status"]).items()},
        # the same by name (thrust_allocator.status.STATUS_NAMES): "suboptimal" = not proven optimal
        "allocation_statuses": {
            STATUS_NAMES.get(int(k), str(int(k))): int(v) for k, v in sorted(Counter(arrays["status"]).items())
        },
    }
    if "limit_shortfall" in arrays:
        # Steps on which a thrust limit bound (a nonzero limit-caused shortfall), and the last one (s).
        binding = np.any(arrays["limit_shortfall"] != 0.0, axis=1)
        out["limit_binding_fraction"] = float(np.mean(binding))
        out["limit_binding_last_s"] = float(arrays["alloc_t"][binding][-1]) if binding.any() else None
    return out


def consequence_metrics(analyses: list[Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(metrics, timeline) of a run's /consequence messages (docs/consequence.md): each case's static
    margin and dynamic verdict over time, the first alarm of each check, the cuts analysed."""
    from marine_common.ros.conversions import stamp_to_ns

    static: dict[str, list] = {}
    dynamic: dict[str, list] = {}
    first_static = first_dynamic = None
    seen_cuts: set[float] = set()
    for msg in analyses:
        t = stamp_to_ns(msg.header.stamp) / 1e9
        if msg.static_alarm and first_static is None:
            first_static = t
        if msg.dynamic_alarm and first_dynamic is None:
            first_dynamic = t
        new_cut = msg.dynamic_state == "verdict" and msg.dynamic_cut_s not in seen_cuts
        if new_cut:
            seen_cuts.add(msg.dynamic_cut_s)
        for case in msg.cases:
            static.setdefault(case.name, []).append([t, finite_or_none(case.static_margin), bool(case.static_holds)])
            if new_cut and case.dynamic_known:
                dynamic.setdefault(case.name, []).append(
                    [msg.dynamic_cut_s, t, case.verdict, case.peak_position_m, case.peak_heading_deg, case.detection]
                )
    last = analyses[-1] if analyses else None
    metrics = {
        "first_static_alarm_s": first_static,
        "first_dynamic_alarm_s": first_dynamic,
        "cuts_analysed": int(last.cuts_analysed) if last else 0,
        "cuts_skipped": int(last.cuts_skipped) if last else 0,
        "cuts_refused": int(last.cuts_refused) if last else 0,
        "static_alarm_s": {n: _alarm_time(rows) for n, rows in static.items()},
        # per case: [cut s, reported s, verdict, peak position m, peak heading deg, detection] per update
        "dynamic_verdicts": dynamic,
    }
    return metrics, {"static": static, "dynamic": dynamic}


def _alarm_time(rows: list) -> float:
    """Seconds a case spent failing the static check (the messages come one static period apart)."""
    times = [r[0] for r in rows]
    period = float(np.median(np.diff(times))) if len(times) > 1 else 0.0
    return period * sum(1 for r in rows if not r[2])
