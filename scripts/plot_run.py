#!/usr/bin/env python3
"""Figures (the paper's Figs. 4-7, 10-13) and metrics.json from a run's bag.

    scripts/plot_run.py BAG_DIR [--out DIR] [--reindex NEW_BAG_DIR] [--animate]
    scripts/plot_run.py BAG_DIR --foxglove [[HOST:]PORT]

BAG_DIR is a rosbag2 directory of the graph's topics. When it lies in a run
folder of scripts/run_scenario.py, the folder's params/ supplies the
parameters used (disturbance and vessel, for the true f of eq. (15));
otherwise the defaults are assumed. Figures go to DIR/plots and metrics.json
to DIR (default: the bag's parent folder).

A damaged bag (a recorder killed by -9 or a full disk: no metadata.yaml, an
MCAP file without its summary) is read as far as its records are complete;
the output says how much was recovered. ``--reindex NEW_BAG_DIR`` also
writes what was recovered as a new, closed bag (summary, index,
metadata.yaml), as ``ros2 bag reindex`` does. ``--animate`` also writes
DIR/plots/animation.gif: the hull moving along the reference, north up,
with each thruster's force as an arrow (``marine_bringup/analysis/animation.py``).
``--foxglove`` serves the bag to Foxglove instead (WebSocket, 127.0.0.1:8765
unless given) with playback, pause and seek, until Ctrl-C; docs/usage.md,
"Live view".
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="folder for plots/ and metrics.json")
    parser.add_argument("--reindex", type=Path, default=None, help="write the recovered bag here, closed")
    parser.add_argument("--animate", action="store_true", help="also write plots/animation.gif")
    parser.add_argument(
        "--foxglove",
        nargs="?",
        const="",  # the live view's default address
        default=None,
        metavar="[HOST:]PORT",
        help="serve the bag to Foxglove with playback control (default 127.0.0.1:8765) until Ctrl-C",
    )
    args = parser.parse_args()
    if args.foxglove is not None:
        return serve(args.bag.resolve(), args.foxglove)
    try:
        from marine_bringup.analysis.bag_recovery import BagError, reindex
        from marine_bringup.analysis.plots import write_figures
        from marine_bringup.analysis.report import compute_metrics, summary_table
    except ImportError as exc:
        print(f"plot_run: {exc}; run scripts/bootstrap.sh, then source scripts/env.sh", file=sys.stderr)
        return 2
    bag = args.bag.resolve()
    if not bag.is_dir() or not any(bag.glob("*.mcap")):
        print(f"plot_run: {bag} is not a rosbag2 directory (no .mcap file)", file=sys.stderr)
        return 2
    if args.reindex is not None:
        try:
            recovery = reindex(bag, args.reindex)
        except BagError as exc:
            print(f"plot_run: {exc}", file=sys.stderr)
            return 2
        print(f"{recovery.summary()}; rewritten, closed, to {args.reindex}")
    run_dir = bag.parent
    out = args.out.resolve() if args.out else run_dir
    out.mkdir(parents=True, exist_ok=True)
    try:
        metrics, arrays = compute_metrics(bag, run_dir)
    except BagError as exc:
        print(f"plot_run: {exc}", file=sys.stderr)
        return 2
    keep_run_facts(metrics, run_dir / "metrics.json")
    from marine_common.atomic_file import write_atomically

    write_atomically(out / "metrics.json", json.dumps(metrics, indent=2))
    written = write_figures(arrays, out / "plots", title=run_dir.name)
    if args.animate:
        written += animate(arrays, run_dir, out / "plots" / "animation.gif")
    print(summary_table(metrics))
    print(f"{len(written)} figures in {out / 'plots'}; metrics in {out / 'metrics.json'}")
    return 0


def keep_run_facts(metrics: dict, previous: Path) -> None:
    """A bag holds sim time only: the real-time factor and the run's facts come from the run's own
    metrics.json (``previous``), when there is one."""
    if previous.is_file():
        old = json.loads(previous.read_text())
        metrics["real_time_factor"] = old.get("real_time_factor")
        if "run" in old:
            metrics["run"] = old["run"]


def animate(arrays: dict, run_dir: Path, path: Path) -> list[Path]:
    """The run's animation at ``path`` (none, said on stderr, without /odom and /controller_state)."""
    if "eta" not in arrays or "state_eta_d" not in arrays:
        print("plot_run: no /odom and /controller_state in the bag: no animation", file=sys.stderr)
        return []
    from marine_bringup.analysis.animation import write_animation
    from marine_bringup.analysis.report import effective_config
    from marine_common.vessel import load_vessel_file

    vessel = load_vessel_file(effective_config(run_dir, "marine_sim").vessel_file)
    return [write_animation(arrays, vessel.positions_m, path)]


def serve(bag: Path, address: str) -> int:
    """Serve ``bag`` to Foxglove until SIGINT or SIGTERM."""
    import signal
    import threading

    try:
        from marine_bringup.analysis.bag_recovery import BagError
        from marine_bringup.analysis.playback import serve_bag
        from marine_operator.live_view.server import parse_address
    except ImportError as exc:
        print(f"plot_run: {exc}; run scripts/bootstrap.sh, then source scripts/env.sh", file=sys.stderr)
        return 2
    try:
        host, port = parse_address(address)
    except ValueError as exc:
        print(f"plot_run: --foxglove {exc}", file=sys.stderr)
        return 2
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    try:
        serve_bag(bag, host, port, stop, print)
    except (BagError, ValueError, OSError, RuntimeError) as exc:
        print(f"plot_run: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
