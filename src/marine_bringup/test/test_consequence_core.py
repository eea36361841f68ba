"""The consequence analysis's pure core: cases, the load estimate, the static check, the cuts and
the dynamic updates, with real cores and a real process pool (docs/consequence.md)."""

from __future__ import annotations

import math
import os
import signal
import time
from concurrent.futures import Future
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from marine_bringup.capability.current_capability import current_load
from marine_bringup.consequence.analysis import VERDICT, ConsequenceAnalysis
from marine_bringup.consequence.config import ConsequenceConfig
from marine_bringup.consequence.dynamic_check import Limits, predict
from marine_bringup.consequence.failure_cases import failure_cases
from marine_bringup.consequence.load_estimate import LoadEstimate, LoadPath
from marine_bringup.consequence.pool import AnalysisPool
from marine_bringup.consequence.static_check import StaticCheck
from marine_bringup.nodes.consequence_node import loop_finite
from marine_bringup.run.closed_loop import ClosedLoop
from marine_bringup.run.preflight import build_loops
from marine_bringup.scenarios.scenario import parse_scenario
from marine_common.force_capability import ForceCapability
from marine_common.snapshot import vessel_file_hash
from marine_common.thruster_health import with_capacity
from marine_common.vessel import VesselError, load_vessel, parse_vessel, vessel_path
from marine_sim.dynamics import HullModel

ROOT = Path(__file__).resolve().parents[3]
LIMITS = Limits(0.0429, 0.0714, 3.0, 5.0)


def station_loop(speed: float = 0.1, flows_to: float = math.pi) -> ClosedLoop:
    """Station keeping at the origin, heading north, in a constant current (m/s, where it flows to)."""
    data = {
        "name": "consequence_core",
        "duration": 600.0,
        "dt": 0.01,
        "disturbance": "none",
        "current": {"type": "constant", "speed": speed, "direction": flows_to},
        "reference": {"type": "station_keeping", "station_target": [0.0, 0.0, 0.0]},
        "nodes": {
            n: {"params_file": str(ROOT / "src" / n / "config" / f"{n}.yaml")}
            for n in ("marine_sim", "ship_controller", "thrust_allocator")
        },
    }
    return ClosedLoop(build_loops(parse_scenario(data, ROOT / "config" / "scenarios" / "x.yaml")))


def test_the_cases_are_each_thruster_and_each_group_and_a_bad_group_is_refused():
    six = load_vessel(vessel_path("six_thrusters"))
    names = [c.name for c in failure_cases(six)]
    assert names == [*six.thruster_names, "bow_switchboard"]
    assert failure_cases(six)[-1].thrusters == ("tunnel_fore", "tunnel_aft")
    data = yaml.safe_load(vessel_path("cybership2").read_text())
    for groups, why in (
        ({"bus": ["tunnel", "bow"]}, "unknown"),
        ({"bus": ["tunnel"]}, "two or more"),
        ({"bus": ["tunnel", "tunnel"]}, "repeated"),
        ({"tunnel": ["main_port", "main_starboard"]}, "thruster's name"),
    ):
        with pytest.raises(VesselError, match=why):
            parse_vessel({**data, "failure_groups": groups})


def test_the_load_estimate_finds_the_current_the_thrusters_hold():
    from marine_bringup.consequence.load_estimate import LoadEstimate

    loop = station_loop(0.1, math.pi)  # flowing south onto a ship heading north: from ahead
    estimate = LoadEstimate(loop.sim.vessel, ConsequenceConfig.load_window_s)
    for _ in range(12000):  # 120 s: the start (a turn of 4 deg) out of the 10 s filter
        record = loop.step()
        estimate.update(record.t_s, record.applied, record.nu)
    truth = current_load(HullModel(loop.sim.vessel.rigid_body), 0.1, 0.0)
    assert estimate.ready
    assert np.allclose(estimate.load, truth, rtol=0.05, atol=2e-3), (estimate.load, truth)


def test_the_static_margin_is_the_exact_capability_in_the_loads_direction_per_failure():
    vessel = load_vessel(vessel_path("cybership2"))
    check = StaticCheck(vessel, 1.0, 0.001)
    load = np.array([0.5, 0.2, 0.05])
    result = check.check(load)
    for margin in result.cases:
        alone = ForceCapability(with_capacity(vessel, {margin.case.thrusters[0]: 0.0}))
        assert margin.margin == pytest.approx(alone.lam(load / np.linalg.norm(load)) / np.linalg.norm(load), rel=1e-9)
        assert margin.holds == (margin.margin >= 1.0)
    assert result.worst.margin == min(m.margin for m in result.cases)
    # a load too small to have a direction: no alarm, each case's worst direction instead
    tiny = check.check(np.array([1e-6, 0.0, 0.0]))
    assert not tiny.has_direction and not tiny.alarm
    assert all(math.isnan(m.margin) and m.worst_direction_capability >= 0.0 for m in tiny.cases)


def test_the_load_estimate_follows_a_ramp_without_lag_and_gives_its_rate():
    estimate = LoadEstimate(load_vessel(vessel_path("cybership2")), 10.0)
    rate = np.array([0.05, -0.02, 0.003])  # N/s, N/s, Nm/s
    for k in range(10_001):  # 100 s at rest under a thrust that builds
        estimate.update(k * 0.01, np.array([1.0, 0.5, 0.1]) + rate * k * 0.01, np.zeros(3))
    truth = np.array([1.0, 0.5, 0.1]) + rate * 100.0
    assert estimate.ready
    assert np.allclose(estimate.load, truth, atol=1e-3) and np.allclose(estimate.rate, rate, rtol=1e-2)
    path = estimate.path(30.0)
    assert np.allclose(path.ahead, truth + 30.0 * rate, atol=2e-3)
    assert np.allclose(path.at(60.0), path.ahead) and np.allclose(path.at(-1.0), path.now)  # then held


def test_a_load_path_is_held_only_as_far_as_its_worse_end():
    vessel = load_vessel(vessel_path("cybership2"))
    check = StaticCheck(vessel, 1.0, 0.001)
    now, ahead = np.array([0.5, 0.2, 0.05]), np.array([2.0, 0.3, 0.05])
    path = LoadPath(now, (ahead - now) / 30.0, 30.0)
    both = check.check(path)
    for margin, at_now, at_ahead in zip(both.cases, check.check(now).cases, check.check(ahead).cases, strict=True):
        assert margin.margin == pytest.approx(min(at_now.margin, at_ahead.margin), rel=1e-9)
    assert np.allclose(both.load, now) and np.allclose(both.ahead, path.ahead)


def cut_of(loop: ClosedLoop) -> dict:
    return loop.snapshots()


class Immediate:
    """Runs each task at once in this process: a future already done (the analysis never waits)."""

    def __init__(self) -> None:
        self.tasks = 0

    def submit(self, function, *args) -> Future:
        self.tasks += 1
        future: Future = Future()
        future.set_result(function(*args))
        return future


def analysis_with(submit, failed=lambda f: None, config=None) -> ConsequenceAnalysis:
    vessel = load_vessel(vessel_path("cybership2"))
    config = config or ConsequenceConfig(horizon_s=5.0, detections="announced", load_window_s=1.0)
    return ConsequenceAnalysis(vessel, config, LIMITS, submit, failed, vessel_file_hash(""), loop_finite())


def warmed(analysis: ConsequenceAnalysis, loop: ClosedLoop, steps: int) -> None:
    for _ in range(steps):
        record = loop.step()
        analysis.take_motion(round(record.t_s * 1e9), record.applied, record.nu)


def test_a_cut_gives_a_verdict_per_case_and_a_bad_snapshot_no_verdict_never_an_old_one():
    runner = Immediate()
    analysis = analysis_with(runner.submit)
    loop = station_loop()
    warmed(analysis, loop, 250)
    for snap in cut_of(loop).values():
        analysis.take_snapshot(snap)
    assert analysis.poll() and analysis.dynamic.state == VERDICT
    assert sorted(analysis.dynamic.worst_by_case) == ["main_port", "main_starboard", "tunnel"]
    good = cut_of(loop)
    bad_cases = {
        "non-finite": ("marine_sim", lambda s: replace(s, state={**s.state, ".plant.state": np.full(6, np.nan)})),
        "another vessel": ("thrust_allocator", lambda s: replace(s, vessel_hash="0123456789abcdef")),
        "stale": ("ship_controller", lambda s: replace(s, t_ns=s.t_ns - round(60e9))),
    }
    for why, (node, spoil) in bad_cases.items():
        analysis.take_snapshot(spoil(good[node]))
        assert analysis.dynamic.state.startswith("no verdict"), why
        assert not analysis.dynamic.worst_by_case and analysis.dynamic.worst is None, why
    assert analysis.cuts.refused == 3
    # a whole cut again: a verdict again
    warmed(analysis, loop, 10)
    for snap in cut_of(loop).values():
        analysis.take_snapshot(snap)
    analysis.poll()
    assert analysis.dynamic.state == VERDICT
    # the next cut's first snapshots, a cut not yet whole, leave that verdict in force
    warmed(analysis, loop, 10)
    analysis.take_snapshot(cut_of(loop)["marine_sim"])
    assert analysis.dynamic.state == VERDICT


def test_a_verdict_older_than_the_age_limit_goes():
    analysis = analysis_with(
        Immediate().submit,
        config=ConsequenceConfig(horizon_s=2.0, detections="announced", load_window_s=1.0, max_cut_age_s=1.0),
    )
    loop = station_loop()
    warmed(analysis, loop, 250)
    for snap in cut_of(loop).values():
        analysis.take_snapshot(snap)
    analysis.poll()
    assert analysis.dynamic.state == VERDICT
    warmed(analysis, loop, 120)  # 1.2 s on, no new cut
    analysis.poll()
    assert "stale" in analysis.dynamic.state and analysis.dynamic.worst is None


def test_a_worker_killed_mid_analysis_gives_no_verdict_and_the_next_cut_is_analysed():
    pool = AnalysisPool(1)
    try:
        analysis = analysis_with(
            pool.submit,
            pool.failed,
            ConsequenceConfig(horizon_s=600.0, detections="announced", load_window_s=1.0, max_cut_age_s=1e6),
        )
        loop = station_loop()
        warmed(analysis, loop, 250)
        for snap in cut_of(loop).values():
            analysis.take_snapshot(snap)
        assert analysis.busy
        # two more cuts while it runs: the older waits and is skipped for the newer
        waiting = []
        for _ in range(2):
            warmed(analysis, loop, 10)
            waiting.append(loop.t_ns - loop.sim.plant.dt_ns)
            for snap in cut_of(loop).values():
                analysis.take_snapshot(snap)
        assert analysis.skipped == 1 and analysis.skipped_ns == waiting[0] and analysis.dynamic.late
        analysis.config = replace(analysis.config, horizon_s=2.0)  # the waiting cut's update: short
        deadline = time.monotonic() + 60.0
        while not pool.worker_pids() and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)  # the worker has the 600 s run in hand
        os.kill(pool.worker_pids()[0], signal.SIGKILL)
        while not analysis.poll() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert analysis.dynamic.state.startswith("no verdict") and "worker process died" in analysis.dynamic.state
        assert analysis.dynamic.worst is None and pool.recreated == 1
        assert analysis.busy  # the newest cut's update started on the pool made anew
        while not analysis.poll() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert analysis.dynamic.state == VERDICT and analysis.dynamic.cut_ns == waiting[1]
    finally:
        pool.close()


def test_a_prediction_from_the_true_environment_holds_and_a_failure_deviates():
    loop = station_loop(0.1, math.pi)
    for _ in range(3000):
        loop.step()
    cut = loop.snapshots()
    calm = predict(cut, None, "announced", 10.0, LIMITS)
    tunnel = predict(cut, failure_cases(loop.sim.vessel)[0], "detected", 10.0, LIMITS)
    assert calm.verdict == "ok" and calm.peak_position_m < 1e-3
    assert tunnel.peak_position_m > calm.peak_position_m
    # a run that rests between its steps (a CPU share) predicts the same, to the bit
    paced = predict(cut, failure_cases(loop.sim.vessel)[0], "detected", 10.0, LIMITS, cpu_share=0.5)
    assert replace(paced, wall_s=0.0) == replace(tunnel, wall_s=0.0)
    # held at the current's load the ship stays; a load that builds past what the thrusters make
    # (3 N/s for 10 s, where they make some 10 N) moves it off
    load = current_load(HullModel(loop.sim.vessel.rigid_body), 0.1, 0.0)
    held = predict(cut, None, "announced", 10.0, LIMITS, LoadPath.held(load))
    building = predict(cut, None, "announced", 10.0, LIMITS, LoadPath(load, 3.0 * load / np.linalg.norm(load), 10.0))
    assert held.verdict == "ok" and building.verdict == "alarm"
    assert building.peak_position_m > 100.0 * held.peak_position_m


def test_a_dask_worker_killed_mid_analysis_gives_a_late_verdict_never_a_wrong_one():
    from distributed import Client

    from marine_bringup.harness.dask_cluster import LocalDaskCluster

    pool = None
    with LocalDaskCluster(nanny=False) as cluster:  # no nanny: a killed worker stays dead
        try:
            for _ in range(2):
                cluster.add_worker()
            watcher = Client(cluster.address, timeout="60s")
            watcher.wait_for_workers(2, timeout=60)
            pool = AnalysisPool(1, cluster.address)
            config = ConsequenceConfig(horizon_s=120.0, detections="announced", load_window_s=1.0, max_cut_age_s=1e6)
            analysis = analysis_with(pool.submit, pool.failed, config)
            loop = station_loop()
            warmed(analysis, loop, 250)
            cut = cut_of(loop)
            for snap in cut.values():
                analysis.take_snapshot(snap)
            deadline = time.monotonic() + 120.0
            busy = {}
            while not busy and time.monotonic() < deadline:  # a worker has a run in hand
                busy = {w: tasks for w, tasks in watcher.processing().items() if tasks}
                time.sleep(0.05)
            time.sleep(0.5)
            os.kill(watcher.run(os.getpid)[next(iter(busy))], signal.SIGKILL)
            while not analysis.poll() and time.monotonic() < deadline:
                time.sleep(0.1)
            assert time.monotonic() < deadline, "no update after the kill"
            if analysis.dynamic.state == VERDICT:  # run again on the other worker: the same as here
                for case in analysis.static.cases:
                    here = predict(cut, case, "announced", config.horizon_s, LIMITS, analysis.dynamic.load)
                    there = analysis.dynamic.worst_by_case[case.name]
                    assert (there.peak_position_m, there.verdict) == (here.peak_position_m, here.verdict)
            else:
                assert analysis.dynamic.state.startswith("no verdict") and analysis.dynamic.worst is None
            watcher.close()
        finally:
            if pool is not None:
                pool.close()
