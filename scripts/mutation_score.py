#!/usr/bin/env python3
"""Mutation score of the pure core modules under the fast core tests (mutmut; not part of CI).

    scripts/mutation_score.py [--stage DIR] [--max-children N] [--json FILE] [--module NAME ...]

mutmut names modules by their path under src/, which the colcon layout
(src/<package>/<package>/) does not fit; so the core packages and the chosen
tests are staged flat in DIR (default build/mutation/: src/<package>/ and
tests/) and mutmut runs there. By default every pure module of the core
packages (no rclpy; config modules aside) is mutated. Prints, per module, the mutants killed,
survived and timed out and the score, then every survivor (``mutmut show
NAME`` in DIR shows its diff). Needs the workspace environment (source
scripts/env.sh). Takes tens of minutes on two cores.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("marine_common", "marine_sim", "ship_controller", "thrust_allocator", "marine_bringup")
CORE_PACKAGES = ("marine_common", "marine_sim", "ship_controller", "thrust_allocator")


def pure_modules(root: Path) -> dict[str, str]:
    """{"package/module.py": package} of every module of the core packages that does not import rclpy
    (the nodes and ``marine_common/ros`` aside) and is not a config module (defaults only, which the
    configuration tests hold against the YAML files)."""
    out = {}
    for package in CORE_PACKAGES:
        top = root / "src" / package / package
        for path in sorted(top.rglob("*.py")):
            text = path.read_text(encoding="utf-8")
            if path.name in ("__init__.py", "config.py") or re.search(r"^\s*(from|import) rclpy", text, re.M):
                continue
            if "testing" in path.relative_to(top).parts:  # references for checking, not parts of the core
                continue
            out[f"{package}/{path.relative_to(top).as_posix()}"] = package
    return out


# The fast core tests: the paper-scenario runs and the 2000-tau accuracy sweep are left out (tens of
# seconds per surviving mutant); the hand-computed, reference and property tests stay.
TESTS = (
    "src/marine_common/test/test_thrust_regions.py",
    "src/marine_common/test/test_finite.py",
    "src/marine_common/test/test_vessel.py",
    "src/marine_common/test/test_thruster_health.py",
    "src/marine_common/test/test_publisher_census.py",
    "src/marine_sim/test/test_actuators.py",
    "src/marine_sim/test/test_actuators_by_hand.py",
    "src/marine_sim/test/test_dynamics.py",
    "src/marine_sim/test/test_dynamics_by_hand.py",
    "src/marine_sim/test/test_thruster_faults.py",
    "src/marine_sim/test/test_current.py",
    "src/marine_sim/test/test_stepping.py",
    "src/marine_sim/test/test_sim_loop.py",
    "src/ship_controller/test/test_rbf_network.py",
    "src/ship_controller/test/test_control_law_by_hand.py",
    "src/ship_controller/test/test_anti_windup_by_hand.py",
    "src/ship_controller/test/test_baseline_and_references.py",
    "src/ship_controller/test/test_references.py",
    "src/ship_controller/test/test_allocation_sync.py",
    "src/ship_controller/test/test_control_loop.py",
    "src/thrust_allocator/test/test_allocator_core.py",
    "src/thrust_allocator/test/test_allocator_results.py",
    "src/thrust_allocator/test/test_limit_shortfall.py",
    "src/thrust_allocator/test/test_search.py",
    "src/thrust_allocator/test/test_honest_answers.py",
    "src/thrust_allocator/test/test_rate_aware.py",
    "src/thrust_allocator/test/test_reachable_rows.py",
    "src/thrust_allocator/test/test_delivery.py",
    "src/marine_common/test/test_actuator_model.py",
    "src/thrust_allocator/test/solver_stubs.py",  # the stub solvers those tests import
    "src/thrust_allocator/test/test_dual_bounds.py",
    "src/thrust_allocator/test/test_capacity.py",
    "src/thrust_allocator/test/test_fault_detection.py",
    "src/thrust_allocator/test/test_command_stamps.py",
    "src/thrust_allocator/test/test_allocation_loop.py",
    "src/marine_common/test/test_frames.py",
    "src/marine_bringup/test/test_tracking_windows.py",
    "test/test_properties.py",
)


def stage(where: Path, modules: list[str], root: Path) -> None:
    if where.exists():
        shutil.rmtree(where)
    (where / "src").mkdir(parents=True)
    for package in PACKAGES:
        shutil.copytree(root / "src" / package / package, where / "src" / package)
    shutil.copytree(root / "src" / "marine_common" / "config", where / "src" / "config")  # the vessel file
    (where / "tests").mkdir()
    for test in TESTS:
        if (root / test).is_file():  # an older tree (--root) may lack some
            shutil.copy2(root / test, where / "tests" / Path(test).name)
    lines = [
        "[tool.mutmut]",
        'source_paths = ["src"]',
        "only_mutate = [" + ", ".join(f'"src/{m}"' for m in modules) + "]",
        'pytest_add_cli_args = ["-p", "no:cacheprovider", "-q", "-x"]',
        'pytest_add_cli_args_test_selection = ["tests"]',
        "",
        "[tool.pytest.ini_options]",
        'testpaths = ["tests"]',
        'filterwarnings = ["ignore:module \'sre_:DeprecationWarning"]',
    ]
    (where / "pyproject.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")


def scores(where: Path) -> dict[str, dict[str, list[str]]]:
    """{module: {status: [mutant names]}} from ``mutmut results --all true``."""
    text = subprocess.run(
        [sys.executable, "-m", "mutmut", "results", "--all", "true"], cwd=where, capture_output=True, text=True
    ).stdout
    out: dict[str, dict[str, list[str]]] = defaultdict(lambda: defaultdict(list))
    for line in text.splitlines():
        match = re.match(r"\s*([\w.]+)__mutmut_\d+: (.+)", line.strip())
        if not match:
            continue
        name = line.strip().split(":")[0]
        parts = match.group(1).split(".")  # package[.subpackage].module, then the mangled function
        module = ".".join(parts[: next(i for i, part in enumerate(parts) if part.startswith(("x_", "xǁ")))])
        out[module][match.group(2).strip()].append(name)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stage", type=Path, default=ROOT / "build" / "mutation")
    parser.add_argument("--max-children", type=int, default=2)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--module", action="append", default=None, help="e.g. marine_sim/dynamics.py")
    parser.add_argument("--report-only", action="store_true", help="print the last run's scores")
    parser.add_argument("--root", type=Path, default=ROOT, help="the source tree to stage (e.g. an older checkout)")
    args = parser.parse_args()
    core = pure_modules(args.root.resolve())
    modules = args.module or list(core)
    unknown = set(modules) - set(core)
    if unknown:
        parser.error(f"not a pure core module: {', '.join(sorted(unknown))} ({', '.join(core)})")
    if not args.report_only:
        stage(args.stage, modules, args.root.resolve())
        run = subprocess.run(
            [sys.executable, "-m", "mutmut", "run", "--max-children", str(args.max_children)], cwd=args.stage
        )
        if run.returncode not in (0, 1):
            print(f"mutation_score: mutmut run exited {run.returncode}", file=sys.stderr)
            return run.returncode
    table = scores(args.stage)
    print(f"\n{'module':<32} {'killed':>7} {'survived':>9} {'other':>6} {'score':>7}")
    summary = {}
    for module in sorted(table):
        statuses = table[module]
        killed, survived = len(statuses.get("killed", [])), len(statuses.get("survived", []))
        other = sum(len(v) for k, v in statuses.items() if k not in ("killed", "survived"))
        score = killed / max(killed + survived, 1)
        summary[module] = {
            "killed": killed,
            "survived": survived,
            "other": other,
            "score": score,
            "statuses": {k: v for k, v in statuses.items()},
        }
        print(f"{module:<32} {killed:7d} {survived:9d} {other:6d} {score:7.1%}")
    for module in sorted(table):
        for name in table[module].get("survived", []):
            print(f"survived: {name}")
    if args.json is not None:
        args.json.write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
