#!/usr/bin/env python3
"""Run a scenario through the three-node ROS 2 graph and leave a run folder.

    scripts/run_scenario.py SCENARIO.yaml [--out DIR] [--mode lockstep|realtime]
                            [--runtime composed|processes] [--executor events|single_threaded]
                            [--duration S] [--domain-id N] [--no-plots]
                            [--set NODE.PARAM=VALUE ...] [--prefix PROCESS=COMMAND ...]
                            [--foxglove [HOST:]PORT] [--pilot [--console-port PORT]]
                            [--consequence [--scheduler tcp://HOST:PORT]]

Needs the workspace environment (source scripts/env.sh). The run folder
(default runs/<scenario>-<timestamp>/) holds bag/ (rosbag2, MCAP),
metrics.json, plots/*.png, the scenario and parameter files used and each
node's log. Exit status: 0 completed, 2 bad command line or scenario (an
unknown key or parameter, a domain id outside 0-232 or in use), 3 a node
died, 4 the run stalled, 5 start-up refused (a node's parameters or vessel
file checked before anything starts) or failed, 130 or 143 stopped by SIGINT
or SIGTERM (the bag and
metrics.json hold the part that ran; make the figures with scripts/plot_run.py).
``--runtime composed`` (default) runs the three nodes and the recorder in one
process on one executor; ``processes`` gives each its own process.
``--set ship_controller.anti_windup=false`` sets one node parameter over the
scenario's (VALUE is read as YAML: 1.5, true, [1, 2, 3]); repeat for more.
``--prefix marine_sim='ip netns exec hostA'`` starts that process with the
command before it, as a launch file's ``prefix`` (a debugger, a network
namespace); docs/usage.md, "Across hosts".
``--foxglove`` serves the run to Foxglove over its WebSocket protocol while it
runs (127.0.0.1:8765 unless given); docs/usage.md, "Live view". ``--pilot``
lets a person steer, from Foxglove or the console page (served on
``--console-port``, 8766 unless given); docs/pilot.md. ``--consequence`` runs
the online consequence analysis beside the graph (its dynamic runs on a local
pool, or on the Dask cluster of ``--scheduler``); docs/consequence.md.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from pathlib import Path


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="run folder (default runs/<scenario>-<time>/)")
    parser.add_argument("--mode", choices=("lockstep", "realtime"), default=None)
    parser.add_argument("--duration", type=float, default=None, help="sim seconds (overrides the scenario)")
    parser.add_argument("--runtime", choices=("composed", "processes"), default="composed")
    parser.add_argument("--executor", choices=("events", "single_threaded"), default="events")
    parser.add_argument("--domain-id", type=int, default=None, help="ROS_DOMAIN_ID (default: a free one)")
    parser.add_argument("--no-localhost-only", action="store_true", help="discover beyond this machine")
    parser.add_argument("--no-plots", action="store_true")
    parser.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE", help="set a parameter")
    parser.add_argument(
        "--prefix",
        action="append",
        default=[],
        metavar="PROCESS=COMMAND",
        help="start PROCESS (marine_sim, ship_controller, thrust_allocator, recorder; graph when composed) "
        "with COMMAND before it, e.g. 'marine_sim=ip netns exec hostA'",
    )
    parser.add_argument(
        "--foxglove",
        nargs="?",
        const="",  # the live view's default address
        default=None,
        metavar="[HOST:]PORT",
        help="serve the run live to Foxglove (WebSocket, default 127.0.0.1:8765); docs/usage.md, 'Live view'",
    )
    parser.add_argument(
        "--pilot",
        action="store_true",
        help="let a person steer from Foxglove or the console page (loopback only; prints the run's token "
        "and the console's URL): docs/pilot.md",
    )
    parser.add_argument(
        "--console-port",
        type=int,
        default=None,
        metavar="PORT",
        help="with --pilot: the console page's port on the view's host (default 8766)",
    )
    parser.add_argument(
        "--consequence",
        action="store_true",
        help="run the online consequence analysis beside the graph (/consequence): docs/consequence.md",
    )
    parser.add_argument(
        "--scheduler",
        default="",
        metavar="tcp://HOST:PORT",
        help="with --consequence: a Dask scheduler for the dynamic runs (default: local worker processes)",
    )
    args = parser.parse_args()
    if args.scheduler and not args.consequence:
        parser.error("--scheduler needs --consequence")
    prefixes = {}
    for entry in args.prefix:
        process, sep, command = entry.partition("=")
        argv = shlex.split(command)
        if not sep or not process or not argv:
            parser.error(f"--prefix {entry!r}: give PROCESS=COMMAND")
        prefixes[process] = argv
    try:
        from marine_bringup.analysis.report import summary_table
        from marine_bringup.run.monitor import to_console
        from marine_bringup.run.orchestrator import RunOptions, run_scenario
        from marine_bringup.scenarios.scenario import ScenarioError, parse_parameter_sets
    except ImportError as exc:
        print(f"run_scenario: {exc}; run scripts/bootstrap.sh, then source scripts/env.sh", file=sys.stderr)
        return 2
    try:
        overrides = parse_parameter_sets(args.set)
    except ScenarioError as exc:
        parser.error(str(exc))
    try:
        result = run_scenario(
            RunOptions(
                scenario=args.scenario,
                out_dir=args.out,
                mode=args.mode,
                duration=args.duration,
                domain_id=args.domain_id,
                runtime=args.runtime,
                executor=args.executor,
                localhost_only=not args.no_localhost_only,
                plots=not args.no_plots,
                overrides=overrides,
                prefixes=prefixes,
                foxglove=args.foxglove,
                pilot=args.pilot,
                console_port=args.console_port,
                consequence=args.consequence,
                scheduler=args.scheduler,
            )
        )
    except (ScenarioError, RuntimeError, ValueError) as exc:
        print(f"run_scenario: {exc}", file=sys.stderr)
        return 2
    if result.metrics:
        to_console(summary_table(result.metrics))
        to_console(f"run folder: {result.out_dir}  (metrics.json, plots/, bag/, logs/)")
    return result.exit_code


if __name__ == "__main__":
    code = main()
    # Everything is written and every child is gone: skip the interpreter's teardown of rclpy,
    # numpy and the bag libraries, so that a stopped run returns to the shell at once.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
