"""Parameter sweeps: a base scenario and the runs a sweep file asks for, and their summary table.

A sweep file (YAML, paths relative to it)::

    name: kc_hidden_nodes
    scenario: ../scenarios/paper_ellipse.yaml
    duration: 200.0                    # optional: sim seconds of every run
    metric: windows.100-200.rms_position_error_m   # the summary figure's y axis
    grid:                              # every combination (cartesian product)
      ship_controller.k_c: [[7.5, 7.5, 7.5], [15.0, 15.0, 15.0]]
      ship_controller.hidden_nodes: [100, 1000]
    samples:                           # and/or seeded random draws
      count: 20
      seed: 0
      params:
        ship_controller.seed: {integers: [0, 1000000]}
        ship_controller.sigma: {uniform: [3.0, 7.0]}
        thrust_allocator.solver: {choice: [osqp, daqp]}

Each run is the base scenario with ``NODE.PARAM`` values set as
``scripts/run_scenario.py --set`` sets them. Nothing here runs anything:
``scripts/sweep.py`` does, on a process pool or a Dask cluster.
"""

from __future__ import annotations

import csv
import hashlib
import io
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from marine_bringup.scenarios.scenario import ScenarioError, check_names, check_node_parameters, load_scenario
from marine_common.atomic_file import write_atomically
from marine_common.ros.graph_nodes import LOOP_NODES

SWEEP_KEYS = ("name", "description", "scenario", "duration", "metric", "grid", "samples")
SAMPLE_KEYS = ("count", "seed", "params")
DEFAULT_SAMPLES_SEED = 0  # the random generator's seed of samples that give none
DEFAULT_METRIC = "windows.100-200.rms_position_error_m"


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: its id (folder name) and the parameters it sets."""

    run_id: str
    params: dict[str, Any]  # "NODE.PARAM" -> value

    def set_args(self) -> list[str]:
        """``--set NODE.PARAM=VALUE`` arguments of scripts/run_scenario.py (VALUE as JSON, which YAML reads)."""
        return [a for k, v in self.params.items() for a in ("--set", f"{k}={json.dumps(v)}")]


@dataclass
class Sweep:
    name: str
    scenario: Path
    duration: float | None
    metric: str
    runs: list[RunSpec] = field(default_factory=list)
    swept: list[str] = field(default_factory=list)  # parameter names, in file order


def _check_param(name: Any, where: str) -> None:
    node, dot, param = str(name).partition(".")
    if not dot or node not in LOOP_NODES:
        raise ScenarioError(f"{where}: {name!r} is not NODE.PARAM with NODE one of {', '.join(LOOP_NODES)}")
    check_node_parameters(node, [param], where)


_SAMPLE_FORMS = "expected one of {uniform: [lo, hi]}, {integers: [lo, hi]}, {choice: [...]}"


def _draw(rng: np.random.Generator, spec: Any, where: str) -> Any:
    if not isinstance(spec, dict) or len(spec) != 1:
        raise ScenarioError(f"{where}: {_SAMPLE_FORMS}, got {spec!r}")
    ((kind, arg),) = spec.items()
    if kind == "choice" and isinstance(arg, list) and arg:
        return arg[int(rng.integers(len(arg)))]
    if kind in ("uniform", "integers") and isinstance(arg, list) and len(arg) == 2:
        lo, hi = arg
        if kind == "uniform":
            return float(rng.uniform(float(lo), float(hi)))
        return int(rng.integers(int(lo), int(hi) + 1))
    raise ScenarioError(f"{where}: {_SAMPLE_FORMS}, got {spec!r}")


def run_id(index: int, params: dict[str, Any]) -> str:
    """A stable folder name: the run's index and a hash of what it sets."""
    digest = hashlib.sha1(json.dumps(params, sort_keys=True).encode()).hexdigest()[:8]
    return f"run{index:03d}-{digest}"


def load_sweep(path: str | Path) -> Sweep:
    """The runs of a sweep file; ScenarioError names what is wrong (the base scenario is checked too)."""
    path = Path(path).resolve()
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise ScenarioError(f"cannot read sweep {path}: {exc}") from None
    if not isinstance(data, dict):
        raise ScenarioError(f"{path}: a sweep is a mapping")
    check_names(data, SWEEP_KEYS, "sweep key")
    if "scenario" not in data:
        raise ScenarioError(f"{path}: 'scenario' (the base scenario file) is required")
    scenario = (path.parent / str(data["scenario"])).resolve()
    load_scenario(scenario)  # refuses a bad base scenario now, not in every run
    duration = data.get("duration")
    if duration is not None and (not isinstance(duration, (int, float)) or not duration > 0):
        raise ScenarioError(f"{path}: 'duration' must be a positive number of seconds")
    grid = data.get("grid") or {}
    combos = _grid_points(grid, path)
    drawn, sample_names = _samples(data.get("samples"), path)
    # A grid and samples together: every sample at every grid point.
    if combos and drawn:
        points = [{**c, **d} for c in combos for d in drawn]
    else:
        points = combos or drawn or [{}]
    sweep = Sweep(
        name=str(data.get("name") or path.stem),
        scenario=scenario,
        duration=float(duration) if duration is not None else None,
        metric=str(data.get("metric") or DEFAULT_METRIC),
        swept=list(grid) + [n for n in sample_names if n not in grid],
    )
    sweep.runs = [RunSpec(run_id(i, p), p) for i, p in enumerate(points)]
    return sweep


def _grid_points(grid: Any, path: Path) -> list[dict[str, Any]]:
    """Every point of a sweep's ``grid`` ({NODE.PARAM: [values]}), the last name varying fastest."""
    if not isinstance(grid, dict) or any(not isinstance(v, list) or not v for v in grid.values()):
        raise ScenarioError(f"{path}: 'grid' maps NODE.PARAM to a non-empty list of values")
    for name in grid:
        _check_param(name, f"{path}: grid")
    return [dict(zip(grid, values, strict=True)) for values in itertools.product(*grid.values())] if grid else []


def _samples(samples: Any, path: Path) -> tuple[list[dict[str, Any]], list[str]]:
    """(the points drawn, the names they set) of a sweep's ``samples`` (count, seed, params)."""
    if samples is None:
        return [], []
    if not isinstance(samples, dict):
        raise ScenarioError(f"{path}: 'samples' must be a mapping of count, seed, params")
    check_names(samples, SAMPLE_KEYS, "key in 'samples'")
    count, params = samples.get("count"), samples.get("params") or {}
    if not isinstance(count, int) or count < 1 or not isinstance(params, dict) or not params:
        raise ScenarioError(f"{path}: samples need a count >= 1 and params")
    for name in params:
        _check_param(name, f"{path}: samples")
    rng = np.random.default_rng(int(samples.get("seed", DEFAULT_SAMPLES_SEED)))
    drawn = [{k: _draw(rng, spec, f"{path}: samples.{k}") for k, spec in params.items()} for _ in range(count)]
    return drawn, list(params)


def flatten_metrics(metrics: dict[str, Any], prefix: str = "") -> dict[str, float | int | str | bool | None]:
    """Every scalar of a metrics.json, under dotted names; the windows by their span
    (``windows.100-200.rms_position_error_m``), other lists of numbers by index."""
    out: dict[str, Any] = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten_metrics(value, name + "."))
        elif isinstance(value, list):
            if all(isinstance(v, dict) and "t0" in v and "t1" in v for v in value) and value:
                for w in value:
                    span = f"{w['t0']:g}-{w['t1']:g}"
                    out.update(
                        flatten_metrics({k: v for k, v in w.items() if k not in ("t0", "t1")}, f"{name}.{span}.")
                    )
            elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                out.update({f"{name}.{i}": v for i, v in enumerate(value)})
        elif value is None or isinstance(value, (int, float, str, bool)):
            out[name] = value
    return out


def metric_value(row: dict[str, Any], metric: str) -> float:
    value = row.get(metric)
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def write_summary(path: Path, sweep: Sweep, rows: list[dict[str, Any]]) -> None:
    """summary.csv: one row per run, its parameters first (vectors as JSON), then every metric."""
    first = ["run", "status", "exit_code", "wall_s", "reason"] + [f"param.{p}" for p in sweep.swept]
    rest = sorted({k for r in rows for k in r} - set(first))
    handle = io.StringIO(newline="")
    writer = csv.DictWriter(handle, fieldnames=first + rest)
    writer.writeheader()
    for row in rows:
        writer.writerow({k: json.dumps(v) if isinstance(v, (list, dict)) else v for k, v in row.items()})
    write_atomically(path, handle.getvalue())


def summary_row(spec: RunSpec, outcome: dict[str, Any], metrics: dict[str, Any] | None) -> dict[str, Any]:
    """The table row of one run: what it set, how it ended (``outcome``: exit_code, wall_s, reason)."""
    row: dict[str, Any] = {
        "run": spec.run_id,
        "status": "completed" if outcome.get("exit_code") == 0 else "failed",
        "exit_code": outcome.get("exit_code"),
        "wall_s": round(float(outcome.get("wall_s", math.nan)), 3),
        "reason": outcome.get("reason", ""),
    }
    row.update({f"param.{k}": v for k, v in spec.params.items()})
    if metrics:
        row.update(flatten_metrics({k: v for k, v in metrics.items() if k != "run"}))
    return row


def execute_run(root: str, scenario: str, duration: float | None, out_dir: str, spec: RunSpec) -> dict[str, Any]:
    """Run one sweep point as ``scripts/run_scenario.py`` in a process of its own (its own ROS domain,
    the composed runtime); returns {exit_code, wall_s, reason} and writes it beside the run folder.

    A module-level function, so that a process pool and Dask workers can take it."""
    import shutil
    import subprocess
    import sys
    import time

    folder = Path(out_dir) / spec.run_id
    if folder.exists():
        shutil.rmtree(folder)  # a failed earlier attempt: start it again from nothing
    argv = [sys.executable, str(Path(root) / "scripts" / "run_scenario.py"), scenario, "--out", str(folder)]
    argv += ["--no-plots", *(["--duration", str(duration)] if duration is not None else []), *spec.set_args()]
    started = time.monotonic()
    proc = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True)
    outcome = {"exit_code": proc.returncode, "wall_s": time.monotonic() - started, "reason": ""}
    if proc.returncode != 0:
        lines = [ln for ln in (proc.stdout + proc.stderr).splitlines() if ln.strip()]
        outcome["reason"] = " | ".join(lines[-3:])[:500]
    write_atomically(Path(out_dir) / f"{spec.run_id}.json", json.dumps({"params": spec.params, **outcome}, indent=2))
    return outcome


def finished(out_dir: Path, spec: RunSpec) -> dict[str, Any] | None:
    """The outcome of a run that completed in an earlier invocation (resume), else None."""
    record = out_dir / f"{spec.run_id}.json"
    if not record.is_file() or not (out_dir / spec.run_id / "metrics.json").is_file():
        return None
    outcome = json.loads(record.read_text(encoding="utf-8"))
    return outcome if outcome.get("exit_code") == 0 and outcome.get("params") == spec.params else None
