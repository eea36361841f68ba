"""Parameter sweeps: a process pool and a Dask cluster give the same table; resume; a failed run is recorded."""

import csv
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from marine_bringup.scenarios.scenario import ScenarioError
from marine_bringup.scenarios.sweep import flatten_metrics, load_sweep

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "config" / "scenarios" / "paper_ellipse.yaml"


def sweep_file(tmp_path: Path, **data) -> Path:
    body = {"name": "tiny", "scenario": str(PAPER), "duration": 2.0, **data}
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(body))
    return path


def run_sweep(path: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "sweep.py"), str(path), "--out", str(out), *extra],
        capture_output=True,
        text=True,
        timeout=300,
    )


# What may differ between two sweeps of the same runs: wall times, what comes once a wall second
# (/diagnostics), and a failure's reason (it names the run folder).
WALL = (
    "wall_s",
    "reason",
    "real_time_factor",
    "allocation_solve_time_us.",
    "allocation_timing.",
    "messages_recorded./diagnostics",
)


def rows(out: Path) -> list[dict]:
    """summary.csv without the wall-time columns."""
    with (out / "summary.csv").open() as handle:
        return [{k: v for k, v in r.items() if not k.startswith(WALL)} for r in csv.DictReader(handle)]


def test_grid_and_samples_expand_and_bad_sweeps_are_refused(tmp_path):
    s = load_sweep(
        sweep_file(
            tmp_path,
            grid={"thrust_allocator.solver": ["osqp", "daqp"]},
            samples={"count": 3, "seed": 1, "params": {"ship_controller.seed": {"integers": [0, 9]}}},
        )
    )
    assert len(s.runs) == 6 and s.swept == ["thrust_allocator.solver", "ship_controller.seed"]
    assert len({r.run_id for r in s.runs}) == 6
    again = load_sweep(tmp_path / "sweep.yaml")
    assert [r.params for r in again.runs] == [r.params for r in s.runs]  # seeded: the same draws
    for data, why in [
        ({"grid": {"ship_controller.kc": [1]}}, "did you mean 'k_c'"),
        ({"grid": {"autopilot.k_c": [1]}}, "NODE.PARAM"),
        ({"grid": {"ship_controller.k_c": []}}, "non-empty list"),
        ({"samples": {"count": 0, "params": {"ship_controller.seed": {"integers": [0, 9]}}}}, "count >= 1"),
        ({"samples": {"count": 2, "params": {"ship_controller.seed": {"normal": [0, 1]}}}}, "expected one of"),
        ({"gird": {}}, "did you mean 'grid'"),
    ]:
        with pytest.raises(ScenarioError, match=why):
            load_sweep(sweep_file(tmp_path, **data))


def test_flatten_names_windows_by_their_span():
    flat = flatten_metrics({"windows": [{"t0": 100.0, "t1": 200.0, "rms": 1.5}], "a": {"b": [1, 2]}, "s": "x"})
    assert flat == {"windows.100-200.rms": 1.5, "a.b.0": 1, "a.b.1": 2, "s": "x"}


def test_pool_and_dask_give_the_same_rows_resume_skips_and_failures_are_recorded(tmp_path):
    from distributed import LocalCluster

    # A real run and one that the node refuses at start-up (hidden_nodes 0): recorded, not fatal.
    path = sweep_file(tmp_path, grid={"thrust_allocator.solver": ["daqp"], "ship_controller.hidden_nodes": [0, 50]})
    pool_out = tmp_path / "pool"
    done = run_sweep(path, pool_out, "--workers", "2")
    assert done.returncode == 1, done.stdout + done.stderr  # some runs failed
    table = rows(pool_out)
    assert len(table) == 2
    with (pool_out / "summary.csv").open() as handle:
        reasons = [r["reason"] for r in csv.DictReader(handle) if r["param.ship_controller.hidden_nodes"] == "0"]
    assert len(reasons) == 1 and all("hidden_nodes" in why for why in reasons)
    failed = [r for r in table if r["param.ship_controller.hidden_nodes"] == "0"]
    assert all(r["status"] == "failed" and r["exit_code"] == "5" for r in failed)
    ok = [r for r in table if r["status"] == "completed"]
    assert len(ok) == 1 and all(float(r["windows.0-2.rms_position_error_m"]) > 0 for r in ok)
    assert (pool_out / "summary.png").stat().st_size > 0
    # Again: the completed runs are skipped, the failed ones tried again.
    again = run_sweep(path, pool_out, "--workers", "2")
    assert "(1 already done)" in again.stdout
    assert rows(pool_out) == table
    # The same sweep on a Dask cluster whose workers are separate processes.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        dask_out = tmp_path / "dask"
        on_dask = run_sweep(path, dask_out, "--scheduler", cluster.scheduler_address)
    assert "Dask scheduler" in on_dask.stdout, on_dask.stdout + on_dask.stderr
    assert rows(dask_out) == table
