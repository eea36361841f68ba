"""The run folder: bag/, logs/, params/, plots/, the scenario copy and each node's parameter files."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from marine_bringup.scenarios.scenario import Scenario, params_yaml
from marine_common.atomic_file import write_atomically
from marine_common.ros.graph_nodes import LOOP_NODES, NODES, RECORDER


@dataclass(frozen=True)
class RunFolder:
    root: Path

    @property
    def bag(self) -> Path:
        return self.root / "bag"

    @property
    def logs(self) -> Path:
        return self.root / "logs"

    @property
    def params(self) -> Path:
        return self.root / "params"

    @property
    def plots(self) -> Path:
        return self.root / "plots"

    def log(self, name: str) -> Path:
        return self.logs / f"{name}.log"


def check_free(out_dir: Path) -> None:
    """Refuse a folder that exists and is not empty (before anything of the run is made)."""
    if out_dir.exists() and (not out_dir.is_dir() or any(out_dir.iterdir())):
        raise RuntimeError(f"{out_dir} exists and is not empty")


def prepare(
    out_dir: Path, scenario: Scenario, overrides: dict[str, dict[str, Any]], recorder: dict[str, Any]
) -> tuple[RunFolder, dict[str, list[Path]]]:
    """Make the folder and write, per node, its base parameter file and the run's overrides.

    Returns the folder and {node: [parameter files in the order they apply]}, the recorder included.
    """
    check_free(out_dir)
    folder = RunFolder(out_dir)
    for sub in (folder.logs, folder.params, folder.plots):
        sub.mkdir(parents=True, exist_ok=True)
    if scenario.path is not None:
        shutil.copy(scenario.path, out_dir / "scenario.yaml")
    files: dict[str, list[Path]] = {}
    for node in LOOP_NODES:
        copied = folder.params / f"{node}.yaml"
        shutil.copy(scenario.params_file(node), copied)
        values = scenario.node_overrides(node)
        values.update(overrides.get(node, {}))
        if node == "marine_sim":
            values.update(mode=scenario.mode, duration=scenario.duration, autostart=False)
        files[node] = [copied.resolve(), _write_run_file(folder, node, values, f"applied after {copied.name}")]
    run_file = _write_run_file(folder, RECORDER, {"output": str(folder.bag.resolve()), **recorder}, "")
    files[RECORDER] = [NODES[RECORDER].params_path(), run_file]
    return folder, files


def _write_run_file(folder: RunFolder, node: str, values: dict[str, Any], note: str) -> Path:
    path = folder.params / f"{node}.run.yaml"
    header = "# Set by the scenario and the orchestrator" + (f"; {note}" if note else "") + "\n"
    write_atomically(path, header + params_yaml(node, values))
    return path.resolve()
