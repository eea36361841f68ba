"""graph_container: several of the graph's nodes in one process, on one executor (composition).

    graph_container [--executor events|single_threaded] NODE[:PARAMS_FILE[,PARAMS_FILE...]] ...

NODE is one of marine_sim, ship_controller, thrust_allocator, recorder. Each
node gets its own parameter files (as ``--ros-args --params-file`` of that
node alone) and is the same class that runs in its own process, so the
graph, its topics and ``ros2 node list`` / ``ros2 topic echo`` look the same
either way; only the process boundary differs. Signals, exit codes and the
shutdown order are those of :func:`marine_common.ros.runtime.run_nodes`.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

from marine_common.ros.executor import EXECUTORS
from marine_common.ros.graph_nodes import NODES
from marine_common.ros.runtime import exit_now, run_nodes


def node_argument(spec: str) -> tuple[str, list[str]]:
    """'name:file1,file2' -> (name, [file1, file2])."""
    name, _, files = spec.partition(":")
    if name not in NODES:
        raise argparse.ArgumentTypeError(f"unknown node {name!r} ({', '.join(NODES)})")
    return name, [f for f in files.split(",") if f]


def factory(name: str, params_files: list[str]) -> Callable[[], object]:
    cls = NODES[name].load_class()
    cli_args = ["--ros-args"] + [a for f in params_files for a in ("--params-file", f)]
    return lambda: cls(cli_args=cli_args)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="graph_container", description=__doc__.splitlines()[0])
    parser.add_argument("--executor", choices=EXECUTORS, default="events")
    parser.add_argument("nodes", nargs="+", type=node_argument, metavar="NODE[:PARAMS_FILE,...]")
    args = parser.parse_args(argv)
    names = [n for n, _ in args.nodes]
    if len(set(names)) != len(names):
        parser.error("each node may be named once")
    return run_nodes([(n, factory(n, files)) for n, files in args.nodes], "graph_container", None, args.executor)


def console_main() -> None:
    exit_now(main())


if __name__ == "__main__":
    console_main()
