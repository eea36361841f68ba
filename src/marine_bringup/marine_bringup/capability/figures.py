"""Polar capability plots: the bow up, starboard to the right, as a DP capability plot is read."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from marine_bringup.capability.rose import INTACT, WORST, RosePoint


def _polar(ax) -> None:
    ax.set_theta_zero_location("N")  # the bow up
    ax.set_theta_direction(-1)  # clockwise: starboard to the right


def _curve(points: list[RosePoint], case: str, value: str) -> tuple[np.ndarray, np.ndarray]:
    mine = sorted((p for p in points if p.case == case), key=lambda p: p.beta_deg)
    beta = np.radians([p.beta_deg for p in mine] + [mine[0].beta_deg + 360.0])
    values = [getattr(p, value) for p in mine]
    values = np.array([*values, values[0]], dtype=float)
    return beta, np.where(np.isfinite(values), values, np.nan)


def _plot_cases(ax, points: list[RosePoint], value: str, failures: list[str]) -> None:
    for case in failures:
        ax.plot(*_curve(points, case, value), lw=0.9, label=case)
    ax.plot(*_curve(points, INTACT, value), color="k", lw=2.0, label=INTACT)
    if any(p.case == WORST for p in points):
        ax.plot(*_curve(points, WORST, value), color="r", lw=2.0, ls="--", label=WORST)


def write_rose(points: list[RosePoint], failures: list[str], title: str, path: Path) -> None:
    """Force and current capability, intact, each single failure and the worst-failure envelope."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, subplot_kw={"projection": "polar"}, figsize=(12, 6.2))
    _plot_cases(axes[0], points, "force_n", failures)
    axes[0].set_title("largest thrust exactly attainable (N),\nby direction of the thrust off the bow")
    if all(p.current_m_s is not None for p in points):
        _plot_cases(axes[1], points, "current_m_s", failures)
        if any(p.case == WORST for p in points):
            axes[1].plot(
                *_curve(points, WORST, "current_switching_m_s"),
                color="r",
                lw=1.0,
                ls=":",
                label=f"{WORST}, switching pieces",
            )
        axes[1].set_title("largest current held at rest (m/s),\nby direction it comes from off the bow")
    for ax in axes:
        _polar(ax)
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.05, 1.0), fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_comparison(roses: dict[str, list[RosePoint]], path: Path) -> None:
    """Vessels side by side: the current capability, intact (solid) and worst single failure (dashed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, subplot_kw={"projection": "polar"}, figsize=(12, 6.2))
    for k, (name, points) in enumerate(roses.items()):
        color = f"C{k}"
        for ax, value in zip(axes, ("force_n", "current_m_s"), strict=True):
            ax.plot(*_curve(points, INTACT, value), color=color, lw=2.0, label=f"{name}, intact")
            ax.plot(*_curve(points, WORST, value), color=color, lw=1.5, ls="--", label=f"{name}, {WORST}")
    axes[0].set_title("largest thrust exactly attainable (N)")
    axes[1].set_title("largest current held at rest (m/s), from")
    for ax in axes:
        _polar(ax)
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.05, 1.0), fontsize=8)
    fig.suptitle("thruster configurations compared")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_wind_rose(points, failures: list[str], title: str, path: Path) -> None:
    """Capability in full-scale wind speed (``wind_capability.WindPoint``), intact and each failure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(subplot_kw={"projection": "polar"}, figsize=(7.5, 6.2))
    for case in failures:
        ax.plot(*_curve(points, case, "wind_m_s"), lw=0.9, label=case)
    ax.plot(*_curve(points, INTACT, "wind_m_s"), color="k", lw=2.0, label=INTACT)
    _polar(ax)
    ax.set_title(
        "largest mean wind held at rest (m/s, full scale), by direction it comes from off the bow;\n"
        "waves and current of that wind (DNV-ST-0111 Table 2-1), co-linear",
        fontsize=9,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.05, 1.0), fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
