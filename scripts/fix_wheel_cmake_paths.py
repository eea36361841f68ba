#!/usr/bin/env python3
"""Point the ROS 2 wheels' exported CMake targets at this interpreter.

The ``ros-jazzy-*`` wheels are built on manylinux images whose interpreter
lives under ``/opt/python/cp3XX-cp3XX``; their ``share/*/cmake/*.cmake`` files
name that interpreter's include directory and numpy's include directory.
CMake refuses imported targets with non-existent include paths, so an
interface package (marine_msgs) would not configure. This rewrites both
prefixes to the running interpreter's own paths. Idempotent.

Usage: python scripts/fix_wheel_cmake_paths.py [PREFIX]   (default: sys.prefix)
"""

from __future__ import annotations

import re
import sys
import sysconfig
from pathlib import Path

# The builder's include dir and its site-packages (numpy headers live below it).
_INCLUDE = re.compile(r"/opt/python/cp3\d+-cp3\d+/include/python3\.\d+")
_PURELIB = re.compile(r"/opt/python/cp3\d+-cp3\d+/lib/python3\.\d+/site-packages")


def fix_tree(prefix: Path) -> int:
    """Rewrite every matching ``.cmake`` file below ``prefix/share``; return the count."""
    paths = sysconfig.get_paths()
    include, purelib = paths["include"], paths["purelib"]
    changed = 0
    for cmake_file in (prefix / "share").rglob("*.cmake"):
        text = cmake_file.read_text(encoding="utf-8", errors="surrogateescape")
        if "/opt/python/" not in text:
            continue
        new = _PURELIB.sub(purelib, _INCLUDE.sub(include, text))
        if new != text:
            cmake_file.write_text(new, encoding="utf-8", errors="surrogateescape")
            changed += 1
    return changed


def main() -> int:
    prefix = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(sys.prefix)
    if not (prefix / "share").is_dir():
        print(f"fix_wheel_cmake_paths: no share/ under {prefix}", file=sys.stderr)
        return 1
    changed = fix_tree(prefix)
    print(f"fix_wheel_cmake_paths: {changed} CMake file(s) rewritten under {prefix / 'share'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
