#!/usr/bin/env python3
"""Functions longer than a limit, and class bodies longer than another, in the project's code.

    scripts/long_functions.py [--max-lines N] [--max-class-lines M] [PATH ...]

Counts each function's lines from its ``def`` to its last line (decorators
aside, the docstring included), nested functions on their own, in every
``.py`` file under the paths (default: ``src``, tests aside). Prints one line
per function over N (default 50) and per class body over M (default: no
class limit), longest first, and exits 1 when it printed any: the house
rule of functions of 50 lines or less is then broken.
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def spans(tree: ast.AST) -> list[tuple[str, str, int]]:
    """(kind, qualified name, lines) of every function and class in ``tree``."""
    out: list[tuple[str, str, int]] = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                name = f"{prefix}{child.name}"
                kind = "class" if isinstance(child, ast.ClassDef) else "function"
                out.append((kind, name, child.end_lineno - child.lineno + 1))
                visit(child, name + ".")
            else:
                visit(child, prefix)

    visit(tree, "")
    return out


def python_files(paths: list[Path]) -> list[Path]:
    """The ``.py`` files under ``paths``, test folders aside."""
    files = []
    for path in paths:
        candidates = [path] if path.is_file() else sorted(path.rglob("*.py"))
        files += [f for f in candidates if "test" not in f.relative_to(ROOT).parts[:-1]]
    return files


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="*", type=Path, default=[ROOT / "src"])
    parser.add_argument("--max-lines", type=int, default=50)
    parser.add_argument("--max-class-lines", type=int, default=None)
    args = parser.parse_args()
    found = []
    for path in python_files([p.resolve() for p in args.paths]):
        for kind, name, lines in spans(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            limit = args.max_lines if kind == "function" else args.max_class_lines
            if limit is not None and lines > limit:
                found.append((lines, f"{path.relative_to(ROOT)}:{name}", kind))
    for lines, where, kind in sorted(found, reverse=True):
        print(f"{lines:4d}  {kind:8s}  {where}")
    print(f"{len(found)} over the limit", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
