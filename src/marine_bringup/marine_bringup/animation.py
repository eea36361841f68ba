"""An animation of a run: the hull moving along the reference in the north-east plane, thrust arrows.

North up, east right (NED seen from above). The hull is drawn at the
vessel's length (Cybership II: 1.255 m, paper section 4.1) and a beam of a
quarter of it, turned by the heading psi (clockwise from north). Each
thruster's force is an arrow from its position (L_x, L_y) in the body frame
FRD, both turned into the earth frame by psi; the time, the position error
and the region combination are written in a corner.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

# Cybership II, paper section 4.1 (m).
HULL_LENGTH_M = 1.255
# Metres of arrow per newton of thrust.
ARROW_M_PER_N = 0.15


def hull_outline(length_m: float) -> np.ndarray:
    """A ship-shaped outline (k, 2) in the body frame [x forward, y starboard] (m), bow at +x."""
    half, beam = length_m / 2.0, length_m / 8.0
    return np.array(
        [[half, 0.0], [0.25 * half, beam], [-half, beam], [-half, -beam], [0.25 * half, -beam], [half, 0.0]]
    )


def body_to_plot(points: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """Body-frame points (k, 2) [x fwd, y stbd] -> plot coordinates (k, 2) [east, north] (m) at pose eta."""
    c, s = math.cos(eta[2]), math.sin(eta[2])
    north = eta[0] + c * points[:, 0] - s * points[:, 1]
    east = eta[1] + s * points[:, 0] + c * points[:, 1]
    return np.column_stack([east, north])


def _at(times: np.ndarray, t: float) -> int:
    """Index of the last sample at or before t (0 if none)."""
    return max(int(np.searchsorted(times, t, side="right")) - 1, 0)


def write_animation(a: dict[str, Any], positions_m: np.ndarray, path: Path, frames: int = 200, fps: int = 20) -> Path:
    """An animated GIF of the run's arrays (``marine_bringup.bag.run_arrays``) at ``path``.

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
    span = np.concatenate([ref[:, :2], eta[:, :2]])
    lo, hi = span.min(axis=0) - HULL_LENGTH_M, span.max(axis=0) + HULL_LENGTH_M
    ax.set_xlim(lo[1], hi[1])
    ax.set_ylim(lo[0], hi[0])
    ax.set_aspect("equal")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    outline = hull_outline(HULL_LENGTH_M)
    times = np.linspace(float(t_odom[0]), float(t_odom[-1]), frames)
    error_t = a.get("state_t")

    def draw(k: int):
        t = times[k]
        i = _at(t_odom, t)
        pose = eta[i]
        xy = body_to_plot(outline, pose)
        hull.set_data(xy[:, 0], xy[:, 1])
        trail.set_data(eta[: i + 1, 1], eta[: i + 1, 0])
        text = f"t = {t:6.1f} s"
        if error_t is not None and "state_eta_error" in a:
            e = a["state_eta_error"][_at(error_t, t)]
            text += f"\nerror {math.hypot(e[0], e[1]) * 1e3:8.2f} mm"
        if "combination" in a and "alloc_t" in a:
            text += f"\ncombination {int(a['combination'][_at(a['alloc_t'], t)])}"
        label.set_text(text)
        if "setpoint_t" in a:
            j = _at(a["setpoint_t"], t)
            for arrow, name, at in zip(arrows, names, positions_m, strict=True):
                u = a[f"thruster_{name}"]["u"][j]
                base = body_to_plot(np.array([at]), pose)[0]
                tip = body_to_plot(np.array([at + ARROW_M_PER_N * u]), pose)[0]
                arrow.set_position(tuple(base))
                arrow.xy = tuple(tip)
        return [hull, trail, label, *arrows]

    animation = FuncAnimation(fig, draw, frames=frames, blit=False)
    animation.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path
