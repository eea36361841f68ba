"""Pairing measurements with the allocator's answers without DDS (ship_controller.allocation_sync)."""

from __future__ import annotations

import numpy as np

from ship_controller.allocation_sync import AllocationSync, Measurement

DT = 10_000_000


def m(k: int) -> Measurement:
    return Measurement(k * DT, np.zeros(3), np.zeros(3))


def _stamp(x: Measurement | None) -> int | None:
    return None if x is None else x.stamp_ns


def test_lockstep_order_waits_for_the_status_of_the_previous_command():
    sync = AllocationSync(True)
    first, _ = sync.on_measurement(m(0))
    assert first is not None and sync.shortfall() is None  # no command yet: nothing to wait for
    sync.commanded(0)
    held, _ = sync.on_measurement(m(1))
    assert held is None and sync.pending is not None
    ready, back = sync.on_status(0, np.array([1.0, 2.0, 3.0]))
    assert _stamp(ready) == 1 * DT and not back
    assert np.array_equal(sync.shortfall(), [1.0, 2.0, 3.0])
    sync.commanded(DT)
    assert sync.shortfall() is None  # that status answers the old command, not this one


def test_status_first_then_measurement_goes_straight_through():
    sync = AllocationSync(True)
    sync.commanded(0)
    assert sync.on_status(0, np.ones(3)) == (None, False)
    ready, superseded = sync.on_measurement(m(1))
    assert _stamp(ready) == 1 * DT and not superseded


def test_timeout_releases_the_held_measurement_and_stops_waiting_until_statuses_return():
    sync = AllocationSync(True)
    sync.commanded(0)
    sync.on_measurement(m(1))
    assert _stamp(sync.on_timeout()) == 1 * DT and not sync.waiting_enabled
    assert sync.on_timeout() is None
    sync.commanded(DT)
    ready, _ = sync.on_measurement(m(2))
    assert _stamp(ready) == 2 * DT  # not waiting while statuses are missing
    _, back = sync.on_status(DT, np.zeros(3))
    assert back and sync.waiting_enabled


def test_a_newer_measurement_supersedes_a_held_one():
    sync = AllocationSync(True)
    sync.commanded(0)
    sync.on_measurement(m(1))
    held, superseded = sync.on_measurement(m(2))
    assert held is None and superseded and _stamp(sync.pending) == 2 * DT


def test_without_anti_windup_nothing_waits():
    sync = AllocationSync(False)
    sync.commanded(0)
    ready, _ = sync.on_measurement(m(1))
    assert _stamp(ready) == 1 * DT


def test_a_late_status_for_an_older_command_keeps_the_measurement_held():
    sync = AllocationSync(True)
    sync.commanded(DT)
    held, _ = sync.on_measurement(m(2))
    assert held is None
    assert sync.on_status(0, np.zeros(3)) == (None, False)  # it answers the command before
    assert sync.pending is not None and sync.shortfall() is None
    ready, _ = sync.on_status(DT, np.ones(3))
    assert _stamp(ready) == 2 * DT and sync.pending is None
