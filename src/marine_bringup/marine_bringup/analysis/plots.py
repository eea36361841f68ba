"""The paper's figures (Figs. 4-7, 10-13) from a run's recorded signals."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

_DOF_LABELS = ("X (surge) [N]", "Y (sway) [N]", "N (yaw) [Nm]")


def _save(fig, path: Path, marks: Any = ()) -> Path:
    """Save and close ``fig``; ``marks``: times (s) of thruster faults, drawn on every time axis."""
    if len(marks):
        for ax in fig.axes:
            for t in marks:
                ax.axvline(t, color="C3", ls=":", lw=1.2)
        fig.axes[0].annotate(
            "thruster fault",
            (marks[0], 1.0),
            xycoords=("data", "axes fraction"),
            color="C3",
            fontsize=8,
            ha="left",
            va="bottom",
        )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig_trajectory(a: dict[str, Any], path: Path, title: str) -> Path:
    """Fig. 4: the vessel's path against the reference in the x-y plane."""
    fig, ax = plt.subplots(figsize=(6.4, 5.2))
    ax.plot(a["state_eta_d"][:, 0], a["state_eta_d"][:, 1], "k--", lw=1.2, label="reference $\\eta_d$")
    ax.plot(a["eta"][:, 0], a["eta"][:, 1], "C0", lw=1.2, label="vessel $\\eta$")
    ax.plot(a["eta"][0, 0], a["eta"][0, 1], "C3o", label="start")
    ax.set_xlabel("x (north) [m]")
    ax.set_ylabel("y (east) [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    ax.set_title(f"Fig. 4 - trajectory tracking ({title})")
    return _save(fig, path)


def fig_position_error(
    t: np.ndarray, position: np.ndarray, heading: np.ndarray, path: Path, title: str, marks: Any = ()
) -> Path:
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.2), sharex=True)
    axes[0].semilogy(t, np.maximum(position, 1e-7) * 1e3)
    axes[0].set_ylabel("position error [mm]")
    axes[1].plot(t, np.degrees(heading))
    axes[1].set_ylabel("heading error [deg]")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
    axes[0].set_title(f"Tracking error ({title})")
    return _save(fig, path, marks)


def fig_function_approximation(a: dict[str, Any], path: Path, title: str) -> Path:
    """Fig. 5: NN output f_hat against the true f of eq. (15)."""
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.0), sharex=True)
    for i, ax in enumerate(axes):
        if "true_f" in a:
            ax.plot(a["true_f_t"], a["true_f"][:, i], "k", lw=1.0, label="true $f$ (eq. 15)")
        ax.plot(a["state_t"], a["state_f_hat"][:, i], "C1--", lw=1.0, label="NN output $\\hat f$")
        ax.set_ylabel(f"$f_{i + 1}$ " + ["[N]", "[N]", "[Nm]"][i])
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(f"Fig. 5 - function approximation ({title})")
    return _save(fig, path)


def fig_velocities(a: dict[str, Any], path: Path, title: str) -> Path:
    """Fig. 6: surge u, sway v, yaw rate r."""
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 6.4), sharex=True)
    for ax, i, label in zip(axes, range(3), ("u [m/s]", "v [m/s]", "r [rad/s]"), strict=True):
        ax.plot(a["odom_t"], a["nu"][:, i])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(f"Fig. 6 - velocities ({title})")
    return _save(fig, path)


def fig_forces(a: dict[str, Any], path: Path, title: str) -> Path:
    """Fig. 7: commanded forces and moment, with what the thrusters delivered."""
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 6.4), sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(a["state_t"], a["tau_commanded"][:, i], "C0", lw=1.0, label="commanded $\\tau$")
        if "applied_tau" in a:
            ax.plot(a["applied_t"], a["applied_tau"][:, i], "C2--", lw=0.9, label="applied $BU$")
        ax.set_ylabel(_DOF_LABELS[i])
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(f"Fig. 7 - control forces and moment ({title})")
    return _save(fig, path, a.get("fault_t", ()))


def fig_combination(a: dict[str, Any], path: Path, title: str) -> Path:
    """Fig. 10: the region combination (Table 3 numbering) over time."""
    fig, ax = plt.subplots(figsize=(7.5, 3.2))
    ax.step(a["alloc_t"], a["combination"], where="post")
    ax.set_yticks([1, 2, 3, 4])
    ax.set_ylim(0.5, 4.5)
    ax.set_ylabel("combination (Table 3)")
    ax.set_xlabel("t [s]")
    ax.grid(alpha=0.3)
    ax.set_title(f"Fig. 10 - thrust combination sequence ({title})")
    return _save(fig, path, a.get("fault_t", ()))


def fig_thruster(a: dict[str, Any], name: str, number: int, path: Path, title: str) -> Path:
    """Figs. 11-13: one thruster's force (and angle, for a turning force)."""
    th = a[f"thruster_{name}"]
    fixed = th["type"] == "fixed"
    fig, axes = plt.subplots(1 if fixed else 2, 1, figsize=(7.5, 3.2 if fixed else 5.6), sharex=True, squeeze=False)
    axes = axes[:, 0]
    axes[0].plot(a["setpoint_t"], th["force_n"], lw=1.0)
    axes[0].set_ylabel("force [N]" if not fixed else "sway force [N]")
    axes[0].grid(alpha=0.3)
    if not fixed:
        axes[1].plot(a["setpoint_t"], th["angle_deg"], lw=1.0)
        axes[1].set_ylabel("angle [deg]\n(0 = astern, CCW)")
        axes[1].set_ylim(-10, 370)
        axes[1].grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig_no = 10 + number
    axes[0].set_title(f"Fig. {fig_no} - thruster No. {number} ({name}, {th['type']}) ({title})")
    return _save(fig, path, a.get("fault_t", ()))


def write_figures(a: dict[str, Any], out: Path, title: str = "") -> list[Path]:
    """Every figure the recorded signals allow; returns the paths written."""
    from marine_bringup.analysis.metrics import tracking_errors

    out.mkdir(parents=True, exist_ok=True)
    written = []
    if "eta" in a and "state_eta_d" in a:
        written.append(fig_trajectory(a, out / "fig04_trajectory.png", title))
        t, position, heading = tracking_errors(a)
        written.append(
            fig_position_error(t, position, heading, out / "tracking_error.png", title, a.get("fault_t", ()))
        )
    if "state_f_hat" in a:
        written.append(fig_function_approximation(a, out / "fig05_function_approximation.png", title))
    if "nu" in a:
        written.append(fig_velocities(a, out / "fig06_velocities.png", title))
    if "tau_commanded" in a:
        written.append(fig_forces(a, out / "fig07_control_forces.png", title))
    if "combination" in a:
        written.append(fig_combination(a, out / "fig10_combination.png", title))
    for number, name in enumerate(a.get("thruster_names", []), start=1):
        written.append(fig_thruster(a, name, number, out / f"fig{10 + number}_thruster{number}_{name}.png", title))
    if "consequence" in a:
        written.append(fig_consequence(a["consequence"], a["consequence_limit_m"], out / "consequence.png", title))
    return written


def fig_compare_position_error(series: list[tuple[str, np.ndarray, np.ndarray]], path: Path, title: str) -> Path:
    """Position error (mm, log scale) of several runs over time: (label, t (s), error (m)) each."""
    fig, ax = plt.subplots(figsize=(7.5, 4.0))
    for label, t, position in series:
        ax.semilogy(t, np.maximum(position, 1e-7) * 1e3, lw=1.0, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position error [mm]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="best")
    ax.set_title(title)
    return _save(fig, path)


def fig_consequence(timeline: dict[str, Any], limit_m: float, path: Path, title: str) -> Path:
    """The consequence analysis over the run: each case's predicted peak position deviation per cut
    against the alarm limit (top), its static margin against 1 (bottom)."""
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for name, rows in timeline["dynamic"].items():
        top.plot([r[0] for r in rows], [r[3] * 1e3 for r in rows], "o-", label=name)
    top.axhline(limit_m * 1e3, color="red", linestyle="--", label="alarm limit")
    top.set_ylabel("predicted peak deviation [mm]")
    top.set_title(f"{title}: consequence of each single failure" if title else "consequence of each single failure")
    top.legend(loc="upper left", fontsize=8)
    for name, rows in timeline["static"].items():
        bottom.plot([r[0] for r in rows], [np.nan if r[1] is None else r[1] for r in rows], label=name)
    bottom.axhline(1.0, color="red", linestyle="--", label="holds the load exactly")
    bottom.set_yscale("symlog", linthresh=1.0)
    bottom.set_ylim(bottom=0.0)
    bottom.set_ylabel("static margin lambda*/|load|")
    bottom.set_xlabel("t [s] (cut of the prediction; static: its time)")
    bottom.legend(loc="upper left", fontsize=8)
    return _save(fig, path)
