#!/usr/bin/env python3
"""Write each node's parameter YAML from its config dataclass, the one place a description is written.

    scripts/write_parameter_files.py [--check]

Every node of the registry (``marine_common/ros/graph_nodes.py``) gets
``src/<package>/config/<node>.yaml``: each parameter with its default and
its description above it. ``--check`` writes nothing and exits 1 naming
the files that differ (the configuration tests check the same).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from marine_common.configs import parameter_yaml
from marine_common.ros.graph_nodes import NODES

ROOT = Path(__file__).resolve().parent.parent
WRITER = "scripts/write_parameter_files.py"


def expected_files() -> dict[Path, str]:
    """{parameter file of each node in the source tree: its text as written from its config}."""
    return {
        ROOT / "src" / node.package / node.params_file: parameter_yaml(node.load_config_class(), WRITER)
        for node in NODES.values()
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file differs")
    args = parser.parse_args()
    stale = []
    for path, text in expected_files().items():
        if path.is_file() and path.read_text(encoding="utf-8") == text:
            continue
        stale.append(path.relative_to(ROOT))
        if not args.check:
            path.write_text(text, encoding="utf-8")
    for path in stale:
        print(f"{'differs' if args.check else 'written'}: {path}")
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
