"""An animation of a run: the hull moving along the reference in the north-east plane, thrust arrows.

North up, east right (NED seen from above). Hull and arrows as
``marine_common.drawing`` draws them (the same as the /visualization
markers); the time, the position error and the region combination are
written in a corner.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from marine_common.drawing import HULL_LENGTH_M, hull_outline, thrust_arrows, to_earth


def _at(times: np.ndarray, t: float) -> int:
    """Index of the last sample at or before t (0 if none)."""
    return max(int(np.searchsorted(times, t, side="right")) - 1, 0)


def _frame_axes(ax, span: np.ndarray) -> None:
    """North up, east right, around ``span`` (k, 2) [north, east] m with a hull's length to spare."""
    lo, hi = span.min(axis=0) - HULL_LENGTH_M, span.max(axis=0) + HULL_LENGTH_M
    ax.set_xlim(lo[1], hi[1])
    ax.set_ylim(lo[0], hi[0])
    ax.set_aspect("equal")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)


def _caption(a: dict[str, Any], t: float) -> str:
    """The frame's text at sim time t (s): the time, the position error, the combination in use."""
    text = f"t = {t:6.1f} s"
    if a.get("state_t") is not None and "state_eta_error" in a:
        e = a["state_eta_error"][_at(a["state_t"], t)]
        text += f"\nerror {math.hypot(e[0], e[1]) * 1e3:8.2f} mm"
    if "combination" in a and "alloc_t" in a:
        text += f"\ncombination {int(a['combination'][_at(a['alloc_t'], t)])}"
    return text


def write_animation(a: dict[str, Any], positions_m: np.ndarray, path: Path, frames: int = 200, fps: int = 20) -> Path:
    """An animated GIF of the run's arrays (``marine_bringup.analysis.bag.run_arrays``) at ``path``.

    ``positions_m``: the thrusters' (L_x, L_y) in the body frame (h, 2), m. ``frames`` frames
    evenly spread over the run, played at ``fps``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    t_odom, eta = a["odom_t"], a["eta"]
    names = a.get("thruster_names", [])
    ref = a["state_eta_d"]
    fig, ax = plt.subplots(figsize=(6.0, 6.0))
    ax.plot(ref[:, 1], ref[:, 0], "k--", lw=0.8, label="reference")
    (trail,) = ax.plot([], [], "C0-", lw=1.0, label="path")
    (hull,) = ax.plot([], [], "C0-", lw=1.6)
    arrows = [ax.annotate("", (0, 0), (0, 0), arrowprops={"arrowstyle": "->", "color": "C3", "lw": 1.4}) for _ in names]
    label = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", family="monospace", fontsize=8)
    _frame_axes(ax, np.concatenate([ref[:, :2], eta[:, :2]]))
    outline = hull_outline()
    times = np.linspace(float(t_odom[0]), float(t_odom[-1]), frames)

    def draw(k: int):
        t = times[k]
        i = _at(t_odom, t)
        pose = eta[i]
        ne = to_earth(outline, pose)
        hull.set_data(ne[:, 1], ne[:, 0])
        trail.set_data(eta[: i + 1, 1], eta[: i + 1, 0])
        label.set_text(_caption(a, t))
        if "setpoint_t" in a:
            j = _at(a["setpoint_t"], t)
            forces = np.array([a[f"thruster_{name}"]["u"][j] for name in names])
            for arrow, (start, end) in zip(arrows, thrust_arrows(positions_m, forces, pose), strict=True):
                arrow.set_position((start[1], start[0]))  # plot axes: east right, north up
                arrow.xy = (end[1], end[0])
        return [hull, trail, label, *arrows]

    animation = FuncAnimation(fig, draw, frames=frames, blit=False)
    animation.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path
