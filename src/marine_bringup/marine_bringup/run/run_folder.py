"""The run folder: bag/, logs/, params/, plots/, the scenario copy and each node's parameter files."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from marine_bringup.consequence.config import ConsequenceConfig
from marine_bringup.nodes.recorder_config import RecorderConfig
from marine_bringup.scenarios.scenario import Scenario, params_yaml
from marine_common.atomic_file import write_atomically
from marine_common.ros.graph_nodes import CONSEQUENCE, GUIDANCE, LIVE_VIEW, LOOP_NODES, NODES, RECORDER
from marine_operator.live_view.config import LiveViewConfig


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


# Bag bytes per lockstep step of the graph, every topic recorded: the 200 s paper run (20000 steps)
# wrote 50.1 MB with /thruster_states (2026-12-22; 44.1 MB before it), about 250 kB per sim second at
# dt = 0.01 s.
BAG_BYTES_PER_STEP = 2504
# Room kept beyond the bag: its summary, index and metadata.yaml, the parameter files and logs,
# metrics.json and the figures (the recorder stops recording when the disk comes down to it).
RESERVE_BYTES = RecorderConfig.reserve_bytes


class NoRoomError(RuntimeError):
    """The run folder's filesystem cannot hold the run."""


def check_space(out_dir: Path, duration_s: float, dt_s: float) -> None:
    """Refuse a run whose bag and reserve would not fit on the filesystem of ``out_dir``."""
    bag = BAG_BYTES_PER_STEP * duration_s / dt_s
    where = next(p for p in (out_dir, *out_dir.absolute().parents) if p.exists())
    free = shutil.disk_usage(where).free
    if bag + RESERVE_BYTES > free:
        raise NoRoomError(
            f"the run needs about {(bag + RESERVE_BYTES) / 1e6:.1f} MB ({bag / 1e6:.1f} MB of bag for "
            f"{duration_s:g} s, {RESERVE_BYTES / 1e6:.1f} MB kept for closing it and the report) and {where} "
            f"has {free / 1e6:.1f} MB free"
        )


def check_free(out_dir: Path) -> None:
    """Refuse a folder that exists and is not empty (before anything of the run is made)."""
    if out_dir.exists() and (not out_dir.is_dir() or any(out_dir.iterdir())):
        raise RuntimeError(f"{out_dir} exists and is not empty")


def prepare(
    out_dir: Path,
    scenario: Scenario,
    overrides: dict[str, dict[str, Any]],
    recorder: dict[str, Any],
    live_view: dict[str, Any] | None = None,
    consequence: dict[str, Any] | None = None,
) -> tuple[RunFolder, dict[str, list[Path]]]:
    """Make the folder and write, per node, its base parameter file and the run's overrides.

    Returns the folder and {node: [parameter files in the order they apply]}, the recorder included,
    the live view's when ``live_view`` (its parameters) is given, and the consequence analysis's
    when ``consequence`` (its parameters) is: the loop nodes then take snapshots on its period.
    """
    check_free(out_dir)
    folder = RunFolder(out_dir)
    for sub in (folder.logs, folder.params, folder.plots):
        sub.mkdir(parents=True, exist_ok=True)
    if scenario.path is not None:
        _copy_whole(scenario.path, out_dir / "scenario.yaml")
    files: dict[str, list[Path]] = {}
    for node in LOOP_NODES:
        copied = folder.params / f"{node}.yaml"
        _copy_whole(scenario.params_file(node), copied)
        values = scenario.node_overrides(node)
        values.update(overrides.get(node, {}))
        if node == "marine_sim":
            values.update(mode=scenario.mode, duration=scenario.duration, autostart=False)
        if node == "ship_controller":
            values.update(run_mode=scenario.mode)
        if consequence is not None:
            period = consequence.get("dynamic_period_s", ConsequenceConfig.dynamic_period_s)
            values.setdefault("snapshot_period_s", period)
        files[node] = [copied.resolve(), _write_run_file(folder, node, values, f"applied after {copied.name}")]
    run_file = _write_run_file(folder, RECORDER, {"output": str(folder.bag.resolve()), **recorder}, "")
    files[RECORDER] = [NODES[RECORDER].params_path(), run_file]
    vessel = scenario.node_overrides("marine_sim").get("vessel_file", LiveViewConfig.vessel_file)
    guidance = {"vessel_file": vessel, **(scenario.raw.get("limits") or {})}
    files[GUIDANCE] = [NODES[GUIDANCE].params_path(), _write_run_file(folder, GUIDANCE, guidance, "")]
    if consequence is not None:
        files[CONSEQUENCE] = [NODES[CONSEQUENCE].params_path(), _write_run_file(folder, CONSEQUENCE, consequence, "")]
    if live_view is not None:
        values = {"vessel_file": vessel, **live_view}
        files[LIVE_VIEW] = [NODES[LIVE_VIEW].params_path(), _write_run_file(folder, LIVE_VIEW, values, "")]
    return folder, files


def _copy_whole(source: Path, target: Path) -> None:
    """A copy of a text file, written whole or not at all (``atomic_file``), as every file of the run."""
    write_atomically(target, Path(source).read_text(encoding="utf-8"))


def _write_run_file(folder: RunFolder, node: str, values: dict[str, Any], note: str) -> Path:
    path = folder.params / f"{node}.run.yaml"
    header = "# Set by the scenario and the orchestrator" + (f"; {note}" if note else "") + "\n"
    write_atomically(path, header + params_yaml(node, values))
    return path.resolve()
